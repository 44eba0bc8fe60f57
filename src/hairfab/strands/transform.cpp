#include "hairfab/strands/transform.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

void check_affine(const Eigen::Matrix4d& m) {
  if (!m.allFinite()) throw InvalidArgument("matrix", "must contain only finite numbers");
  if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
    throw InvalidArgument("matrix", "must be affine: last row 0 0 0 1 (no projective part)");
}

}  // namespace

void TransformOptions::validate() const {
  validate_fields(*this, "transform");
  if (scale == 0)
    throw InvalidArgument("transform.scale", "must not be 0", InvalidArgument::kSentence);
  if ((scale_xyz.array() == 0).any())
    throw InvalidArgument("transform.scale_xyz", "must have no zero factor",
                          InvalidArgument::kSentence);
  if (rotate_degrees != 0 && !(rotate_axis.norm() > 0))
    throw InvalidArgument("transform.rotate_axis", "must be a non-zero vector",
                          InvalidArgument::kSentence);
  if (matrix) check_affine(*matrix);
}

Eigen::Matrix4d transform_matrix(const TransformOptions& o) {
  o.validate();
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translate(o.translate);
  if (o.rotate_degrees != 0)
    t.rotate(Eigen::AngleAxisd(o.rotate_degrees * kDegToRad, o.rotate_axis.normalized()));
  t.rotate(Eigen::AngleAxisd(o.euler_degrees.z() * kDegToRad, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(o.euler_degrees.y() * kDegToRad, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(o.euler_degrees.x() * kDegToRad, Eigen::Vector3d::UnitX()));
  t.scale(o.scale * o.scale_xyz);
  Eigen::Matrix4d m = t.matrix();
  if (o.matrix) m = *o.matrix * m;
  return m;
}

Eigen::Matrix4d matrix_from_row_major(std::span<const double> v) {
  if (v.size() != 16)
    throw InvalidArgument("matrix",
                          "needs 16 numbers (row-major 4x4), got " + std::to_string(v.size()));
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[4 * r + c];
  check_affine(m);
  return m;
}

Strands transform_strands(const Strands& in, const Eigen::Matrix4d& m) {
  check_affine(m);
  Strands out = in;
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = m.topRightCorner<3, 1>();
  parallel_for(
      0, out.points.size(),
      [&](std::size_t i) { out.points[i] = (a * in.points[i].cast<double>() + t).cast<float>(); },
      4096);
  const float k = static_cast<float>(std::cbrt(std::abs(a.determinant())));
  if (k != 1.f)
    for (float& th : out.thickness) th *= k;
  return out;
}

Strands transform_strands(const Strands& strands, const TransformOptions& options) {
  return transform_strands(strands, transform_matrix(options));
}

void convert_units(Strands& s, LengthUnit to) {
  if (to == LengthUnit::kUnknown)
    throw InvalidArgument("to", "target unit must be mm, cm, m or in");
  if (s.unit == LengthUnit::kUnknown)
    throw InvalidArgument("unit", "the strands' unit is unknown; set it before converting");
  const double f = unit_scale(s.unit, to);
  if (f != 1.0) {
    const float ff = static_cast<float>(f);
    parallel_for(
        0, s.points.size(), [&](std::size_t i) { s.points[i] *= ff; }, 4096);
    for (float& th : s.thickness) th *= ff;
  }
  s.unit = to;
}

}  // namespace hairfab
