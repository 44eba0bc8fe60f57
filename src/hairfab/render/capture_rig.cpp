// Capture rigs; see capture_rig.h.
#include "hairfab/render/capture_rig.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

constexpr double kDegree = M_PI / 180.0;

// Unit direction from the subject towards a camera at azimuth `azimuth_deg`
// (0 = front, +z; 90 = the subject's left, +x) and elevation `elevation_deg`.
Eigen::Vector3d spherical_direction(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kDegree, e = elevation_deg * kDegree;
  return {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
}

// World up for a camera looking along -direction; a camera looking straight
// down (or up) takes -z (the back of the head at the image top), as frame_box.
Eigen::Vector3d up_for(const Eigen::Vector3d& direction) {
  if (std::abs(direction.dot(Eigen::Vector3d::UnitY())) > 0.999) return -Eigen::Vector3d::UnitZ();
  return Eigen::Vector3d::UnitY();
}

// Rotation world -> camera of a camera on `direction` looking at the centre
// (Camera::look_at's basis).
Eigen::Matrix3d look_at_rotation(const Eigen::Vector3d& direction) {
  return Camera::look_at(direction, Eigen::Vector3d::Zero(), up_for(direction), 30.0, 2, 2)
      .rotation;
}

}  // namespace

std::string_view capture_rig_name(CaptureRig rig) {
  return enum_name(rig);
}

std::optional<CaptureRig> parse_capture_rig(std::string_view name) {
  return parse_enum<CaptureRig>(name);
}

std::vector<CaptureRig> all_capture_rigs() {
  return {CaptureRig::kRing8, CaptureRig::kTPose32, CaptureRig::kDome40};
}

int capture_rig_size(CaptureRig rig) {
  switch (rig) {
    case CaptureRig::kRing8: return 8;
    case CaptureRig::kTPose32: return 32;
    case CaptureRig::kDome40: return 40;
  }
  return 0;
}

void CaptureRigOptions::validate() const {
  validate_fields(*this, "rig");
  const double horizontal_fov_deg =
      2 * std::atan(std::tan(0.5 * vertical_fov_deg * kDegree) * width / height) / kDegree;
  if (!(rotation_jitter_deg < 0.25 * std::min(vertical_fov_deg, horizontal_fov_deg)))
    throw InvalidArgument(
        "rig.rotation_jitter_deg",
        "must be below a quarter of the field of view (" +
            detail::format_number(0.25 * std::min(vertical_fov_deg, horizontal_fov_deg)) +
            "), got " + detail::format_number(rotation_jitter_deg),
        InvalidArgument::kSentence);
}

std::vector<Eigen::Vector3d> capture_rig_directions(CaptureRig rig,
                                                    const CaptureRigOptions& options) {
  options.validate();
  std::vector<Eigen::Vector3d> out;
  switch (rig) {
    case CaptureRig::kRing8:
      for (double elevation : {options.ring_low_elevation_deg, options.ring_high_elevation_deg})
        for (double azimuth : {0.0, 90.0, 180.0, 270.0})  // front, left, back, right
          out.push_back(spherical_direction(azimuth, elevation));
      break;
    case CaptureRig::kTPose32: {
      std::vector<Eigen::Vector3d> centres;
      for (int k = 0; k < 5; ++k) centres.push_back(spherical_direction(72.0 * k, 0.0));
      for (int k = 0; k < 3; ++k) centres.push_back(spherical_direction(36.0 + 120.0 * k, 45.0));
      const double s = options.tpose_spacing_deg * kDegree;
      for (const Eigen::Vector3d& d : centres) {
        const Eigen::Matrix3d r = look_at_rotation(d);
        const Eigen::Vector3d image_right = r.row(0).transpose();
        const Eigen::Vector3d image_up = -r.row(1).transpose();
        out.push_back(d);
        // The camera moves to the image's left / right: about image_up.
        out.push_back(Eigen::AngleAxisd(-s, image_up) * d);
        out.push_back(Eigen::AngleAxisd(s, image_up) * d);
        // Down: about image_right, d turning towards -image_up.
        out.push_back(Eigen::AngleAxisd(s, image_right) * d);
      }
      break;
    }
    case CaptureRig::kDome40: {
      const int n = 40;
      const double golden_angle_deg = 180.0 * (3.0 - std::sqrt(5.0));
      for (int i = 0; i < n; ++i) {
        const double elevation = std::asin((i + 0.5) / n) / kDegree;
        out.push_back(spherical_direction(golden_angle_deg * i, elevation));
      }
      break;
    }
  }
  for (auto& d : out) d.normalize();
  return out;
}

std::string capture_view_name(std::size_t index, std::string_view extension) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "view_%03zu", index);
  return std::string(buffer) + std::string(extension);
}

Scene make_capture_rig(CaptureRig rig, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       const CaptureRigOptions& options) {
  options.validate();
  if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() < 0)
    throw InvalidArgument("bounds", "the box is empty or not finite");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const std::vector<Eigen::Vector3d> base = capture_rig_directions(rig, options);

  // Directions and orientations after the jitter; the distance comes last.
  std::vector<Eigen::Vector3d> directions;
  std::vector<Eigen::Matrix3d> rotations;
  for (std::size_t i = 0; i < base.size(); ++i) {
    Rng rng = Rng::for_item(options.seed, i);
    Eigen::Vector3d d = base[i];
    if (options.position_jitter_deg > 0) {
      const Eigen::Vector3d e1 = d.unitOrthogonal(), e2 = d.cross(e1);
      const double phi = rng.uniform(0, 2 * M_PI);
      const double angle = rng.uniform(0, options.position_jitter_deg) * kDegree;
      d = Eigen::AngleAxisd(angle, std::cos(phi) * e1 + std::sin(phi) * e2) * d;
    }
    d.normalize();
    Eigen::Matrix3d r = look_at_rotation(d);
    if (options.rotation_jitter_deg > 0) {
      Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
      if (!(axis.norm() > 1e-12)) axis = Eigen::Vector3d::UnitX();
      const double angle = rng.uniform(0, options.rotation_jitter_deg) * kDegree;
      r = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix() * r;
    }
    directions.push_back(d);
    rotations.push_back(r);
  }

  // One distance D for all views: the nearest at which every corner c of the
  // box projects inside every image with the margin. In camera coordinates a
  // corner is a - D b (a = R c, b = R d, b.z = -beta < 0), and the margin
  // condition margin |x| <= tan z is, per sign s, the linear inequality
  //   D (tan beta + s margin b.x) >= s margin a.x - tan a.z.
  const double tan_v = std::tan(0.5 * options.vertical_fov_deg * kDegree);
  const double tan_h = tan_v * double(options.width) / double(options.height);
  const double half_diagonal = 0.5 * (hi - lo).norm();
  double distance = std::max(1.001 * half_diagonal, 1e-6);
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const Eigen::Vector3d b = rotations[i] * directions[i];
    const double beta = -b.z();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c = Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                                                k & 4 ? hi.z() : lo.z()) -
                                centre;
      const Eigen::Vector3d a = rotations[i] * c;
      for (int axis = 0; axis < 2; ++axis) {
        const double tan_axis = axis == 0 ? tan_h : tan_v;
        for (double s : {-1.0, 1.0}) {
          const double coefficient = tan_axis * beta + s * options.margin * b[axis];
          const double rhs = s * options.margin * a[axis] - tan_axis * a.z();
          if (!(coefficient > 1e-12))
            throw InvalidArgument("rotation_jitter_deg",
                                  "a jittered camera cannot see the whole box at any distance");
          distance = std::max(distance, rhs / coefficient);
        }
      }
    }
  }

  Scene scene;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    Camera camera = Camera::look_at(centre + distance * directions[i], centre,
                                    up_for(directions[i]), options.vertical_fov_deg,
                                    options.width, options.height);
    camera.rotation = rotations[i];
    camera.translation = -rotations[i] * (centre + distance * directions[i]);
    View view;
    view.camera = camera;
    view.image_name = capture_view_name(i);
    view.mask_name = view.image_name;
    scene.views.push_back(std::move(view));
  }
  return scene;
}

}  // namespace hairfab
