// Camera: intrinsics (COLMAP's SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL) plus
// the world-to-camera pose x_cam = R x_world + t. Pixel coordinates follow
// COLMAP: the centre of the top-left pixel is (0.5, 0.5); the camera looks
// down +z, x right, y down.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hairfab {

enum class CameraModel { kSimplePinhole, kPinhole, kSimpleRadial };

std::string_view camera_model_name(CameraModel model);  // COLMAP spelling
std::optional<CameraModel> parse_camera_model(std::string_view name);

struct Camera {
  CameraModel model = CameraModel::kPinhole;
  int width = 0, height = 0;  // pixels
  double fx = 0, fy = 0;      // focal lengths, pixels (fy == fx for SIMPLE_*)
  double cx = 0, cy = 0;      // principal point, pixels
  double k1 = 0;              // radial distortion (SIMPLE_RADIAL)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world -> camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // world -> camera

  // A camera at `eye` looking at `target`, `up` roughly up in the image;
  // vertical field of view in degrees.
  static Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& up, double vertical_fov_deg, int width, int height);

  // Camera centre in world coordinates: -R^T t.
  Eigen::Vector3d center() const;
  Eigen::Vector3d world_to_camera(const Eigen::Vector3d& x) const;
  // Pixel of a world point; nullopt when it is behind the camera (z <= 0).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;
  // World point at camera-space depth z along the ray through `pixel`.
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth) const;
  // Unit world-space direction of the ray through `pixel`.
  Eigen::Vector3d ray_direction(const Eigen::Vector2d& pixel) const;

  // Throws InvalidArgument naming the field: non-positive size or focal
  // length, non-finite values, a rotation that is not orthonormal.
  void validate() const;
};

// Scene: calibrated views of one capture (COLMAP text model on disk).
struct View {
  Camera camera;
  std::string image_name;  // relative to the scene's image folder
  std::string mask_name;   // optional hair mask, empty when absent
};

struct Scene {
  std::vector<View> views;
};

}  // namespace hairfab
