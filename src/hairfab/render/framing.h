// Framing: a pinhole camera that shows a bounding box whole, from a named
// view direction. Previews of every pipeline's output and the synthetic
// capture rigs start from it.
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "hairfab/core/camera.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct FramingOptions {
  double vertical_fov_deg = 30.0;
  double margin = 1.1;
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("vertical_fov_deg", s.vertical_fov_deg,
      {.min = 0,
       .max = 170,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "Vertical field of view",
       .flag = "fov"});
    v("margin", s.margin,
      {.min = 1, .help = "the box spans at most 1 / margin of the width and height"});
    v("up", s.up, {.help = "world up (+y for every hairfab pipeline), non-zero"});
  }
  // The ranges above; up must not be zero.
  void validate() const;
};

// Unit direction from the object towards the camera for a named view, in the
// +y up, +z front convention of hairfab's hair: front (+z), back (-z),
// left (the subject's left, +x), right (-x), top (+y). nullopt for other
// names.
std::optional<Eigen::Vector3d> view_direction(std::string_view name);

// Camera at the given direction (from the box centre towards the eye; need
// not be unit) looking at the centre of [lo, hi], at the nearest distance
// at which all eight corners of the box project inside the image (with the
// margin), and never inside the box's bounding sphere. Throws
// InvalidArgument for a bad size, a zero or non-finite direction, or an
// empty / non-finite box.
Camera frame_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                 const Eigen::Vector3d& direction, int width, int height,
                 const FramingOptions& options = {});

}  // namespace hairfab
