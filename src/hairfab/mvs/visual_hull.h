// The masks' visual hull (Laurentini 1994), which bounds where hair can be:
// the default depth range of each reference view's plane sweep (issue 12:
// "The depth range defaults to the masks' visual hull") and the subject's
// centre for view grouping.
//
// Voxels of a cube around the point nearest to all optical axes (every view
// of a capture looks at the subject) are carved by the hair masks. A hair
// mask is not a silhouette: the head hides hair behind it (a voxel of the
// back hair projects onto the face in the front views). So a voxel is carved
// only when more than `max_outside_fraction` of the views see it outside
// their mask (a projection outside a view's frame counts as outside: the
// rigs frame the whole subject, so the cube's far corners, in frame mostly
// for views that look at them through the subject, are carved) (ours: 0.25, which keeps the back of the
// head in tpose32 and ring8, where at most a quarter of the views look at
// the face through it). A voxel's test looks at the mask in a window of its
// projected radius (conservative: thin strands are not carved).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct VisualHullOptions {
  int resolution = 64;
  double max_outside_fraction = 0.25;
  double padding = 0.05;
  double range_quantile = 0.005;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("resolution", s.resolution, {.min = 8, .max = 512, .help = "voxels along each side of the carved cube",
                                   .ref = "ours: 64 (4 mm voxels on a 25 cm head)"});
    v("max_outside_fraction", s.max_outside_fraction,
      {.min = 0, .max = 1, .max_exclusive = true,
       .help = "carve a voxel when more than this fraction of the views seeing it see it outside their mask",
       .ref = "ours: 0.25 (the head occludes hair in the remaining views)"});
    v("padding", s.padding, {.min = 0, .max = 1, .help = "depth range padding, fraction of its length",
                             .ref = "ours"});
    v("range_quantile", s.range_quantile,
      {.min = 0, .max = 0.25, .help = "depth range = these quantiles of the hull voxels' depths (robust ends)",
       .ref = "ours"});
  }
};

struct VisualHull {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // the carved cube
  double voxel = 0;                         // voxel edge length
  std::vector<Eigen::Vector3d> centres;     // voxels kept
  int resolution = 0;                       // voxels along each side
  std::vector<std::uint8_t> occupied;       // resolution^3, x fastest: 1 = kept
  bool occupied_at(const Eigen::Vector3d& p) const;  // false outside the cube
  Eigen::Vector3d centre() const;           // mean of the kept voxels
};

// Throws InvalidArgument when masks and views differ in number or a mask is
// empty or of another size than its camera, InvalidData when nothing is left
// (masks that select no hair, cameras that do not look at a common point).
VisualHull carve_visual_hull(const Scene& scene, const std::vector<Image>& masks,
                             const VisualHullOptions& options = {});

// (near, far) camera z of the hull's voxels that project into `camera`'s
// mask (the range_quantile and 1 - range_quantile quantiles), padded; (0, 0)
// when none does.
std::pair<double, double> hull_depth_range(const VisualHull& hull, const Camera& camera, const Image& mask,
                                           const VisualHullOptions& options = {});

// The camera-z interval [first, last] of the hull along the ray through
// `pixel` (COLMAP coordinates) between depths near and far, sampled every
// half voxel; (0, 0) when the ray misses it. Per pixel, this is where hair
// can be: the mvs data term prices depths outside it (ours, the issue's "the
// depth range defaults to the masks' visual hull", per pixel).
std::pair<double, double> hull_ray_interval(const VisualHull& hull, const Camera& camera, const Eigen::Vector2d& pixel,
                                            double near, double far);

}  // namespace hairfab
