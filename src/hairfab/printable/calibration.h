// Calibration (Chen et al. section 4.1, Algorithm 1 line 2): the pipeline
// works in a canonical frame with the top of the head along +y and the face
// along +z, because contour extraction projects onto the xz and xy planes.
// Hair files differ (y-up or z-up, front +z or -y, ...), so the frame is
// detected from the strands (calibration.cpp), "up" from the first cue that
// applies:
//  1. ground: assets placed in a scene stand on the plane through the
//     origin (all points on one side of it along up, the two horizontal
//     ranges straddling 0; TressFX characters such as sintel, ratboy);
//  2. scalp cap: the roots lie on a cap on top of the head, so the
//     direction from a sphere fitted to the roots to the roots' mean (when
//     the fit is good and the cap off-centre);
//  3. gravity: strands hang from their roots (tips below on average).
// "Front": the face has no roots, so the scalp's edge is higher at the
// forehead than at the nape (horizontal root position correlates with
// height, positively towards the front); for a symmetric cap, opposite to
// the roots' horizontal offset from the sphere's centre. Both are snapped
// to the nearest signed coordinate axes (files use axis-aligned
// conventions); the user may override either (e.g. for a ball of fur, which
// has neither).
#pragma once

#include <Eigen/Core>
#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct CalibrationOptions {
  // Signed axis names "+x", "-x", "+y", "-y", "+z", "-z" of the input's up
  // and front directions; empty = detect. When both are given they must be
  // perpendicular.
  std::string up;
  std::string front;
  // Do not detect: assume the canonical frame (+y up, +z front) unless
  // overridden above; an axis left empty takes its canonical value, or,
  // when that collides with the given one, the z-up convention's (up +z,
  // front -y; up -z pairs with front +y).
  bool assume_canonical = false;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("up", s.up, {.help = "the input's up axis (+x, -x, +y, -y, +z or -z; empty = detect)",
                   .ref = "Chen et al. sec. 4.1: +y top", .flag = "up"});
    v("front", s.front, {.help = "the input's front axis (empty = detect)",
                         .ref = "Chen et al. sec. 4.1: +z front", .flag = "front"});
    v("assume_canonical", s.assume_canonical, {.help = "do not detect: +y up, +z front unless given"});
  }
  // The fields, and: up and front are signed axis names, perpendicular.
  void validate(const std::string& path = "calibration") const;
};

struct Calibration {
  // canonical = rotation * input (a proper rotation; identity when the input
  // is already canonical). Apply rotation.transpose() to go back.
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  std::string up = "+y";     // input axis that became +y
  std::string front = "+z";  // input axis that became +z
  bool detected = false;     // whether either axis was detected (not assumed or given)
};

// Throws InvalidArgument for bad options and InvalidData for strands with
// fewer than 4 non-degenerate strands (nothing to detect from).
Calibration calibrate(const Strands& strands, const CalibrationOptions& options = {});

// Rotated copy of the strands (positions; attributes follow unchanged).
Strands rotate_strands(const Strands& strands, const Eigen::Matrix3f& rotation);

}  // namespace hairfab
