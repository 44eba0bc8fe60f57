// The orientation data term of Luo et al. 2012 sec. 3 ("Partial geometry
// construction"), evaluated as a plane sweep:
//
//   E_d(D) = sum_p sum_l C^(l)(p, D(p)),
//   C^(l)(p, D) = sum_{v in adjacent views} d(O_ref^(l)(p), O_v^(l)(P_v(p, D)))
//
// O^(l) = exp(2 i theta) is the orientation field of pyramid level l (the
// complex form makes theta and theta + pi the same), P_v(p, D) the projection
// into view v of the reference pixel p lifted to depth D. A strand seen from
// two cameras does not keep its image angle: the seminar's "exp(..) is for
// influence of camera pair's different tilting angles". Here the reference
// orientation is carried into view v by the Jacobian of the plane-induced
// homography of the fronto-parallel plane at depth D (a unit step along the
// reference orientation, lifted to that plane and projected into v, gives the
// angle theta' it must have there), so
//
//   d = 1 - Re(exp(2 i theta') conj(O_v)),  O_v = c_v exp(2 i theta_v)
//
// in [0, 2]: 0 for the same line, 2 for perpendicular ones, 1 where view v
// has no confident orientation (c_v = 0). A projection outside view v's
// image or hair mask costs outside_cost (ours: 2, the perpendicular cost;
// the visual-hull constraint). The per-view costs are averaged.
#pragma once

#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct OrientationCostOptions {
  double outside_cost = 2.0;
  bool tilt_correction = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("outside_cost", s.outside_cost,
      {.min = 0, .max = 10, .help = "cost of a projection outside a neighbour's image or hair mask",
       .ref = "ours: 2, the cost of perpendicular orientations"});
    v("tilt_correction", s.tilt_correction,
      {.help = "carry the reference orientation through the homography's Jacobian",
       .ref = "Luo et al. 2012 sec. 3: the camera pair's tilt"});
  }
};

// One view's orientation field at one pyramid level, ready for sampling.
struct OrientationView {
  Camera camera;  // scaled to the level's image size (Camera::resized)
  Image field;    // 3 channels: c cos 2 theta, c sin 2 theta, valid (see complex_orientation)
};

// (angle, confidence, valid) -> (c cos 2 theta, c sin 2 theta, valid): orient/'s
// complex orientation O (orientation_complex), which unlike the angle may be
// interpolated, with the valid channel that renormalises samples at the
// mask's border. Throws InvalidData naming a non-finite pixel.
Image complex_orientation(const Image& angle_confidence_valid);

// A cost volume over one image grid, label-major: cost[l] is a width x height
// slice (row-major). Pixels with active = 0 hold 0.
struct CostVolume {
  int width = 0, height = 0;
  std::vector<std::vector<float>> cost;  // [label][y * width + x]
  std::vector<std::uint8_t> active;      // y * width + x
  int labels() const { return static_cast<int>(cost.size()); }
};

// C^(l) for the reference's pixels inside `reference_mask` (1 channel, the
// level's size; > 0.5 = hair) at each depth of `depths` (camera z of the
// reference). Cameras must be undistorted (InvalidArgument otherwise).
CostVolume orientation_cost_volume(const OrientationView& reference, const Image& reference_mask,
                                   const std::vector<OrientationView>& neighbours, const std::vector<double>& depths,
                                   const OrientationCostOptions& options = {});

}  // namespace hairfab
