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

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/hair_scene.h"

namespace hairfab {

struct SyntheticCaptureOptions {
  // The photographs: render_hair with these options (dual scattering with
  // the flash at each camera and 4 samples per pixel by default); the seed
  // of view i is render.seed + i.
  HairRenderOptions render;
  // Skip the photographs (ground truth only; color stays empty).
  bool render_images = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("render", s.render);
    v("render_images", s.render_images,
      {.help = "Ground truth and cameras only, no photographs (fast)", .flag = "no-images"});
  }
  void validate() const;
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
// is refused, the ground truth would not match its images).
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
