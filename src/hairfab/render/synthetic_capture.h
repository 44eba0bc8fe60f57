// Synthetic multi-view hair captures: for each camera of a rig
// (render/capture_rig.h), a flash-lit photograph of the hair (the dual
// scattering renderer of Zinke et al. 2008, render/dual_scattering.h, flash
// beside each lens as in Bonneel et al. 2009's photographs) and the ground
// truth that a real capture lacks: the hair mask, the depth and normal of the
// true hair surface, and the 2D orientation field of the strands (the
// quantity Paris et al. 2004 and Luo et al. 2012 estimate with oriented
// filters). These are the test inputs of the stylization (Echevarria et al.
// 2014) and multi-view reconstruction (Luo et al. 2012) pipelines.
//
// The studio (render/capture_studio.h; issue 12, captures that a real
// client can calibrate): light = flash (the default, above) or fixed, one
// large area light fixed in the world for every view, as Luo et al. 2012
// sec. 6's rig ("A large area light source was used"); backdrop = plain
// (the default: render.background where rays miss, render.head_albedo) or
// textured: a finite textured sphere around the scene and a textured head,
// so that SIFT matches across views and COLMAP calibrates the rig from the
// photographs. Either non-default choice is rendered with the dual
// integrator's per-sample code (render_hair_dual's rays, random streams and
// hair shading; only the light and the non-hair radiance differ), so a
// strand hit under the flash gives the same radiance with either backdrop.
// The ground truth below is the same whatever the studio.
//
// Ground truth is traced with one ray through each pixel centre (COLMAP's
// (x + 0.5, y + 0.5)), against the same HairScene the photograph uses:
//   mask         1 where the ray's first hit is a fibre, else 0 (a head hit
//                first, or nothing). Binary, so mask == (depth > 0) exactly;
//                the photograph's antialiased coverage is SyntheticView::
//                hair_coverage.
//   depth        camera-space z (distance along the optical axis, not along
//                the ray) of that fibre hit, in the strands' unit; 0 where
//                the mask is 0. Depth is of the hair only: the head is the
//                occluder, not the reconstruction target.
//   normal       world-space unit surface normal of the fibre at the hit
//                (facing the camera; HairHit::geometric_normal); 0 elsewhere.
//   orientation  3 channels: (angle, confidence, valid).
//                angle: the strand tangent at the hit projected into the
//                image (the exact derivative of the projection), as an
//                undirected angle in [0, pi), measured from the image's +x
//                (right) axis counter-clockwise as seen on screen (towards
//                the image top, i.e. -y in pixel coordinates): a strand
//                running from lower left to upper right on screen is pi/4,
//                a vertical one pi/2 (Paris et al. / Luo et al.'s undirected
//                orientation, theta and theta + pi the same).
//                confidence: |t - (t.r) r| for the unit tangent t and unit
//                ray r: 1 for a strand across the view, 0 for one pointing
//                at the camera (whose 2D orientation is meaningless).
//                valid: the mask. All three are 0 where the mask is 0.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class CaptureLight { kFlash, kFixed };
enum class CaptureBackdrop { kPlain, kTextured };

template <>
struct EnumNames<CaptureLight> {
  static constexpr std::array<std::pair<CaptureLight, std::string_view>, 2> kNames{
      {{CaptureLight::kFlash, "flash"}, {CaptureLight::kFixed, "fixed"}}};
};
template <>
struct EnumNames<CaptureBackdrop> {
  static constexpr std::array<std::pair<CaptureBackdrop, std::string_view>, 2> kNames{
      {{CaptureBackdrop::kPlain, "plain"}, {CaptureBackdrop::kTextured, "textured"}}};
};

// The fixed area light (capture_studio.h's FixedAreaLight). Luo et al. give
// only "a large area light source"; its placement and size are ours: front
// and above the face, as a key light, 25 degrees in angular radius (a large
// softbox a few metres away), 8 scene radii from the centre (outside the
// cameras, which sit 3 to 5 scene radii away).
struct FixedLightOptions {
  float elevation_deg = 45.f;
  float azimuth_deg = 0.f;
  float distance = 8.f;
  float angular_radius_deg = 25.f;
  float strength = 1.f;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("elevation_deg", s.elevation_deg,
      {.min = -90, .max = 90, .unit = "deg",
       .help = "Fixed light: elevation of its centre seen from the subject",
       .ref = "ours (Luo et al. 2012 sec. 6 give no placement)"});
    v("azimuth_deg", s.azimuth_deg,
      {.min = -360, .max = 360, .unit = "deg",
       .help = "Fixed light: azimuth, 0 = the face (+z), 90 = +x",
       .ref = "ours"});
    v("distance", s.distance,
      {.min = 1, .max = 1000, .min_exclusive = true,
       .help = "Fixed light: distance of the disc from the scene centre, in scene radii",
       .ref = "ours"});
    v("angular_radius_deg", s.angular_radius_deg,
      {.min = 0, .max = 80, .min_exclusive = true, .unit = "deg",
       .help = "Fixed light: angular radius of the disc seen from the scene centre",
       .ref = "Luo et al. 2012 sec. 6: a large area light; the size is ours"});
    v("strength", s.strength,
      {.min = 0,
       .help = "Fixed light: irradiance at the scene centre (1: well exposed, as the flash's)"});
  }
};

struct SyntheticCaptureOptions {
  // The photographs: render_hair with these options (dual scattering with
  // the flash at each camera and 4 samples per pixel by default); the seed
  // of view i is render.seed + i.
  HairRenderOptions render;
  // Skip the photographs (ground truth only; color stays empty).
  bool render_images = true;
  // flash: render.flash_* beside each lens; fixed: fixed_light, and no flash
  // (render.sun_direction, when set, still adds its light).
  CaptureLight light = CaptureLight::kFlash;
  FixedLightOptions fixed_light;
  // plain: render.background and render.head_albedo; textured: a backdrop
  // sphere of backdrop_radius scene radii (every camera must be inside it)
  // and a textured head, seeded by render.seed.
  CaptureBackdrop backdrop = CaptureBackdrop::kPlain;
  float backdrop_radius = 6.f;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("render", s.render);
    v("render_images", s.render_images,
      {.help = "Ground truth and cameras only, no photographs (fast)", .flag = "no-images"});
    v("light", s.light,
      {.help = "flash (beside each lens, moves with the camera) or fixed (one large area light "
               "fixed in the world, the same for every view)",
       .ref = "Bonneel et al. 2009 sec. 4.2; Luo et al. 2012 sec. 6",
       .flag = "light"});
    v("fixed_light", s.fixed_light);
    v("backdrop", s.backdrop,
      {.help = "plain (constant background, uniform head) or textured (a textured sphere around "
               "the scene and a textured head, for feature matching and SfM calibration)",
       .ref = "ours (issue 12: captures that COLMAP can calibrate)",
       .flag = "backdrop"});
    v("backdrop_radius", s.backdrop_radius,
      {.min = 1, .max = 1000, .min_exclusive = true,
       .help = "Textured backdrop: radius of its sphere in scene radii (must enclose the cameras)",
       .ref = "ours: finite, so that its matches carry parallax"});
  }
  // The ranges above; a fixed light or a textured backdrop needs the dual
  // integrator (the path tracer has neither).
  void validate() const;
  // Whether the studio differs from the flash and the plain backdrop.
  bool custom_studio() const {
    return light != CaptureLight::kFlash || backdrop != CaptureBackdrop::kPlain;
  }
};

struct SyntheticView {
  Image color;          // linear RGB photograph (empty when !render_images)
  Image hair_coverage;  // 1 channel: the photograph's antialiased hair alpha
  Image mask;           // 1 channel, {0, 1}
  Image depth;          // 1 channel, camera z, 0 = no hair
  Image normal;         // 3 channels, world-space unit normal, 0 = no hair
  Image orientation;    // 3 channels: angle in [0, pi), confidence, valid
};

// Ground truth and photograph of one view. Throws InvalidArgument for bad
// options or camera (only pinhole models: a SIMPLE_RADIAL camera with k1 != 0
// is refused, the ground truth would not match its images; with a textured
// backdrop, a camera outside the backdrop sphere).
SyntheticView render_synthetic_view(const HairScene& scene, const Camera& camera,
                                    const SyntheticCaptureOptions& options = {},
                                    std::size_t view_index = 0);

// The projected tangent angle convention above, for a world point and unit
// tangent seen by `camera` (x in [0, pi)); nullopt behind the camera or when
// the tangent projects to (almost) a point.
std::optional<float> projected_orientation(const Camera& camera, const Eigen::Vector3d& point,
                                           const Eigen::Vector3d& tangent);

// Renders every view of a rig in order, calling `sink(index, view)` as each
// is done (so a writer keeps one view in memory at a time) and logging
// progress on stderr.
void render_synthetic_capture(const HairScene& scene, const Scene& rig,
                              const SyntheticCaptureOptions& options,
                              const std::function<void(std::size_t, const SyntheticView&)>& sink);

// A capture folder, what `hairfab capture` and hairfab.capture write
// (docs/render.md): sparse/0/ (the rig's cameras as a COLMAP text model),
// strands.data, head.obj (when there is a head), and per view images/
// (sRGB PNG, when options.render_images), masks/ (PNG), depth/, normals/
// and orientation/ (EXR), named by capture_view_name. Throws IoError.
void write_synthetic_capture(const HairScene& scene, const Strands& strands, const TriMesh* head,
                             const Scene& rig, const SyntheticCaptureOptions& options,
                             const std::filesystem::path& dir);

}  // namespace hairfab
