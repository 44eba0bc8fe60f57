// Lights and the camera loop of the hair integrators; see hair_lighting.h.
#include "hairfab/render/hair_lighting.h"

#include <algorithm>
#include <cmath>

namespace hairfab::detail {

HairLights place_hair_lights(const HairScene& scene, const Camera& camera,
                             const HairRenderOptions& options) {
  const auto [lo, hi] = scene.bounds();
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  HairLights lights;
  lights.epsilon = 1e-5f * std::max((hi - lo).norm(), 1e-12f);
  const Eigen::Vector3f eye = camera.center().cast<float>();
  if (options.flash_strength > 0.f) {
    const float d = std::max((centre - eye).norm(), 1e-12f);
    const Eigen::Vector3f up = -camera.rotation.row(1).transpose().cast<float>();
    const Eigen::Vector3f right = camera.rotation.row(0).transpose().cast<float>();
    const float tilt = options.flash_elevation_deg * float(M_PI) / 180.f;
    const float pan = options.flash_azimuth_deg * float(M_PI) / 180.f;
    const Eigen::Vector3f position = eye + d * (std::tan(tilt) * up + std::tan(pan) * right);
    const float dist = (centre - position).norm();
    // Irradiance I / dist^2 = pi x strength at the centre.
    lights.flash = HairLights::Point{position, float(M_PI) * options.flash_strength * dist * dist};
  }
  if (options.sun_direction) {
    lights.sun = options.sun_direction->normalized();
    lights.sun_irradiance = float(M_PI) * options.sun_strength;
  }
  return lights;
}

float diffuse_direct_factor(const HairScene& scene, const HairLights& lights,
                            const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  float factor = 0.f;
  const Eigen::Vector3f origin = p + lights.epsilon * n;
  if (lights.flash) {
    const Eigen::Vector3f to_light = lights.flash->position - p;
    const float d2 = to_light.squaredNorm(), d = std::sqrt(d2);
    const Eigen::Vector3f wi = to_light / d;
    const float cos = wi.dot(n);
    if (cos > 0.f && !scene.occluded(origin, wi, 0.f, d * (1.f - 1e-4f)))
      factor += float(M_1_PI) * cos * (lights.flash->intensity / d2);
  }
  if (lights.sun) {
    const float cos = lights.sun->dot(n);
    if (cos > 0.f && !scene.occluded(origin, *lights.sun, 0.f))
      factor += float(M_1_PI) * cos * lights.sun_irradiance;
  }
  return factor;
}

}  // namespace hairfab::detail
