#include "hairfab/printable/direction_field.h"

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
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

void embed_direction_field(TriMesh& mesh, const Strands& strands) {
  const StrandPointIndex index(strands);
  mesh.directions.assign(mesh.num_vertices(), Vec3f::Zero());
  parallel_for(0, mesh.num_vertices(), [&](std::size_t v) {
    mesh.directions[v] = index.tangent(index.nearest(mesh.positions[v]));
  });
}

}  // namespace hairfab
