// Which views are matched with which (Luo et al. 2012 sec. 6): their rig
// takes "8 groups of 32 views", each group 4 cameras "in a T-pose: center,
// left, right and bottom", 10 degrees apart; one partial depth map is built
// per group, in its centre view, from the other three. The bottom camera
// extends the baselines vertically: orientation stereo is blind along the
// epipolar lines (a strand parallel to them matches at every depth), so the
// neighbours' epipolar directions must span a wide range of angles.
//
// group_views finds those groups without being told the rig:
//   1. T-clusters: the connected components of the graph joining views whose
//      baseline angle (seen from the subject's centre) is at most
//      max_baseline_deg. A component of 3 to 5 views is a rig cluster; its
//      reference is the member with the smallest largest angle to the others
//      (the T's centre), its other members the neighbours.
//   2. Otherwise (views not in such clusters: a ring, a dome), every view is a
//      reference and takes up to max_neighbours views with baselines in
//      [min_baseline_deg, max_baseline_deg], chosen greedily to widen the span
//      of their epipolar directions.
// A group is usable when its epipolar directions span >= min_epipolar_span_deg
// (ours, after the T-pose: left/right give 0 deg, bottom 90 deg); otherwise it
// is kept with usable = false and the pipeline skips it with a warning.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct ViewGroupOptions {
  double min_baseline_deg = 5;
  double max_baseline_deg = 25;
  double min_epipolar_span_deg = 60;
  int max_neighbours = 3;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("min_baseline_deg", s.min_baseline_deg,
      {.min = 0, .max = 90, .unit = "deg", .help = "smallest baseline angle of a neighbour",
       .ref = "ours: below 5 deg the depth resolution is poor"});
    v("max_baseline_deg", s.max_baseline_deg,
      {.min = 0, .max = 120, .min_exclusive = true, .unit = "deg",
       .help = "largest baseline angle of a neighbour (and of a rig cluster's edges)",
       .ref = "Luo et al. 2012 sec. 6: T-pose 10 deg apart, left-right 20"});
    v("min_epipolar_span_deg", s.min_epipolar_span_deg,
      {.min = 0, .max = 90, .unit = "deg", .help = "the neighbours' epipolar directions must span this",
       .ref = "Luo et al. 2012 sec. 6: the bottom camera against orientation blindness"});
    v("max_neighbours", s.max_neighbours,
      {.min = 1, .max = 16, .help = "neighbours per reference outside rig clusters",
       .ref = "Luo et al. 2012: 3 (4 views per group)"});
  }
  void validate() const;
};

struct ViewGroup {
  int reference = 0;
  std::vector<int> neighbours;
  bool rig_cluster = false;         // found as a T-cluster (rule 1)
  double epipolar_span_deg = 0;     // range of the neighbours' epipolar directions, [0, 90]
  bool usable = false;              // >= 1 neighbour and span >= min_epipolar_span_deg
};

// The baseline angle between two cameras seen from `centre`, degrees.
double baseline_angle_deg(const Camera& a, const Camera& b, const Eigen::Vector3d& centre);

// Direction (radians, [0, pi), on-screen counter-clockwise from +x as the
// orientation fields) of the epipolar lines in `reference` near the image
// point of `centre`, induced by `other`.
double epipolar_direction(const Camera& reference, const Camera& other, const Eigen::Vector3d& centre);

// Groups of the scene's views, references in view order. `centre` is the
// subject's centre (e.g. the visual hull's). Throws InvalidArgument for bad
// options or fewer than 2 views.
std::vector<ViewGroup> group_views(const Scene& scene, const Eigen::Vector3d& centre,
                                   const ViewGroupOptions& options = {});

}  // namespace hairfab
