#include "hairfab/core/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "hairfab/util/error.h"

namespace hairfab {

std::string_view camera_model_name(CameraModel model) {
  switch (model) {
    case CameraModel::kSimplePinhole: return "SIMPLE_PINHOLE";
    case CameraModel::kPinhole: return "PINHOLE";
    case CameraModel::kSimpleRadial: return "SIMPLE_RADIAL";
    case CameraModel::kRadial: return "RADIAL";
    case CameraModel::kOpenCV: return "OPENCV";
  }
  return "PINHOLE";
}

std::optional<CameraModel> parse_camera_model(std::string_view name) {
  for (CameraModel m : {CameraModel::kSimplePinhole, CameraModel::kPinhole,
                        CameraModel::kSimpleRadial, CameraModel::kRadial, CameraModel::kOpenCV})
    if (name == camera_model_name(m)) return m;
  return std::nullopt;
}

std::string_view camera_model_params(CameraModel model) {
  switch (model) {
    case CameraModel::kSimplePinhole: return "f cx cy";
    case CameraModel::kPinhole: return "fx fy cx cy";
    case CameraModel::kSimpleRadial: return "f cx cy k";
    case CameraModel::kRadial: return "f cx cy k1 k2";
    case CameraModel::kOpenCV: return "fx fy cx cy k1 k2 p1 p2";
  }
  return "fx fy cx cy";
}

std::size_t camera_model_num_params(CameraModel model) {
  switch (model) {
    case CameraModel::kSimplePinhole: return 3;
    case CameraModel::kPinhole: return 4;
    case CameraModel::kSimpleRadial: return 4;
    case CameraModel::kRadial: return 5;
    case CameraModel::kOpenCV: return 8;
  }
  return 4;
}

bool camera_model_has_one_focal(CameraModel model) {
  return model == CameraModel::kSimplePinhole || model == CameraModel::kSimpleRadial ||
         model == CameraModel::kRadial;
}

namespace {

// The coefficients the camera's model uses, the others zero, so one formula
// serves every model.
struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0;
  bool any() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0; }
};

Distortion distortion_of(const Camera& c) {
  switch (c.model) {
    case CameraModel::kSimplePinhole:
    case CameraModel::kPinhole: return {};
    case CameraModel::kSimpleRadial: return {c.k1, 0, 0, 0};
    case CameraModel::kRadial: return {c.k1, c.k2, 0, 0};
    case CameraModel::kOpenCV: return {c.k1, c.k2, c.p1, c.p2};
  }
  return {};
}

// The distorted point of (u, v) and, when J is given, its Jacobian
// d(u_d, v_d) / d(u, v) (COLMAP gets it from ceres::Jet; here by hand).
Eigen::Vector2d apply_distortion(const Distortion& d, double u, double v,
                                 Eigen::Matrix2d* J = nullptr) {
  const double u2 = u * u, v2 = v * v, uv = u * v, r2 = u2 + v2;
  const double radial = d.k1 * r2 + d.k2 * r2 * r2;
  if (J) {
    const double g = 2 * d.k1 + 4 * d.k2 * r2;  // d radial / d u = g u, / d v = g v
    const double off = g * uv + 2 * d.p1 * u + 2 * d.p2 * v;
    (*J)(0, 0) = 1 + radial + g * u2 + 2 * d.p1 * v + 6 * d.p2 * u;
    (*J)(0, 1) = off;
    (*J)(1, 0) = off;
    (*J)(1, 1) = 1 + radial + g * v2 + 2 * d.p2 * u + 6 * d.p1 * v;
  }
  return {u + u * radial + 2 * d.p1 * uv + d.p2 * (r2 + 2 * u2),
          v + v * radial + 2 * d.p2 * uv + d.p1 * (r2 + 2 * v2)};
}

}  // namespace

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

Camera Camera::resized(int new_width, int new_height) const {
  Camera c = *this;
  const double sx = double(new_width) / width, sy = double(new_height) / height;
  c.width = new_width, c.height = new_height;
  c.fx *= sx, c.cx *= sx, c.fy *= sy, c.cy *= sy;
  return c;
}

Eigen::Vector3d Camera::world_to_camera(const Eigen::Vector3d& x) const {
  return rotation * x + translation;
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& world) const {
  Eigen::Vector3d p = world_to_camera(world);
  if (p.z() <= 0) return std::nullopt;
  const Eigen::Vector2d d = distort({p.x() / p.z(), p.y() / p.z()});
  return Eigen::Vector2d(fx * d.x() + cx, fy * d.y() + cy);
}

Eigen::Vector3d Camera::unproject(const Eigen::Vector2d& pixel, double depth) const {
  // A pixel the model cannot reach (undistort not converged) still gets the
  // nearest ray the model has: callers tracing every pixel of an image need
  // a finite ray everywhere.
  const Eigen::Vector2d n = undistort({(pixel.x() - cx) / fx, (pixel.y() - cy) / fy});
  Eigen::Vector3d p(n.x() * depth, n.y() * depth, depth);
  return rotation.transpose() * (p - translation);
}

bool Camera::is_distorted() const { return distortion_of(*this).any(); }

Eigen::Vector2d Camera::distort(const Eigen::Vector2d& normalized) const {
  const Distortion d = distortion_of(*this);
  if (!d.any()) return normalized;
  return apply_distortion(d, normalized.x(), normalized.y());
}

Eigen::Vector2d Camera::undistort(const Eigen::Vector2d& distorted, bool* converged) const {
  const Distortion d = distortion_of(*this);
  if (!d.any()) {
    if (converged) *converged = true;
    return distorted;
  }
  // Newton's method on distort(x) = distorted, with COLMAP's step limits:
  // at most 100 steps, each at most max(0.1 |x|, 0.1) long, which keeps the
  // iterate from jumping past the fold of the radial term. COLMAP stops on a
  // small step (1e-5 on the normalised plane); this stops on the residual,
  // 1e-10 px, so that project(unproject(px)) == px to that accuracy.
  constexpr int kMaxSteps = 100;
  const double tolerance = 1e-10 / std::max({fx, fy, 1.0});
  Eigen::Vector2d x = distorted, best = distorted;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d r = apply_distortion(d, x.x(), x.y(), &J) - distorted;
    const double residual = r.norm();
    if (residual < best_residual) {
      best_residual = residual;
      best = x;
    }
    if (!(residual > tolerance) || step == kMaxSteps) break;
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    Eigen::Vector2d delta((J(1, 1) * r.x() - J(0, 1) * r.y()) / det,
                          (J(0, 0) * r.y() - J(1, 0) * r.x()) / det);
    if (!delta.allFinite()) break;  // singular Jacobian: on the fold itself
    const double radius = std::max(0.1 * x.norm(), 0.1), len = delta.norm();
    if (len > radius) delta *= radius / len;
    x -= delta;
  }
  if (converged) *converged = best_residual <= tolerance;
  return best;
}

std::vector<double> Camera::params() const {
  switch (model) {
    case CameraModel::kSimplePinhole: return {fx, cx, cy};
    case CameraModel::kPinhole: return {fx, fy, cx, cy};
    case CameraModel::kSimpleRadial: return {fx, cx, cy, k1};
    case CameraModel::kRadial: return {fx, cx, cy, k1, k2};
    case CameraModel::kOpenCV: return {fx, fy, cx, cy, k1, k2, p1, p2};
  }
  return {fx, fy, cx, cy};
}

void Camera::set_params(std::span<const double> p) {
  const std::size_t n = camera_model_num_params(model);
  if (p.size() != n)
    throw InvalidArgument("camera params", std::string(camera_model_name(model)) + " expects " +
                                               std::to_string(n) + " parameters (" +
                                               std::string(camera_model_params(model)) +
                                               "), got " + std::to_string(p.size()));
  k1 = k2 = p1 = p2 = 0;
  if (camera_model_has_one_focal(model)) {
    fx = fy = p[0];
    cx = p[1];
    cy = p[2];
    if (n > 3) k1 = p[3];
    if (n > 4) k2 = p[4];
  } else {
    fx = p[0];
    fy = p[1];
    cx = p[2];
    cy = p[3];
    if (n > 4) {
      k1 = p[4];
      k2 = p[5];
      p1 = p[6];
      p2 = p[7];
    }
  }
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
  if (!std::isfinite(cx) || !std::isfinite(cy))
    throw InvalidArgument("camera principal point", "must be finite");
  if (!std::isfinite(k1) || !std::isfinite(k2) || !std::isfinite(p1) || !std::isfinite(p2))
    throw InvalidArgument("camera distortion", "k1, k2, p1, p2 must be finite");
  if (!rotation.allFinite() || !translation.allFinite())
    throw InvalidArgument("camera pose", "must be finite");
  if ((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      rotation.determinant() < 0)
    throw InvalidArgument("camera rotation", "is not a rotation matrix");
}

}  // namespace hairfab
