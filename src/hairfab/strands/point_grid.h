// Internal: a uniform grid over a point set for fixed-radius neighbour
// queries (used by subsample's sample elimination and autofix's root
// check). Cells are keyed exactly (21 bits per axis) in one sorted array.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace hairfab::detail {

class PointGrid {
 public:
  // Points must outlive the grid. cell: the largest query radius.
  PointGrid(const std::vector<Eigen::Vector3f>& points, float cell) : p_(points) {
    lo_ = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo_;
    for (const auto& q : points) lo_ = lo_.cwiseMin(q), hi = hi.cwiseMax(q);
    const float extent = points.empty() ? 0.f : (hi - lo_).maxCoeff();
    cell_ = std::max(cell, extent / float(1 << 20));
    if (!(cell_ > 0) || !std::isfinite(cell_)) cell_ = 1;
    entries_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      entries_[i] = {key(coords(points[i])), static_cast<std::uint32_t>(i)};
    std::sort(entries_.begin(), entries_.end());
  }

  // Calls f(j, distance) for every point j closer than r to q (r <= cell),
  // in a deterministic order.
  template <typename F>
  void neighbors(const Eigen::Vector3f& q, float r, const F& f) const {
    if (entries_.empty()) return;
    const Eigen::Vector3i c = coords(q);
    const float r2 = r * r;
    // z is the lowest key field, so the three cells (x, y, z-1..z+1) form
    // one contiguous key range: 9 searches instead of 27.
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const int x = c.x() + dx, y = c.y() + dy;
        if (x < 0 || y < 0 || x >= kCells || y >= kCells) continue;
        const std::uint64_t k0 = key({x, y, std::max(c.z() - 1, 0)});
        const std::uint64_t k1 = key({x, y, std::min(c.z() + 1, kCells - 1)});
        auto it = std::lower_bound(entries_.begin(), entries_.end(), Entry{k0, 0});
        for (; it != entries_.end() && it->key <= k1; ++it) {
          const float d2 = (p_[it->index] - q).squaredNorm();
          if (d2 < r2) f(it->index, std::sqrt(d2));
        }
      }
  }

 private:
  static constexpr int kCells = 1 << 21;
  struct Entry {
    std::uint64_t key;
    std::uint32_t index;
    bool operator<(const Entry& o) const { return key != o.key ? key < o.key : index < o.index; }
  };
  Eigen::Vector3i coords(const Eigen::Vector3f& q) const {
    // Clamping keeps far-away query points on the border cells (a superset
    // of the true neighbour cells, filtered by distance).
    const Eigen::Vector3f c = ((q - lo_) / cell_).cwiseMax(-1.f).cwiseMin(float(kCells));
    return c.array().floor().cast<int>().cwiseMax(0).cwiseMin(kCells - 1);
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    return std::uint64_t(c.x()) << 42 | std::uint64_t(c.y()) << 21 | std::uint64_t(c.z());
  }
  const std::vector<Eigen::Vector3f>& p_;
  Eigen::Vector3f lo_;
  float cell_ = 1;
  std::vector<Entry> entries_;
};

}  // namespace hairfab::detail
