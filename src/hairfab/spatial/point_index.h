// Internal (include only from .cpp files): nearest-neighbour and radius
// queries over a fixed point set, on a nanoflann k-d tree. Const queries
// are thread-safe.
#pragma once

#include <nanoflann.hpp>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab::detail {

class PointIndex {
 public:
  explicit PointIndex(std::vector<Vec3f> points)
      : points_(std::move(points)), cloud_{&points_},
        tree_(3, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree_.buildIndex();
  }
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  // Index of the point nearest to p (the set must not be empty) and the
  // distance to it.
  std::uint32_t nearest(const Vec3f& p, float* distance = nullptr) const {
    std::uint32_t index = 0;
    float d2 = 0.f;
    nanoflann::KNNResultSet<float, std::uint32_t> result(1);
    result.init(&index, &d2);
    tree_.findNeighbors(result, p.data(), nanoflann::SearchParams());
    if (distance) *distance = std::sqrt(d2);
    return index;
  }
  float distance(const Vec3f& p) const {
    float d = 0.f;
    nearest(p, &d);
    return d;
  }
  // Indices of the points within distance r of p.
  std::vector<std::uint32_t> within(const Vec3f& p, float r) const {
    std::vector<std::pair<std::uint32_t, float>> matches;
    tree_.radiusSearch(p.data(), r * r, matches, nanoflann::SearchParams());
    std::vector<std::uint32_t> out;
    out.reserve(matches.size());
    for (const auto& m : matches) out.push_back(m.first);
    return out;
  }
  const std::vector<Vec3f>& points() const { return points_; }

 private:
  // nanoflann dataset adaptor.
  struct Cloud {
    const std::vector<Vec3f>* points;
    std::size_t kdtree_get_point_count() const { return points->size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Cloud>,
                                                     Cloud, 3, std::uint32_t>;
  std::vector<Vec3f> points_;
  Cloud cloud_;
  KdTree tree_;
};

}  // namespace hairfab::detail
