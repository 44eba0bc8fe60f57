// Neighbour queries over strand roots, one benchmark per job a point index
// does in the library, on the same inputs for each candidate structure:
//   - Radius: subsample's sample elimination (Yuksel 2015): for every root,
//     the roots within R (R = median distance to the k-th nearest root,
//     k = 3.63 n / m, m = n / 10 kept), weights summed.
//   - Kth: autofix's root check: the distance to the 6th nearest other
//     root, at every root and at every tip, infinite beyond 8 x the median
//     root spacing.
//   - Nearest: the generator's clump guides: the nearest of 300 guide roots
//     for every strand root.
// Candidates: PointIndex (nanoflann k-d tree, spatial/point_index.h, the
// one the library keeps), and the two structures it replaced, copied below
// as they were so the comparison can be rerun: PointGrid (the uniform grid
// of strands/point_grid.h, subsample and autofix) and GuideIndex (the
// generator's ring-search grid). Each timing includes building
// the structure; one thread, CPU time. Then subsample, autofix and
// generate_hairstyle end to end (10k and 100k strands), the library
// functions that use the index (wall and process CPU time).
// Run with --benchmark_repetitions=5 and read the medians.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <vector>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/spatial/point_index.h"
#include "hairfab/strands/autofix.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/strands/subsample.h"

namespace {

using namespace hairfab;

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

// n scalp roots (cm) and, per root, a tip 20 cm down and out from it.
struct Roots {
  std::vector<Vec3f> roots, tips;
};
const Roots& roots(std::size_t n) {
  static std::map<std::size_t, Roots> cache;  // node-based: references stay valid
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Roots r;
  for (const ScalpSample& s : head().sample_scalp(n, 7)) {
    r.roots.push_back(s.position);
    r.tips.push_back(s.position + 20.f * (s.normal - 2.f * Vec3f::UnitY()).normalized());
  }
  return cache.emplace(n, std::move(r)).first->second;
}

// Subsample's R for keeping a tenth: median over 128 probes of the
// distance to the k-th nearest root (brute force, as subsample.cpp).
float elimination_radius(const std::vector<Vec3f>& p) {
  const std::size_t n = p.size(), m = n / 10;
  const std::size_t k = std::min<std::size_t>(n - 1, std::size_t(std::ceil(3.63 * n / m)));
  std::vector<float> kth;
  for (std::size_t t = 0; t < 128; ++t) {
    const std::size_t i = t * n / 128;
    std::vector<float> d(n);
    for (std::size_t j = 0; j < n; ++j) d[j] = (p[j] - p[i]).squaredNorm();
    std::nth_element(d.begin(), d.begin() + k, d.end());
    kth.push_back(std::sqrt(d[k]));
  }
  std::nth_element(kth.begin(), kth.begin() + 64, kth.end());
  return kth[64];
}

float median_spacing(const std::vector<Vec3f>& p) {
  std::vector<float> nn;
  for (std::size_t t = 0; t < 128; ++t) {
    const std::size_t i = t * p.size() / 128;
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) best = std::min(best, (p[j] - p[i]).norm());
    nn.push_back(best);
  }
  std::nth_element(nn.begin(), nn.begin() + 64, nn.end());
  return nn[64];
}

// strands/point_grid.h as it was: a uniform grid over a point set for
// fixed-radius neighbour queries. Cells are keyed exactly (21 bits per
// axis) in one sorted array.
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

inline float weight(float d, float R) {
  const float y = 1.f - d / R, y2 = y * y, y4 = y2 * y2;
  return y4 * y4;
}

// --- radius: subsample's weight pass ---------------------------------------

void BM_Radius_PointGrid(benchmark::State& state) {
  const auto& p = roots(std::size_t(state.range(0))).roots;
  const float R = elimination_radius(p);
  std::vector<double> w(p.size());
  for (auto _ : state) {
    const PointGrid grid(p, R);
    for (std::size_t i = 0; i < p.size(); ++i) {
      double sum = 0;
      grid.neighbors(p[i], R, [&](std::uint32_t j, float d) {
        if (j != i) sum += weight(d, R);
      });
      w[i] = sum;
    }
    benchmark::DoNotOptimize(w.data());
  }
}

void BM_Radius_PointIndex(benchmark::State& state) {
  const auto& p = roots(std::size_t(state.range(0))).roots;
  const float R = elimination_radius(p);
  std::vector<double> w(p.size());
  for (auto _ : state) {
    const detail::PointIndex index(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      double sum = 0;
      index.for_each_within(p[i], R, [&](std::uint32_t j, float d) {
        if (j != i) sum += weight(d, R);
      });
      w[i] = sum;
    }
    benchmark::DoNotOptimize(w.data());
  }
}

// --- kth: autofix's root check ---------------------------------------------

constexpr int kNeighbors = 6;

void BM_Kth_PointGrid(benchmark::State& state) {
  const auto& r = roots(std::size_t(state.range(0)));
  const float reach = 8.f * median_spacing(r.roots);
  std::vector<char> out(r.roots.size());
  for (auto _ : state) {
    const PointGrid grid(r.roots, reach);
    auto kth = [&](const Vec3f& q, std::size_t self) {
      std::array<float, kNeighbors> best;
      best.fill(std::numeric_limits<float>::infinity());
      grid.neighbors(q, reach, [&](std::uint32_t j, float d) {
        if (j == self || d >= best.back()) return;
        std::size_t k = kNeighbors - 1;
        for (; k > 0 && best[k - 1] > d; --k) best[k] = best[k - 1];
        best[k] = d;
      });
      return best.back();
    };
    for (std::size_t i = 0; i < r.roots.size(); ++i)
      out[i] = kth(r.tips[i], i) < 0.5f * kth(r.roots[i], i);
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_Kth_PointIndex(benchmark::State& state) {
  const auto& r = roots(std::size_t(state.range(0)));
  const float reach = 8.f * median_spacing(r.roots);
  std::vector<char> out(r.roots.size());
  for (auto _ : state) {
    const detail::PointIndex index(r.roots);
    auto kth = [&](const Vec3f& q, std::size_t self) {
      return index.kth_nearest(q, kNeighbors, std::uint32_t(self), reach);
    };
    for (std::size_t i = 0; i < r.roots.size(); ++i)
      out[i] = kth(r.tips[i], i) < 0.5f * kth(r.roots[i], i);
    benchmark::DoNotOptimize(out.data());
  }
}

// --- nearest: the generator's clump guides ---------------------------------

// The generator's GuideIndex as it was (hairstyle_generator.cpp): nearest
// guide root by a uniform grid with expanding ring search.
class GuideIndex {
 public:
  explicit GuideIndex(std::span<const Vec3f> guides) : guides_(guides) {
    Vec3f hi = Vec3f::Constant(-std::numeric_limits<float>::max());
    lo_ = -hi;
    for (const auto& g : guides) {
      lo_ = lo_.cwiseMin(g);
      hi = hi.cwiseMax(g);
    }
    const Vec3f extent = (hi - lo_).cwiseMax(Vec3f::Constant(1e-6f));
    cell_ = std::cbrt(extent.prod() / (2.f * static_cast<float>(guides.size())));
    cell_ = std::max(cell_, extent.maxCoeff() / 256.f);
    for (int a = 0; a < 3; ++a)
      dims_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell_)));
    std::vector<std::uint32_t> count(std::size_t(dims_[0]) * dims_[1] * dims_[2] + 1, 0);
    for (const auto& g : guides) ++count[cell_index(cell_of(g)) + 1];
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start_ = count;
    items_.resize(guides.size());
    for (std::uint32_t i = 0; i < guides.size(); ++i)
      items_[count[cell_index(cell_of(guides[i]))]++] = i;
  }
  std::uint32_t nearest(const Vec3f& p) const {
    const std::array<int, 3> c = cell_of(p);
    float best = std::numeric_limits<float>::infinity();
    std::uint32_t best_index = 0;
    const int max_ring = std::max({dims_[0], dims_[1], dims_[2]});
    for (int r = 0; r <= max_ring; ++r) {
      for (int x = c[0] - r; x <= c[0] + r; ++x)
        for (int y = c[1] - r; y <= c[1] + r; ++y)
          for (int z = c[2] - r; z <= c[2] + r; ++z) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != r)
              continue;
            if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2])
              continue;
            const std::size_t cell = cell_index({x, y, z});
            for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
              const std::uint32_t i = items_[k];
              const float d = (guides_[i] - p).squaredNorm();
              if (d < best || (d == best && i < best_index)) best = d, best_index = i;
            }
          }
      const float reach = static_cast<float>(r) * cell_;
      if (best <= reach * reach) break;
    }
    return best_index;
  }

 private:
  std::array<int, 3> cell_of(const Vec3f& p) const {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - lo_[a]) / cell_)), 0, dims_[a] - 1);
    return c;
  }
  std::size_t cell_index(const std::array<int, 3>& c) const {
    return (std::size_t(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
  }
  std::span<const Vec3f> guides_;
  Vec3f lo_;
  float cell_ = 1.f;
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, items_;
};

constexpr std::size_t kGuides = 300;  // HairstyleOptions::num_clumps default

void BM_Nearest_GuideIndex(benchmark::State& state) {
  const auto& q = roots(std::size_t(state.range(0))).roots;
  const auto& g = roots(kGuides).roots;
  std::vector<std::uint32_t> out(q.size());
  for (auto _ : state) {
    const GuideIndex index(g);
    for (std::size_t i = 0; i < q.size(); ++i) out[i] = index.nearest(q[i]);
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_Nearest_PointIndex(benchmark::State& state) {
  const auto& q = roots(std::size_t(state.range(0))).roots;
  const auto& g = roots(kGuides).roots;
  std::vector<std::uint32_t> out(q.size());
  for (auto _ : state) {
    const detail::PointIndex index(g);
    for (std::size_t i = 0; i < q.size(); ++i) out[i] = index.nearest(q[i]);
    benchmark::DoNotOptimize(out.data());
  }
}

// --- the library functions built on the index, end to end ------------------

const Strands& hairstyle(std::size_t count) {
  static std::map<std::size_t, Strands> cache;
  auto it = cache.find(count);
  if (it != cache.end()) return it->second;
  HairstyleOptions o;
  o.count = count;
  o.points_per_strand = 16;
  return cache.emplace(count, generate_hairstyle(o, head())).first->second;
}

// Sample elimination keeping a tenth of the strands.
void BM_Subsample(benchmark::State& state) {
  const Strands& s = hairstyle(std::size_t(state.range(0)));
  for (auto _ : state) {
    Strands out = subsample(s);
    benchmark::DoNotOptimize(out.points.data());
  }
}

// Autofix without a mesh: the root check runs on every strand.
void BM_Autofix(benchmark::State& state) {
  const Strands& s = hairstyle(std::size_t(state.range(0)));
  for (auto _ : state) {
    Strands out = autofix(s);
    benchmark::DoNotOptimize(out.points.data());
  }
}

// Generation with 300 clump guides (straight: clumping 0.4), 16 points.
void BM_Generate(benchmark::State& state) {
  HairstyleOptions o;
  o.count = std::size_t(state.range(0));
  o.points_per_strand = 16;
  for (auto _ : state) {
    Strands out = generate_hairstyle(o, head());
    benchmark::DoNotOptimize(out.points.data());
  }
}

// One thread, CPU time: the structures compared on the same queries.
#define POINT_BENCH(fn) BENCHMARK(fn)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)
POINT_BENCH(BM_Radius_PointGrid);
POINT_BENCH(BM_Radius_PointIndex);
POINT_BENCH(BM_Kth_PointGrid);
POINT_BENCH(BM_Kth_PointIndex);
POINT_BENCH(BM_Nearest_GuideIndex);
POINT_BENCH(BM_Nearest_PointIndex);
// The library functions (parallel): CPU time of the whole process, less
// disturbed than wall time on a shared machine.
#define LIBRARY_BENCH(fn)             \
  BENCHMARK(fn)                       \
      ->Arg(10000)                    \
      ->Arg(100000)                   \
      ->Unit(benchmark::kMillisecond) \
      ->MeasureProcessCPUTime()       \
      ->UseRealTime()
LIBRARY_BENCH(BM_Subsample);
LIBRARY_BENCH(BM_Autofix);
LIBRARY_BENCH(BM_Generate);

}  // namespace

BENCHMARK_MAIN();
