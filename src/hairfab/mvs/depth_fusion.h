// Fusion of the partial depth maps into oriented hair points (Luo et al.
// 2012 sec. 4, "Partial depth maps from different views are merged
// together"; the seminar keeps no detail of the merge, so the rules are
// ours, in the usual depth-map-fusion form of Merrell et al. 2007):
//
//   consistency  a pixel's point X of reference r is checked against every
//                other reference s whose depth map covers its projection:
//                |z_s(X) - D_s| <= depth_tolerance z agrees, X in front of
//                D_s by more (free space seen through) conflicts, behind is
//                occlusion (no vote). Kept: at least min_agreeing agreements
//                and no more conflicts than agreements; a point that no
//                other reference covers is kept (keep_unverified), since the
//                groups of a rig overlap only partly.
//   direction    Luo's 3D orientation: each view v that sees X with a
//                confident 2D orientation theta_v gives the plane through its
//                centre that contains the image line of theta_v; the strand's
//                tangent lies in every such plane, so it is the eigenvector
//                of the smallest eigenvalue of sum_v c_v n_v n_v^T (n_v the
//                planes' unit normals). Needs >= 2 views with distinct
//                planes (the eigenvalue gap is the point's confidence).
//   normal       from the depth map's central differences, facing the camera.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct FusionOptions {
  double depth_tolerance = 0.01;
  int min_agreeing = 1;
  bool keep_unverified = true;
  double min_direction_confidence = 0.05;
  double min_view_confidence = 0.2;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("depth_tolerance", s.depth_tolerance,
      {.min = 0, .max = 1, .min_exclusive = true, .help = "relative depth agreement of two depth maps",
       .ref = "ours: 1 % (5 mm at 50 cm)"});
    v("min_agreeing", s.min_agreeing, {.min = 0, .max = 64, .help = "other depth maps that must agree",
                                       .ref = "ours"});
    v("keep_unverified", s.keep_unverified,
      {.help = "keep points that no other depth map covers", .ref = "ours: groups overlap only partly"});
    v("min_direction_confidence", s.min_direction_confidence,
      {.min = 0, .max = 1, .help = "drop points whose 3D direction is this ambiguous (eigenvalue gap)",
       .ref = "ours"});
    v("min_view_confidence", s.min_view_confidence,
      {.min = 0, .max = 1, .help = "2D orientation confidence a view needs to vote on a direction",
       .ref = "ours"});
  }
};

// What fusion knows of one view: its camera at the depth map's size, its
// complex orientation field (orientation_cost.h) at that size, and its
// depth map (empty for views that are no reference).
struct FusionView {
  Camera camera;
  Image orientation;  // 3 channels: c cos 2 theta, c sin 2 theta, valid
  Image depth;        // 1 channel camera z, 0 = none; or empty
  Image cost;         // matching cost per pixel (reported), or empty
};

struct HairPoint {
  Eigen::Vector3f position, normal, direction;
  float confidence = 0;  // of the direction, [0, 1]
  int view = 0;          // the reference it came from
  int pixel = -1;        // y * width + x in that reference's depth map (-1: unknown, e.g. read from a file)
};

struct FusionStats {
  std::size_t candidates = 0, kept = 0, conflicting = 0, unverified = 0, ambiguous = 0;
};

// Points of every reference's depth map (`views[i].depth` non-empty), in
// reference order, row-major. The direction votes come from all views.
std::vector<HairPoint> fuse_depth_maps(const std::vector<FusionView>& views, const FusionOptions& options = {},
                                       FusionStats* stats = nullptr);

// The tangent of a strand at X from the 2D orientations of the views that
// see it (the rule above); confidence 0 when fewer than two views vote.
Eigen::Vector3d direction_from_views(const Eigen::Vector3d& x, const std::vector<FusionView>& views,
                                     double min_view_confidence, double* confidence);

}  // namespace hairfab
