// Camera: intrinsics (COLMAP's SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL,
// RADIAL, OPENCV) plus the world-to-camera pose x_cam = R x_world + t. Pixel
// coordinates follow COLMAP: the centre of the top-left pixel is (0.5, 0.5);
// the camera looks down +z, x right, y down.
//
// Distortion acts on the normalised image plane (u, v) = (x/z, y/z), as in
// COLMAP's src/colmap/sensor/models (RadialCameraModel, OpenCVCameraModel
// ::Distortion; the OpenCV "Brown-Conrady" radial + tangential terms):
//   r2 = u^2 + v^2,  radial = k1 r2 + k2 r2^2
//   u_d = u + u radial + 2 p1 u v + p2 (r2 + 2 u^2)
//   v_d = v + v radial + 2 p2 u v + p1 (r2 + 2 v^2)
//   pixel = (fx u_d + cx, fy v_d + cy)
// SIMPLE_RADIAL uses k1 only, RADIAL k1 and k2, OPENCV all four; a model
// ignores the coefficients it does not have (they may hold anything finite).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hairfab {

// The values are COLMAP's model ids (CameraModelId, the model_id of
// cameras.bin), so a new model goes where COLMAP numbers it.
enum class CameraModel {
  kSimplePinhole = 0,  // f cx cy
  kPinhole = 1,        // fx fy cx cy
  kSimpleRadial = 2,   // f cx cy k1
  kRadial = 3,         // f cx cy k1 k2
  kOpenCV = 4,         // fx fy cx cy k1 k2 p1 p2
};

std::string_view camera_model_name(CameraModel model);  // COLMAP spelling
std::optional<CameraModel> parse_camera_model(std::string_view name);
// COLMAP's parameter list of the model, e.g. "f cx cy k1 k2", and its length.
std::string_view camera_model_params(CameraModel model);
std::size_t camera_model_num_params(CameraModel model);
// True for the SIMPLE_* models and RADIAL, which have one focal length.
bool camera_model_has_one_focal(CameraModel model);

struct Camera {
  CameraModel model = CameraModel::kPinhole;
  int width = 0, height = 0;  // pixels
  double fx = 0, fy = 0;      // focal lengths, pixels (fy == fx for one-focal models)
  double cx = 0, cy = 0;      // principal point, pixels
  double k1 = 0, k2 = 0;      // radial distortion (k1: *_RADIAL, OPENCV; k2: RADIAL, OPENCV)
  double p1 = 0, p2 = 0;      // tangential distortion (OPENCV)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world -> camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // world -> camera

  // A camera at `eye` looking at `target`, `up` roughly up in the image;
  // vertical field of view in degrees.
  static Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& up, double vertical_fov_deg, int width, int height);

  // Camera centre in world coordinates: -R^T t.
  Eigen::Vector3d center() const;
  // The same camera for its image resampled to width x height: the
  // intrinsics scale per axis (COLMAP's continuous pixel coordinates scale
  // exactly); the distortion acts on the normalised plane and stays.
  Camera resized(int new_width, int new_height) const;
  Eigen::Vector3d world_to_camera(const Eigen::Vector3d& x) const;
  // Pixel of a world point, distortion applied; nullopt when it is behind
  // the camera (z <= 0).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;
  // World point at camera-space depth z along the ray through `pixel`
  // (distortion inverted, see undistort).
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth) const;
  // Unit world-space direction of the ray through `pixel`.
  Eigen::Vector3d ray_direction(const Eigen::Vector2d& pixel) const;

  // Whether the model's distortion coefficients are not all zero, i.e.
  // whether project() differs from a pinhole with the same fx fy cx cy.
  bool is_distorted() const;
  // The distortion on the normalised image plane: (u, v) -> (u_d, v_d) of
  // the formula at the top of this file. The identity for pinhole models.
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  // The inverse of distort, by Newton's method with COLMAP's trust region
  // (IterativeUndistortion, at most 100 steps), to a residual of 1e-10 px.
  // *converged (when given) says whether that residual was reached. It is
  // not where no undistorted point maps to `distorted`, e.g. beyond the fold
  // of a strong barrel distortion (r (1 + k1 r^2) peaks at r^2 = -1/(3 k1));
  // the result is then the iterate of smallest residual, the nearest point
  // the model reaches, so rays stay finite.
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted, bool* converged = nullptr) const;

  // The intrinsics as COLMAP lists them (PARAMS of cameras.txt, the params of
  // cameras.bin), e.g. {f, cx, cy, k1, k2} for RADIAL (f = fx).
  std::vector<double> params() const;
  // Sets fx fy cx cy and the model's distortion from such a list (fy = fx
  // for one-focal models; coefficients the model lacks are zeroed). Throws
  // InvalidArgument when the count is not camera_model_num_params(model).
  void set_params(std::span<const double> params);

  // Throws InvalidArgument naming the field: non-positive size or focal
  // length, non-finite values (distortion included), a rotation that is not
  // orthonormal.
  void validate() const;
};

// Scene: calibrated views of one capture and the sparse points seen in them
// (a COLMAP model on disk, io/colmap.h).
struct View {
  Camera camera;
  std::string image_name;  // relative to the scene's image folder
  std::string mask_name;   // optional hair mask, empty when absent
};

// One view that sees a sparse point, and where.
struct PointObservation {
  std::uint32_t view = 0;                           // index into Scene::views
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // the feature's position in that image
};

// A sparse point of the reconstruction (COLMAP's points3D). Kept: what places
// the subject (position, colour: bounds, scale, a coloured preview), what
// says how far to trust it (error, track length) and which views see it
// (per-view depth ranges). The pixels come along because a COLMAP model is
// consistent only when every track element names a 2D point of its image;
// without them a writer would have to invent observations. Not kept: the 2D
// features no point uses, which only feature matching needs.
struct ScenePoint {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  // world coordinates
  std::array<std::uint8_t, 3> rgb = {0, 0, 0};    // colour, 8-bit sRGB
  double error = 0;                     // mean reprojection error, pixels (COLMAP: -1 = unknown)
  std::vector<PointObservation> track;  // the views that see it; track length = size()
};

struct Scene {
  std::vector<View> views;
  std::vector<ScenePoint> points;  // may be empty (a model without points3D)
};

}  // namespace hairfab
