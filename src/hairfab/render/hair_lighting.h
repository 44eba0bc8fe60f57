// Internal to the hair integrators (render_hair_path, render_hair_dual):
// the lights of HairRenderOptions placed for a camera, direct light on the
// diffuse head, and the camera loop over pixels and samples. One place, so
// that both integrators see the same scene and the same primary rays.
#pragma once

#include <cstdint>
#include <optional>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/progress.h"
#include "hairfab/util/rng.h"

namespace hairfab::detail {

struct HairLights {
  struct Point {
    Eigen::Vector3f position;
    float intensity;  // radiant intensity, grey
  };
  std::optional<Point> flash;
  std::optional<Eigen::Vector3f> sun;  // unit, towards the light
  float sun_irradiance = 0.f;          // pi x strength: a white diffuse surface has radiance strength
  float epsilon = 0.f;                 // ray offset off surfaces, scene units
};

// The flash beside the lens along the image's up, at flash_elevation_deg
// seen from the scene centre, with irradiance pi x flash_strength there;
// the sun; the ray offset from the scene's size.
HairLights place_hair_lights(const HairScene& scene, const Camera& camera,
                             const HairRenderOptions& options);

// Direct light (flash and sun, shadowed) on a diffuse surface at p with
// normal n facing the viewer: the head mesh of both integrators. Split in
// the geometry factor sum_lights cos(theta) E / pi (shadow rays traced) and
// the albedo, so that a re-shader (dual_reshade.h) can keep the factor.
float diffuse_direct_factor(const HairScene& scene, const HairLights& lights,
                            const Eigen::Vector3f& p, const Eigen::Vector3f& n);
inline Rgb diffuse_direct_light(const Rgb& albedo, float direct_factor) {
  return albedo * direct_factor;
}
inline Rgb diffuse_direct_light(const HairScene& scene, const HairLights& lights,
                                const Eigen::Vector3f& p, const Eigen::Vector3f& n,
                                const Rgb& albedo) {
  return diffuse_direct_light(albedo, diffuse_direct_factor(scene, lights, p, n));
}

// The pieces of the camera loop below, shared with the dual re-shader so
// that it sees the same rays and averages the same way: the pixel's random
// stream, its k-th jittered camera ray (consumes the jitter from rng), and
// the per-pixel sum of sample radiances and first hits.
inline Rng pixel_rng(const Camera& camera, const HairRenderOptions& options, int x, int y) {
  return Rng::for_item(options.seed, std::uint64_t(y) * std::uint64_t(camera.width) + x);
}
inline Eigen::Vector3f camera_sample_direction(const Camera& camera, int spp, int x, int y,
                                               Rng& rng) {
  const double jx = spp == 1 ? 0.5 : rng.uniform(), jy = spp == 1 ? 0.5 : rng.uniform();
  return camera.ray_direction(Eigen::Vector2d(x + jx, y + jy)).cast<float>();
}
struct PixelAccumulator {
  Rgb sum = Rgb::Zero();
  int hair = 0, head = 0;

  void add(Rgb radiance, bool hit_anything, HairHitKind first_hit) {
    if (!radiance.allFinite()) radiance = Rgb::Zero();  // a NaN sample must not spoil the pixel
    sum += radiance;
    if (hit_anything) (first_hit == HairHitKind::kStrand ? hair : head) += 1;
  }
  // options.samples_per_pixel is resolved (set) by the integrator's entry point.
  void store(HairImage& out, int x, int y, const HairRenderOptions& options) const {
    const int spp = options.samples_per_pixel.value();
    for (int c = 0; c < 3; ++c) out.color.at(x, y, c) = options.exposure * sum[c] / float(spp);
    out.hair_alpha.at(x, y) = float(hair) / float(spp);
    out.head_alpha.at(x, y) = float(head) / float(spp);
  }
};
inline HairImage blank_hair_image(const Camera& camera) {
  return {Image(camera.width, camera.height, 3), Image(camera.width, camera.height, 1),
          Image(camera.width, camera.height, 1)};
}

// The camera loop: per pixel, options.samples_per_pixel (resolved by the
// caller) jittered rays (the pixel centre at 1 spp), each shaded by
//   Rgb shade(const Eigen::Vector3f& eye, const Eigen::Vector3f& direction, Rng& rng,
//             HairHitKind* first_hit, bool* hit_anything),
// averaged and scaled by the exposure; the masks count first hits. Rows in
// parallel, one deterministic random stream per pixel.
template <class Shade>
HairImage render_pixels(const Camera& camera, const HairRenderOptions& options, const char* label,
                        const Shade& shade) {
  HairImage out = blank_hair_image(camera);
  const Eigen::Vector3f eye = camera.center().cast<float>();
  const int spp = options.samples_per_pixel.value();
  Progress progress(label, std::uint64_t(camera.height));
  parallel_for(
      0, std::size_t(camera.height),
      [&](std::size_t row) {
        const int y = int(row);
        for (int x = 0; x < camera.width; ++x) {
          Rng rng = pixel_rng(camera, options, x, y);
          PixelAccumulator pixel;
          for (int k = 0; k < spp; ++k) {
            const Eigen::Vector3f dir = camera_sample_direction(camera, spp, x, y, rng);
            HairHitKind first = HairHitKind::kStrand;
            bool any = false;
            const Rgb l = shade(eye, dir, rng, &first, &any);
            pixel.add(l, any, first);
          }
          pixel.store(out, x, y, options);
        }
        progress.advance();
      },
      1);
  return out;
}

}  // namespace hairfab::detail
