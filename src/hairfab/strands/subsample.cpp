#include "hairfab/strands/subsample.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

std::vector<Vec3f> roots_of(const Strands& s) {
  std::vector<Vec3f> r(s.num_strands(), Vec3f::Zero());
  for (std::size_t i = 0; i < r.size(); ++i)
    if (s.strand_size(i) > 0 && s.strand(i)[0].allFinite()) r[i] = s.strand(i)[0];
  return r;
}

std::vector<std::uint32_t> random_subset(std::size_t n, std::size_t m, std::uint64_t seed) {
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  Rng rng(seed);
  for (std::size_t i = 0; i < m; ++i) std::swap(idx[i], idx[i + rng.index(n - i)]);
  idx.resize(m);
  std::sort(idx.begin(), idx.end());
  return idx;
}

// Farthest-point sampling: O(n m).
std::vector<std::uint32_t> farthest_points(const std::vector<Vec3f>& p, std::size_t m,
                                           std::uint64_t seed) {
  const std::size_t n = p.size();
  std::vector<float> d(n, std::numeric_limits<float>::infinity());
  std::vector<std::uint32_t> out;
  std::size_t next = Rng(seed).index(n);
  for (std::size_t k = 0; k < m; ++k) {
    out.push_back(static_cast<std::uint32_t>(next));
    d[next] = -1;  // chosen
    std::size_t best = n;
    float best_d = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (d[i] < 0) continue;
      d[i] = std::min(d[i], (p[i] - p[next]).squaredNorm());
      if (d[i] > best_d) best_d = d[i], best = i;
    }
    if (best == n) break;
    next = best;
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Yuksel 2015 weighted sample elimination down to m points.
std::vector<std::uint32_t> sample_elimination(const std::vector<Vec3f>& p, std::size_t m,
                                              std::uint64_t seed) {
  const std::size_t n = p.size();
  // R: median over up to 128 probe points of the distance to the k-th nearest
  // root (brute force, O(128 n)).
  const std::size_t k = std::min<std::size_t>(
      n - 1, static_cast<std::size_t>(std::ceil(3.63 * double(n) / double(m))));
  const std::size_t probes = std::min<std::size_t>(128, n);
  std::vector<float> kth(probes);
  parallel_for(
      0, probes,
      [&](std::size_t t) {
        const std::size_t i = t * n / probes;
        std::vector<float> d(n);
        for (std::size_t j = 0; j < n; ++j) d[j] = (p[j] - p[i]).squaredNorm();
        std::nth_element(d.begin(), d.begin() + k, d.end());  // d[0] is the point itself
        kth[t] = std::sqrt(d[k]);
      },
      8);
  std::nth_element(kth.begin(), kth.begin() + probes / 2, kth.end());
  const float R = kth[probes / 2];
  if (!(R > 0) || !std::isfinite(R)) return random_subset(n, m, seed);

  const detail::PointIndex index(p);
  auto weight = [R](float d) {
    const float y = 1.f - d / R, y2 = y * y, y4 = y2 * y2;
    return y4 * y4;  // (1 - d / R)^8, Yuksel's alpha = 8
  };
  std::vector<double> w(n, 0.0);
  parallel_for(0, n, [&](std::size_t i) {
    double sum = 0;
    index.for_each_within(p[i], R, [&](std::uint32_t j, float d) {
      if (j != i) sum += weight(d);
    });
    w[i] = sum;
  });
  // Tie breaks from the seed keep equal-weight choices deterministic but unbiased.
  std::vector<std::uint64_t> tie(n);
  for (std::size_t i = 0; i < n; ++i) tie[i] = splitmix64(seed ^ (0x9E3779B97F4A7C15ull * (i + 1)));
  auto heavier = [&](std::uint32_t a, std::uint32_t b) {
    return w[a] != w[b] ? w[a] > w[b] : tie[a] > tie[b];
  };
  // Indexed binary max-heap.
  std::vector<std::uint32_t> heap(n), pos(n);
  std::iota(heap.begin(), heap.end(), 0u);
  auto sift_down = [&](std::size_t h) {
    for (;;) {
      std::size_t c = 2 * h + 1, best = h;
      if (c < heap.size() && heavier(heap[c], heap[best])) best = c;
      if (c + 1 < heap.size() && heavier(heap[c + 1], heap[best])) best = c + 1;
      if (best == h) return;
      std::swap(heap[h], heap[best]);
      pos[heap[h]] = static_cast<std::uint32_t>(h);
      pos[heap[best]] = static_cast<std::uint32_t>(best);
      h = best;
    }
  };
  for (std::size_t h = 0; h < n; ++h) pos[heap[h]] = static_cast<std::uint32_t>(h);
  for (std::size_t h = n / 2; h-- > 0;) sift_down(h);
  std::vector<char> alive(n, 1);
  while (heap.size() > m) {
    const std::uint32_t top = heap[0];
    alive[top] = 0;
    heap[0] = heap.back();
    pos[heap[0]] = 0;
    heap.pop_back();
    if (!heap.empty()) sift_down(0);
    index.for_each_within(p[top], R, [&](std::uint32_t j, float d) {
      if (!alive[j]) return;  // includes top itself
      w[j] -= weight(d);
      sift_down(pos[j]);  // weight decreased: only moves down
    });
  }
  std::vector<std::uint32_t> out(heap.begin(), heap.end());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

void SubsampleOptions::validate() const { validate_fields(*this, "subsample"); }

std::vector<std::uint32_t> subsample_indices(const Strands& strands, const SubsampleOptions& opt) {
  opt.validate();
  const std::size_t n = strands.num_strands();
  if (opt.method == SubsampleMethod::kEveryKth) {
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i < n; i += opt.every) out.push_back(static_cast<std::uint32_t>(i));
    return out;
  }
  std::size_t m = opt.count;
  if (m == 0) m = static_cast<std::size_t>(std::llround(opt.fraction * static_cast<double>(n)));
  m = std::min(m, n);
  if (m == n) {
    std::vector<std::uint32_t> all(n);
    std::iota(all.begin(), all.end(), 0u);
    return all;
  }
  if (m == 0) return {};
  if (opt.method == SubsampleMethod::kRandom) return random_subset(n, m, opt.seed);
  const std::vector<Vec3f> roots = roots_of(strands);
  if (double(m) * double(m) <= 4.0 * double(n) || n <= 64)
    return farthest_points(roots, m, opt.seed);
  return sample_elimination(roots, m, opt.seed);
}

Strands subsample(const Strands& strands, const SubsampleOptions& options) {
  const auto idx = subsample_indices(strands, options);
  std::vector<bool> keep(strands.num_strands(), false);
  for (std::uint32_t i : idx) keep[i] = true;
  return strands.select(keep);
}

Strands select_strands(const Strands& strands, std::span<const std::uint32_t> indices,
                       bool exclude) {
  std::vector<bool> keep(strands.num_strands(), exclude);
  for (std::uint32_t i : indices) {
    if (i >= strands.num_strands())
      throw InvalidArgument("indices", "strand index " + std::to_string(i) +
                                           " is out of range [0, " +
                                           std::to_string(strands.num_strands()) + ")");
    keep[i] = !exclude;
  }
  return strands.select(keep);
}

}  // namespace hairfab
