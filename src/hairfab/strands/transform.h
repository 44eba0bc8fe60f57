// Rigid, similarity and affine transforms of strands, and unit conversion
// (hairutil's "transform": scale, translate, rotate; plus Euler angles, an
// arbitrary 4x4 matrix and units).
//
// Points map as p' = M p (homogeneous, M affine: last row 0 0 0 1). Thickness
// is a diameter and scales with the mean linear scale of M, cbrt(|det A|)
// for the upper-left 3x3 block A (exact for uniform scaling).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "hairfab/core/strands.h"

namespace hairfab {

struct TransformOptions {
  double scale = 1.0;                                   // uniform scale factor, finite and != 0
  Eigen::Vector3d scale_xyz = Eigen::Vector3d::Ones();  // per-axis scale (times `scale`), each != 0
  Eigen::Vector3d euler_degrees =
      Eigen::Vector3d::Zero();  // about fixed X, then Y, then Z: R = Rz Ry Rx
  Eigen::Vector3d rotate_axis = Eigen::Vector3d::UnitZ();  // axis-angle axis (any length > 0)
  double rotate_degrees = 0;                               // axis-angle angle, applied after Euler
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();     // added after scaling and rotation
  std::optional<Eigen::Matrix4d> matrix = std::nullopt;    // affine matrix applied last

  void validate() const;
};

// M = matrix * T(translate) * R(axis, angle) * R(euler) * S(scale * scale_xyz).
Eigen::Matrix4d transform_matrix(const TransformOptions& options);

// 16 numbers, row-major (as a user types them). Throws InvalidArgument
// ("matrix") unless there are exactly 16 finite values forming an affine
// matrix (last row 0 0 0 1).
Eigen::Matrix4d matrix_from_row_major(std::span<const double> values);

// Applies M to every point (in parallel) and scales thickness; root_uv,
// colors, transparency and the unit are kept. Throws InvalidArgument
// ("matrix") for a non-finite or non-affine M.
Strands transform_strands(const Strands& strands, const Eigen::Matrix4d& matrix);
Strands transform_strands(const Strands& strands, const TransformOptions& options);

// Rescales points and thickness from strands.unit into `to` and sets the
// unit. Throws InvalidArgument("unit") when strands.unit is unknown (set it
// first: the data gives no way to tell) and InvalidArgument("to") when `to`
// is unknown.
void convert_units(Strands& strands, LengthUnit to);

}  // namespace hairfab
