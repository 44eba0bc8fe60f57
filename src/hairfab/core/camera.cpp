#include "hairfab/core/camera.h"

#include <Eigen/Geometry>
#include <cmath>

#include "hairfab/util/error.h"

namespace hairfab {

std::string_view camera_model_name(CameraModel model) {
  switch (model) {
    case CameraModel::kSimplePinhole: return "SIMPLE_PINHOLE";
    case CameraModel::kPinhole: return "PINHOLE";
    case CameraModel::kSimpleRadial: return "SIMPLE_RADIAL";
  }
  return "PINHOLE";
}

std::optional<CameraModel> parse_camera_model(std::string_view name) {
  if (name == "SIMPLE_PINHOLE") return CameraModel::kSimplePinhole;
  if (name == "PINHOLE") return CameraModel::kPinhole;
  if (name == "SIMPLE_RADIAL") return CameraModel::kSimpleRadial;
  return std::nullopt;
}

Camera Camera::look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up, double vertical_fov_deg, int width,
                       int height) {
  Camera c;
  c.model = CameraModel::kPinhole;
  c.width = width;
  c.height = height;
  c.fy = 0.5 * height / std::tan(0.5 * vertical_fov_deg * M_PI / 180.0);
  c.fx = c.fy;
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up).normalized();  // image right
  if (!x.allFinite() || x.norm() < 0.5) x = z.unitOrthogonal();
  Eigen::Vector3d y = z.cross(x);  // image down
  c.rotation.row(0) = x.transpose();
  c.rotation.row(1) = y.transpose();
  c.rotation.row(2) = z.transpose();
  c.translation = -c.rotation * eye;
  return c;
}

Eigen::Vector3d Camera::center() const { return -rotation.transpose() * translation; }

Eigen::Vector3d Camera::world_to_camera(const Eigen::Vector3d& x) const {
  return rotation * x + translation;
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& world) const {
  Eigen::Vector3d p = world_to_camera(world);
  if (p.z() <= 0) return std::nullopt;
  double u = p.x() / p.z(), v = p.y() / p.z();
  if (model == CameraModel::kSimpleRadial) {
    double r2 = u * u + v * v, d = 1 + k1 * r2;
    u *= d;
    v *= d;
  }
  return Eigen::Vector2d(fx * u + cx, fy * v + cy);
}

Eigen::Vector3d Camera::unproject(const Eigen::Vector2d& pixel, double depth) const {
  double u = (pixel.x() - cx) / fx, v = (pixel.y() - cy) / fy;
  if (model == CameraModel::kSimpleRadial && k1 != 0) {
    // Invert d(r) = r (1 + k1 r^2) by fixed-point iteration (COLMAP does the same).
    double ud = u, vd = v;
    for (int i = 0; i < 20; ++i) {
      double r2 = u * u + v * v;
      u = ud / (1 + k1 * r2);
      v = vd / (1 + k1 * r2);
    }
  }
  Eigen::Vector3d p(u * depth, v * depth, depth);
  return rotation.transpose() * (p - translation);
}

Eigen::Vector3d Camera::ray_direction(const Eigen::Vector2d& pixel) const {
  return (unproject(pixel, 1.0) - center()).normalized();
}

void Camera::validate() const {
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    throw InvalidArgument("camera size", std::to_string(width) + "x" + std::to_string(height) +
                                             " is outside 1..65536");
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy))
    throw InvalidArgument("camera focal length", "must be positive and finite");
  if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(k1))
    throw InvalidArgument("camera principal point/distortion", "must be finite");
  if (!rotation.allFinite() || !translation.allFinite())
    throw InvalidArgument("camera pose", "must be finite");
  if ((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      rotation.determinant() < 0)
    throw InvalidArgument("camera rotation", "is not a rotation matrix");
}

}  // namespace hairfab
