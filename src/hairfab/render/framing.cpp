// Framing; see framing.h.
#include "hairfab/render/framing.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {

void FramingOptions::validate() const {
  validate_fields(*this, "framing");
  if (!(up.norm() > 0))
    throw InvalidArgument("framing.up", "must not be zero", InvalidArgument::kSentence);
}

std::optional<Eigen::Vector3d> view_direction(std::string_view name) {
  if (name == "front") return Eigen::Vector3d::UnitZ();
  if (name == "back") return -Eigen::Vector3d::UnitZ();
  if (name == "left") return Eigen::Vector3d::UnitX();
  if (name == "right") return -Eigen::Vector3d::UnitX();
  if (name == "top") return Eigen::Vector3d::UnitY();
  return std::nullopt;
}

Camera frame_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                 const Eigen::Vector3d& direction, int width, int height,
                 const FramingOptions& options) {
  options.validate();
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    throw InvalidArgument("resolution", "must be within 1..65536 pixels per side, got " +
                                            std::to_string(width) + "x" + std::to_string(height));
  if (!direction.allFinite() || !(direction.norm() > 0))
    throw InvalidArgument("direction", "must be a finite non-zero vector");
  if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() < 0)
    throw InvalidArgument("bounds", "the box is empty or not finite");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const Eigen::Vector3d d = direction.normalized();
  // Looking straight along `up` (a top view) needs another up: the back of
  // the head (-z) is at the image top.
  Eigen::Vector3d up = options.up.normalized();
  if (std::abs(d.dot(up)) > 0.999) up = -Eigen::Vector3d::UnitZ();
  // The camera basis (right, up, towards the camera) of look_at.
  const Eigen::Vector3d right = (-d).cross(up).normalized();
  const Eigen::Vector3d image_up = right.cross(-d);
  const double tan_v = std::tan(0.5 * options.vertical_fov_deg * M_PI / 180.0);
  const double tan_h = tan_v * double(width) / double(height);
  // The nearest distance at which every corner projects inside the image,
  // shrunk by the margin: |x| / (D - z) <= tan / margin per axis.
  double distance = 1e-9;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c =
        Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()) -
        centre;
    const double z = c.dot(d);
    distance = std::max({distance, z + options.margin * std::abs(c.dot(right)) / tan_h,
                         z + options.margin * std::abs(c.dot(image_up)) / tan_v});
  }
  // A flat box seen edge-on still needs room in front of it.
  distance = std::max(distance, 1e-3 * (hi - lo).norm() + (hi - lo).norm() * 0.5);
  return Camera::look_at(centre + distance * d, centre, up, options.vertical_fov_deg, width,
                         height);
}

}  // namespace hairfab
