// Re-shading one hairstyle with many fibre materials under the dual
// scattering integrator (dual_scattering.h): the appearance database renders
// the same geometry, camera and lights thousands of times with only the
// scattering parameters changed (issue 4, "Re-shading").
//
// DualReshader traces, once, everything of render_hair_dual that depends on
// geometry: per camera sample (pixel x, y, sample k; the same jittered rays
// and per-pixel random streams) the first-hit kind; for strand hits the
// offset h, the eye direction in the local fibre frame and, per light (flash,
// then sun), the local light direction, its unshadowed irradiance (1/d^2
// folded in), the number of fibres the shadow ray crosses (or "blocked by
// the head") and the random numbers of the forward-scattering terms; for head
// hits the shadowed direct-light factor sum cos E / pi. shade() then only
// evaluates the BSDF and the dual scattering tables, with the very code
// render_hair_dual runs per sample (detail::DualShading), so its image is
// bit for bit the image render_hair_dual gives for the same options.
//
// Memory: 24 bytes per sample plus 40 per light and sample, so 64 bytes with
// the default flash only (640x480 at 4 spp: 79 MB) and 104 with flash and
// sun (128 MB); see memory_bytes().
//
// What shade()'s options may change: the model and its parameters
// (marschner, chiang: absorption, lobe widths, eta, ...), head_albedo,
// background, exposure, and environment and max_bounces (not used by the
// dual integrator). What must equal the construction's (InvalidArgument
// otherwise): samples_per_pixel, seed (the rays and random numbers), and the
// lights: flash_strength, flash_elevation_deg, flash_azimuth_deg,
// sun_direction, sun_strength.
// The scene and camera are fixed at construction (not referenced later).
#pragma once

#include <cstddef>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/render/dual_scattering.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/hair_scene.h"

namespace hairfab {

class DualReshader {
 public:
  // Traces every camera and shadow ray of render_hair_dual(scene, camera,
  // options) (the material parts of options are ignored). Throws
  // InvalidArgument for bad options or camera.
  DualReshader(const HairScene& scene, const Camera& camera, const HairRenderOptions& options);

  // = render_hair_dual(scene, camera, material) bit for bit, for the scene
  // and camera of construction. Throws InvalidArgument if material is
  // invalid or differs from the construction's options in a geometry option
  // (see the header comment). The first builds the material's tables (tens
  // of milliseconds); the second takes them (they must belong to material's
  // model and parameters).
  HairImage shade(const HairRenderOptions& material) const;
  HairImage shade(const HairRenderOptions& material, const DualScatteringTables& tables) const;

  // Throws InvalidArgument naming the first geometry option of `material`
  // that differs from the construction's.
  void check_same_geometry(const HairRenderOptions& material) const;

  int width() const { return width_; }
  int height() const { return height_; }
  int samples_per_pixel() const { return *geometry_options_.samples_per_pixel; }
  int light_count() const { return light_count_; }
  // Bytes of cached state per camera sample, and in all.
  std::size_t bytes_per_sample() const;
  std::size_t memory_bytes() const;

 private:
  HairRenderOptions geometry_options_;
  int width_ = 0, height_ = 0;
  int light_count_ = 0;
  // Sample (x, y, k) at index (y * width + x) * spp + k; its lights at
  // [index * light_count, (index + 1) * light_count) (filled for strand hits).
  std::vector<detail::DualSurfaceSample> surfaces_;
  std::vector<detail::DualLightSample> lights_;
};

}  // namespace hairfab
