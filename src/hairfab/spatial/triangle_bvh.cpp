// TriangleBvh: binned SAH build (Wald 2007); see triangle_bvh.h.
#include "hairfab/spatial/triangle_bvh.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <utility>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr int kMaxSahDepth = 48;  // deeper nodes split at the median: depth stays logarithmic
constexpr int kNumBins = 16;

inline float half_area(const Vec3f& lo, const Vec3f& hi) {
  const Vec3f e = (hi - lo).cwiseMax(0.f);
  return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
}

}  // namespace

TriangleBvh::TriangleBvh(std::span<const Vec3f> positions, std::span<const Face> faces,
                         int max_leaf_size) {
  lo_.resize(faces.size());
  hi_.resize(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Face& t = faces[f];
    lo_[f] = positions[t[0]].cwiseMin(positions[t[1]]).cwiseMin(positions[t[2]]);
    hi_[f] = positions[t[0]].cwiseMax(positions[t[1]]).cwiseMax(positions[t[2]]);
  }
  build(max_leaf_size);
}

TriangleBvh::TriangleBvh(std::vector<Vec3f> lo, std::vector<Vec3f> hi, int max_leaf_size)
    : lo_(std::move(lo)), hi_(std::move(hi)) {
  if (lo_.size() != hi_.size())
    throw InvalidArgument("TriangleBvh", "needs as many upper as lower box corners");
  build(max_leaf_size);
}

void TriangleBvh::build(int max_leaf_size) {
  if (max_leaf_size < 1 || max_leaf_size > 64)
    throw InvalidArgument("max_leaf_size", "must be in [1, 64]");
  const std::size_t n = lo_.size();
  if (n >= std::numeric_limits<std::uint32_t>::max() / 4)
    throw InvalidData("TriangleBvh: too many items");
  std::vector<Vec3f> cen(n);
  for (std::size_t i = 0; i < n; ++i) cen[i] = 0.5f * (lo_[i] + hi_[i]);
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.clear();
  if (n == 0) return;
  nodes_.reserve(2 * n);
  const std::uint32_t leaf = static_cast<std::uint32_t>(max_leaf_size);

  // Recursion depth is bounded: SAH below kMaxSahDepth, then median splits
  // (which halve the range) so at most kMaxSahDepth + 32 levels.
  auto build_node = [&](auto& self, std::uint32_t begin, std::uint32_t end, int depth) -> void {
    const std::uint32_t node = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    Vec3f clo = lo, chi = hi;
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t f = order_[i];
      lo = lo.cwiseMin(lo_[f]);
      hi = hi.cwiseMax(hi_[f]);
      clo = clo.cwiseMin(cen[f]);
      chi = chi.cwiseMax(cen[f]);
    }
    nodes_[node].lo = lo;
    nodes_[node].hi = hi;
    const std::uint32_t count = end - begin;
    if (count <= leaf) {
      nodes_[node].first = begin;
      nodes_[node].count = count;
      return;
    }
    int axis;
    (chi - clo).maxCoeff(&axis);
    const float extent = chi[axis] - clo[axis];
    std::uint32_t mid = begin + count / 2;
    bool split_done = false;
    if (extent > 0 && depth < kMaxSahDepth) {
      // Binned SAH (Wald 2007): the plane minimising A_L N_L + A_R N_R.
      struct Bin {
        Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max());
        Vec3f hi = Vec3f::Constant(-std::numeric_limits<float>::max());
        std::uint32_t n = 0;
      };
      std::array<Bin, kNumBins> bins;
      const float scale = kNumBins / extent;
      auto bin_of = [&](std::uint32_t f) {
        return std::clamp(static_cast<int>((cen[f][axis] - clo[axis]) * scale), 0, kNumBins - 1);
      };
      for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t f = order_[i];
        Bin& b = bins[bin_of(f)];
        b.lo = b.lo.cwiseMin(lo_[f]);
        b.hi = b.hi.cwiseMax(hi_[f]);
        ++b.n;
      }
      std::array<float, kNumBins> right_cost{};
      Bin acc;
      for (int b = kNumBins - 1; b > 0; --b) {
        acc.lo = acc.lo.cwiseMin(bins[b].lo);
        acc.hi = acc.hi.cwiseMax(bins[b].hi);
        acc.n += bins[b].n;
        right_cost[b] = acc.n ? half_area(acc.lo, acc.hi) * acc.n : 0.f;
      }
      Bin left;
      float best = std::numeric_limits<float>::max();
      int best_bin = -1;
      for (int b = 1; b < kNumBins; ++b) {
        left.lo = left.lo.cwiseMin(bins[b - 1].lo);
        left.hi = left.hi.cwiseMax(bins[b - 1].hi);
        left.n += bins[b - 1].n;
        if (left.n == 0 || left.n == count) continue;
        const float cost = half_area(left.lo, left.hi) * left.n + right_cost[b];
        if (cost < best) best = cost, best_bin = b;
      }
      if (best_bin > 0) {
        auto it = std::stable_partition(order_.begin() + begin, order_.begin() + end,
                                        [&](std::uint32_t f) { return bin_of(f) < best_bin; });
        mid = static_cast<std::uint32_t>(it - order_.begin());
        split_done = mid > begin && mid < end;
      }
    }
    if (!split_done) {
      mid = begin + count / 2;
      std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                       [&](std::uint32_t x, std::uint32_t y) {
                         return cen[x][axis] != cen[y][axis] ? cen[x][axis] < cen[y][axis] : x < y;
                       });
    }
    // Depth-first layout: the left child directly follows its parent.
    self(self, begin, mid, depth + 1);
    nodes_[node].first = static_cast<std::uint32_t>(nodes_.size());
    nodes_[node].count = 0;
    self(self, mid, end, depth + 1);
  };
  build_node(build_node, 0, static_cast<std::uint32_t>(n), 0);

  // Item boxes by slot, so a leaf reads contiguous memory.
  std::vector<Vec3f> lo(n), hi(n);
  for (std::size_t s = 0; s < n; ++s) {
    lo[s] = lo_[order_[s]];
    hi[s] = hi_[order_[s]];
  }
  lo_ = std::move(lo);
  hi_ = std::move(hi);
}

}  // namespace hairfab
