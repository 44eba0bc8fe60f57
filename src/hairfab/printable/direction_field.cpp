#include "hairfab/printable/direction_field.h"

#include <nanoflann.hpp>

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

namespace {

// nanoflann dataset adaptor over the strand points.
struct PointCloud {
  const std::vector<Vec3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>,
                                                   PointCloud, 3, std::uint32_t>;

}  // namespace

struct StrandPointIndex::Impl {
  std::vector<Vec3f> points;
  std::vector<Vec3f> tangents;
  PointCloud cloud{&points};
  KdTree tree{3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)};

  Impl(const Strands& strands) : points(strands.points), tangents(strand_tangents(strands)) {
    tree.buildIndex();
  }
};

StrandPointIndex::StrandPointIndex(const Strands& strands) {
  if (strands.points.empty()) throw InvalidData("strands: no strand points to take directions from");
  impl_ = std::make_unique<Impl>(strands);
}
StrandPointIndex::~StrandPointIndex() = default;
StrandPointIndex::StrandPointIndex(StrandPointIndex&&) noexcept = default;
StrandPointIndex& StrandPointIndex::operator=(StrandPointIndex&&) noexcept = default;

std::size_t StrandPointIndex::nearest(const Vec3f& p, float* distance) const {
  std::uint32_t index = 0;
  float d2 = 0.f;
  nanoflann::KNNResultSet<float, std::uint32_t> result(1);
  result.init(&index, &d2);
  impl_->tree.findNeighbors(result, p.data(), nanoflann::SearchParams());
  if (distance) *distance = std::sqrt(d2);
  return index;
}
const Vec3f& StrandPointIndex::point(std::size_t i) const { return impl_->points[i]; }
const Vec3f& StrandPointIndex::tangent(std::size_t i) const { return impl_->tangents[i]; }
std::size_t StrandPointIndex::size() const { return impl_->points.size(); }

void embed_direction_field(TriMesh& mesh, const Strands& strands) {
  const StrandPointIndex index(strands);
  mesh.directions.assign(mesh.num_vertices(), Vec3f::Zero());
  parallel_for(0, mesh.num_vertices(), [&](std::size_t v) {
    mesh.directions[v] = index.tangent(index.nearest(mesh.positions[v]));
  });
}

}  // namespace hairfab
