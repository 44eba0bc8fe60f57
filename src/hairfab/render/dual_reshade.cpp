// Geometry cached once, materials re-shaded; see dual_reshade.h.
#include "hairfab/render/dual_reshade.h"

#include <span>
#include <string>

#include "hairfab/render/hair_lighting.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"

namespace hairfab {

DualReshader::DualReshader(const HairScene& scene, const Camera& camera,
                           const HairRenderOptions& options)
    : geometry_options_(options), width_(camera.width), height_(camera.height) {
  options.validate();
  geometry_options_.samples_per_pixel = options.samples_per_pixel_for(HairIntegrator::kDual);
  camera.validate();
  if (camera.is_distorted())
    log_warning("render: the lens distortion of the ", camera_model_name(camera.model),
                " camera is ignored (pinhole rays)");
  const detail::HairLights lights = detail::place_hair_lights(scene, camera, options);
  light_count_ = detail::dual_light_count(lights);
  const int spp = *geometry_options_.samples_per_pixel;
  const std::size_t samples = std::size_t(width_) * std::size_t(height_) * std::size_t(spp);
  surfaces_.resize(samples);
  lights_.resize(samples * std::size_t(light_count_));
  const Eigen::Vector3f eye = camera.center().cast<float>();
  // The camera loop of detail::render_pixels, recording instead of shading.
  Progress progress("trace dual geometry", std::uint64_t(height_));
  parallel_for(
      0, std::size_t(height_),
      [&](std::size_t row) {
        const int y = int(row);
        for (int x = 0; x < width_; ++x) {
          Rng rng = detail::pixel_rng(camera, options, x, y);
          const std::size_t first = (std::size_t(y) * std::size_t(width_) + x) * spp;
          for (int k = 0; k < spp; ++k) {
            const Eigen::Vector3f dir = detail::camera_sample_direction(camera, spp, x, y, rng);
            const std::size_t i = first + std::size_t(k);
            detail::trace_dual_sample(scene, lights, eye, dir, rng, &surfaces_[i],
                                      lights_.data() + i * std::size_t(light_count_));
          }
        }
        progress.advance();
      },
      1);
}

void DualReshader::check_same_geometry(const HairRenderOptions& material) const {
  const HairRenderOptions& g = geometry_options_;
  const auto differs = [](const std::string& option) {
    throw InvalidArgument("render." + option,
                          "differs from the DualReshader's construction (a geometry option: "
                          "construct a new DualReshader)",
                          InvalidArgument::kSentence);
  };
  if (material.samples_per_pixel_for(HairIntegrator::kDual) != *g.samples_per_pixel)
    differs("samples_per_pixel");
  if (material.seed != g.seed) differs("seed");
  if (material.flash_strength != g.flash_strength) differs("flash_strength");
  if (material.flash_elevation_deg != g.flash_elevation_deg) differs("flash_elevation_deg");
  if (material.flash_azimuth_deg != g.flash_azimuth_deg) differs("flash_azimuth_deg");
  if (material.sun_direction.has_value() != g.sun_direction.has_value() ||
      (g.sun_direction && *material.sun_direction != *g.sun_direction))
    differs("sun_direction");
  if (material.sun_strength != g.sun_strength) differs("sun_strength");
}

HairImage DualReshader::shade(const HairRenderOptions& material) const {
  material.validate();
  check_same_geometry(material);
  return shade(material, build_dual_scattering_tables(material));
}

HairImage DualReshader::shade(const HairRenderOptions& material,
                              const DualScatteringTables& tables) const {
  material.validate();
  check_same_geometry(material);
  HairRenderOptions resolved = material;
  resolved.samples_per_pixel = geometry_options_.samples_per_pixel;
  const detail::DualShading shading(resolved, tables);
  HairImage out{Image(width_, height_, 3), Image(width_, height_, 1), Image(width_, height_, 1)};
  const int spp = *resolved.samples_per_pixel;
  const std::size_t lights_per_sample = std::size_t(light_count_);
  parallel_for(
      0, std::size_t(height_),
      [&](std::size_t row) {
        const int y = int(row);
        for (int x = 0; x < width_; ++x) {
          detail::PixelAccumulator pixel;
          const std::size_t first = (std::size_t(y) * std::size_t(width_) + x) * spp;
          for (int k = 0; k < spp; ++k) {
            const std::size_t i = first + std::size_t(k);
            const detail::DualSurfaceSample& surface = surfaces_[i];
            const Rgb radiance = shading.shade(
                surface, std::span<const detail::DualLightSample>(
                             lights_.data() + i * lights_per_sample, lights_per_sample));
            pixel.add(radiance, surface.kind != detail::DualHitKind::kMiss,
                      surface.kind == detail::DualHitKind::kMesh ? HairHitKind::kMesh
                                                                 : HairHitKind::kStrand);
          }
          pixel.store(out, x, y, resolved);
        }
      },
      1);
  return out;
}

std::size_t DualReshader::bytes_per_sample() const {
  return sizeof(detail::DualSurfaceSample) +
         std::size_t(light_count_) * sizeof(detail::DualLightSample);
}

std::size_t DualReshader::memory_bytes() const {
  return surfaces_.capacity() * sizeof(detail::DualSurfaceSample) +
         lights_.capacity() * sizeof(detail::DualLightSample);
}

}  // namespace hairfab
