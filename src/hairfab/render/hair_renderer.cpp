// Path tracing of hair; see hair_renderer.h.
#include "hairfab/render/hair_renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hairfab/core/units.h"
#include "hairfab/render/dual_scattering.h"
#include "hairfab/render/hair_lighting.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

// Everything a path needs besides the scattering model.
struct Setup {
  const HairScene& scene;
  const HairRenderOptions& options;
  detail::HairLights lights;
};

// Cosine-weighted direction about n.
Eigen::Vector3f cosine_hemisphere(const Eigen::Vector3f& n, double u1, double u2) {
  const float r = float(std::sqrt(u1)), phi = float(2 * M_PI * u2);
  const Eigen::Vector3f a = n.unitOrthogonal(), b = n.cross(a);
  return (r * std::cos(phi) * a + r * std::sin(phi) * b + std::sqrt(std::max(0.f, 1.f - r * r)) * n)
      .normalized();
}

template <class Bsdf, class BsdfOptions>
Rgb trace_path(const Setup& s, const BsdfOptions& bsdf_options, Eigen::Vector3f origin,
               Eigen::Vector3f direction, Rng& rng, HairHitKind* first_hit, bool* hit_anything) {
  const HairRenderOptions& o = s.options;
  Rgb radiance = Rgb::Zero(), throughput = Rgb::Ones();
  std::uint32_t ignore = HairScene::kNoSegment;
  *hit_anything = false;
  for (int bounce = 0; bounce <= o.max_bounces; ++bounce) {
    const auto hit = s.scene.intersect(origin, direction, bounce == 0 ? 0.f : s.lights.epsilon,
                                       std::numeric_limits<float>::infinity(), ignore);
    if (!hit) {
      radiance += throughput.cwiseProduct(bounce == 0 ? o.background : o.environment);
      break;
    }
    if (bounce == 0) {
      *first_hit = hit->kind;
      *hit_anything = true;
    }
    if (bounce == o.max_bounces) break;
    const Eigen::Vector3f p = hit->position;
    const Eigen::Vector3f wo_world = -direction.normalized();

    if (hit->kind == HairHitKind::kStrand) {
      const Eigen::Vector3f x = hit->tangent, y = hit->fibre_bitangent, z = hit->fibre_normal;
      auto to_local = [&](const Eigen::Vector3f& w) {
        return Eigen::Vector3f(w.dot(x), w.dot(y), w.dot(z));
      };
      const Bsdf bsdf(bsdf_options, hit->h);
      const Eigen::Vector3f wo = to_local(wo_world);
      // Next-event estimation: the delta lights.
      if (s.lights.flash) {
        const Eigen::Vector3f to_light = s.lights.flash->position - p;
        const float d2 = to_light.squaredNorm(), d = std::sqrt(d2);
        const Eigen::Vector3f wi = to_light / d;
        if (!s.scene.occluded(p, wi, s.lights.epsilon, d * (1.f - 1e-4f), hit->segment))
          radiance += throughput.cwiseProduct(bsdf.eval(wo, to_local(wi))) *
                      (s.lights.flash->intensity / d2);
      }
      if (s.lights.sun && !s.scene.occluded(p, *s.lights.sun, s.lights.epsilon,
                                     std::numeric_limits<float>::infinity(), hit->segment))
        radiance += throughput.cwiseProduct(bsdf.eval(wo, to_local(*s.lights.sun))) * s.lights.sun_irradiance;
      // Continue along a sampled direction.
      const Eigen::Vector4f u(float(rng.uniform()), float(rng.uniform()), float(rng.uniform()),
                              float(rng.uniform()));
      const HairBsdfSample sample = bsdf.sample(wo, u);
      if (!(sample.pdf > 0.f) || !sample.weight.allFinite() || sample.weight.maxCoeff() <= 0.f)
        break;
      throughput = throughput.cwiseProduct(sample.weight);
      direction = (sample.wi.x() * x + sample.wi.y() * y + sample.wi.z() * z).normalized();
      origin = p;
      ignore = hit->segment;
    } else {
      // Diffuse head: Lambertian, two-sided.
      const Eigen::Vector3f n = hit->geometric_normal;  // faces the ray origin
      const Rgb albedo = o.head_albedo;
      radiance += throughput.cwiseProduct(
          detail::diffuse_direct_light(s.scene, s.lights, p, n, albedo));
      throughput = throughput.cwiseProduct(albedo);  // cosine sampling: weight = albedo
      direction = cosine_hemisphere(n, rng.uniform(), rng.uniform());
      origin = p + s.lights.epsilon * n;
      ignore = HairScene::kNoSegment;
    }
    // Russian roulette past a few bounces keeps long dark paths cheap.
    if (bounce >= 3) {
      const float q = std::min(0.95f, throughput.maxCoeff());
      if (!(q > 0.f) || rng.uniform() >= q) break;
      throughput /= q;
    }
  }
  return radiance;
}

template <class Bsdf, class BsdfOptions>
HairImage render(const Setup& s, const BsdfOptions& bsdf_options, const Camera& camera) {
  return detail::render_pixels(
      camera, s.options, "render path",
      [&](const Eigen::Vector3f& eye, const Eigen::Vector3f& dir, Rng& rng, HairHitKind* first,
          bool* any) { return trace_path<Bsdf>(s, bsdf_options, eye, dir, rng, first, any); });
}

}  // namespace

void HairRenderOptions::validate() const {
  validate_fields(*this, "render");
  if (sun_direction && !(sun_direction->norm() > 0.f))
    throw InvalidArgument("render.sun_direction", "must not be zero", InvalidArgument::kSentence);
}

HairImage render_hair_path(const HairScene& scene, const Camera& camera,
                           const HairRenderOptions& options) {
  options.validate();
  camera.validate();
  if (camera.is_distorted())
    log_warning("render: the lens distortion of the ", camera_model_name(camera.model),
                " camera is ignored (pinhole rays)");
  HairRenderOptions o = options;
  o.samples_per_pixel = options.samples_per_pixel_for(HairIntegrator::kPath);
  const Setup s{scene, o, detail::place_hair_lights(scene, camera, o)};
  if (o.model == HairScatteringModel::kMarschner)
    return render<MarschnerBsdf>(s, o.marschner, camera);
  return render<ChiangBsdf>(s, o.chiang, camera);
}

HairImage render_hair(const HairScene& scene, const Camera& camera,
                      const HairRenderOptions& options) {
  return options.integrator == HairIntegrator::kPath ? render_hair_path(scene, camera, options)
                                                     : render_hair_dual(scene, camera, options);
}

}  // namespace hairfab
