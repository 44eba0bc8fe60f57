#include "hairfab/printable/direction_field.h"

#include <Eigen/Eigenvalues>

#include <cmath>

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

std::vector<Vec3f> strand_tangents(const Strands& strands) {
  std::vector<Vec3f> tangents(strands.points.size(), Vec3f::Zero());
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    const std::size_t n = pts.size();
    const std::size_t first = strands.offsets[s];
    for (std::size_t i = 0; n >= 2 && i < n; ++i) {
      // Central difference inside, one-sided at the root and the tip.
      const Vec3f d = pts[std::min(i + 1, n - 1)] - pts[i == 0 ? 0 : i - 1];
      const float len = d.norm();
      if (len > 0.f) tangents[first + i] = d / len;
    }
  }
  return tangents;
}


struct StrandPointIndex::Impl {
  detail::PointIndex index;
  std::vector<Vec3f> tangents;

  explicit Impl(const Strands& strands) : index(strands.points), tangents(strand_tangents(strands)) {}
};

StrandPointIndex::StrandPointIndex(const Strands& strands) {
  if (strands.points.empty()) throw InvalidData("strands: no strand points to take directions from");
  impl_ = std::make_unique<Impl>(strands);
}
StrandPointIndex::~StrandPointIndex() = default;
StrandPointIndex::StrandPointIndex(StrandPointIndex&&) noexcept = default;
StrandPointIndex& StrandPointIndex::operator=(StrandPointIndex&&) noexcept = default;

std::size_t StrandPointIndex::nearest(const Vec3f& p, float* distance) const {
  return impl_->index.nearest(p, distance);
}
const Vec3f& StrandPointIndex::point(std::size_t i) const { return impl_->index.points()[i]; }
const Vec3f& StrandPointIndex::tangent(std::size_t i) const { return impl_->tangents[i]; }
std::size_t StrandPointIndex::size() const { return impl_->index.points().size(); }

Vec3f StrandPointIndex::principal_tangent(std::size_t center, float radius) const {
  const Vec3f& t0 = tangent(center);
  if (!(radius > 0.f)) return t0;
  // Gaussian weights with sigma = radius / 2: the ball's rim counts e^-2.
  const Vec3f& c = point(center);
  const float inv_two_sigma2 = 2.f / (radius * radius);
  Eigen::Matrix3f tensor = Eigen::Matrix3f::Zero();
  impl_->index.for_each_within(c, radius, [&](std::uint32_t i, float d) {
    const Vec3f& t = impl_->tangents[i];
    tensor += std::exp(-d * d * inv_two_sigma2) * (t * t.transpose());
  });
  if (tensor.isZero()) return t0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigen;
  eigen.computeDirect(tensor);
  Vec3f d = eigen.eigenvectors().col(2);  // eigenvalues ascend
  if (!d.allFinite() || d.isZero()) return t0;
  d.normalize();
  // A line field has no sign; keep the strands' root-to-tip one.
  return d.dot(t0) < 0.f ? Vec3f(-d) : d;
}

void embed_direction_field(TriMesh& mesh, const Strands& strands, double mm_per_unit,
                           const DirectionFieldOptions& options) {
  embed_direction_field(mesh, StrandPointIndex(strands), mm_per_unit, options);
}

void embed_direction_field(TriMesh& mesh, const StrandPointIndex& index, double mm_per_unit,
                           const DirectionFieldOptions& options) {
  validate_fields(options, "direction_field");
  if (!(std::isfinite(mm_per_unit) && mm_per_unit > 0.0))
    throw InvalidArgument("mm_per_unit", "must be finite and > 0");
  const float radius = float(options.radius_mm / mm_per_unit);
  mesh.directions.assign(mesh.num_vertices(), Vec3f::Zero());
  parallel_for(0, mesh.num_vertices(), [&](std::size_t v) {
    mesh.directions[v] = index.principal_tangent(index.nearest(mesh.positions[v]), radius);
  });
}

}  // namespace hairfab
