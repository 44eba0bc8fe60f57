// Internal (include only from .cpp files): the one point index of the
// library. Nearest-neighbour, k-th-nearest and radius queries over a fixed
// point set, on a nanoflann k-d tree (Blanco & Rai, nanoflann, 2014). Const
// queries are thread-safe and allocate nothing, except within() which
// returns a vector. bench/point_index_bench.cpp measures it on the jobs it
// serves (subsample's sample elimination, autofix's root check, the
// generator's clump guides, the direction field and the scalp offset).
#pragma once

#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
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
  // Calls f(index, distance) for every point closer than r to p (strictly),
  // in the tree's deterministic order.
  template <typename F>
  void for_each_within(const Vec3f& p, float r, F&& f) const {
    CallbackSet<F> set{r * r, f};
    tree_.findNeighbors(set, p.data(), nanoflann::SearchParams());
  }
  static constexpr int kMaxK = 32;
  // Distance to the k-th nearest point other than point `skip` (pass
  // kNoSkip to count every point), 1 <= k <= kMaxK; +inf when fewer than k
  // such points lie closer than max_distance (the bound also prunes the
  // search).
  static constexpr std::uint32_t kNoSkip = std::numeric_limits<std::uint32_t>::max();
  float kth_nearest(const Vec3f& p, int k, std::uint32_t skip = kNoSkip,
                    float max_distance = std::numeric_limits<float>::infinity()) const {
    KthSet set(std::clamp(k, 1, kMaxK), skip, max_distance * max_distance);
    tree_.findNeighbors(set, p.data(), nanoflann::SearchParams());
    return set.full() ? std::sqrt(set.worstDist()) : std::numeric_limits<float>::infinity();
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
  // nanoflann result sets (the interface of nanoflann::RadiusResultSet):
  // the tree visits a point only when its squared distance is below
  // worstDist().
  template <typename F>
  struct CallbackSet {
    float radius2;
    F& f;
    std::size_t size() const { return 0; }
    bool full() const { return true; }
    float worstDist() const { return radius2; }
    bool addPoint(float d2, std::uint32_t index) {
      f(index, std::sqrt(d2));
      return true;
    }
  };
  // The k smallest squared distances below a bound, sorted, skipping one
  // index.
  struct KthSet {
    KthSet(int k, std::uint32_t skip, float bound2) : k(k), skip(skip) { d2.fill(bound2); }
    int k, n = 0;
    std::uint32_t skip;
    std::array<float, kMaxK> d2;
    std::size_t size() const { return std::size_t(n); }
    bool full() const { return n == k; }
    float worstDist() const { return d2[k - 1]; }
    bool addPoint(float d, std::uint32_t index) {
      if (index == skip || !(d < d2[k - 1])) return true;
      int i = std::min(n, k - 1);
      for (; i > 0 && d2[i - 1] > d; --i) d2[i] = d2[i - 1];
      d2[i] = d;
      n = std::min(n + 1, k);
      return true;
    }
  };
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
