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
#include "hairfab/util/fields.h"

namespace hairfab {

struct TransformOptions {
  double scale = 1.0;
  Eigen::Vector3d scale_xyz = Eigen::Vector3d::Ones();
  Eigen::Vector3d euler_degrees = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotate_axis = Eigen::Vector3d::UnitZ();
  double rotate_degrees = 0;
  Eigen::Vector3d translate = Eigen::Vector3d::Zero();
  // Affine matrix applied last (not a declared field: a 4x4 matrix is given
  // whole, matrix_from_row_major; the CLI's --matrix).
  std::optional<Eigen::Matrix4d> matrix = std::nullopt;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("scale", s.scale, {.help = "uniform scale factor, != 0"});
    v("scale_xyz", s.scale_xyz, {.help = "per-axis scale (times scale), each != 0"});
    v("euler_degrees", s.euler_degrees,
      {.unit = "deg",
       .help = "rotation about fixed X, then Y, then Z: R = Rz Ry Rx",
       .flag = "euler"});
    v("rotate_axis", s.rotate_axis, {.help = "axis-angle axis (any length > 0)"});
    v("rotate_degrees", s.rotate_degrees,
      {.unit = "deg", .help = "axis-angle angle, applied after the Euler angles"});
    v("translate", s.translate,
      {.help = "offset in the strands' unit, added after scaling and rotation",
       .flag = "translate"});
  }
  // The fields finite, scale and every scale_xyz factor != 0, rotate_axis
  // non-zero when rotate_degrees is, matrix affine.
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
