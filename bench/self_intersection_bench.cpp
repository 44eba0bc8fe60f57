// The self-intersection test and the triangle BVH on ~200k-face meshes:
//   - check_printability with and without its self-intersection test (the
//     difference is the test's cost) on a closed head mesh (200k faces, no
//     intersections) and on tubes around 1,500 generated strands (~190k
//     faces, thousands of crossing pairs);
//   - repair_mesh on the head mesh (its self-intersection count included);
//   - MeshDistance construction and closest-point queries (the other user
//     of the BVH).
// Wall and process CPU time (the steadier one on a shared machine). Run
// with --benchmark_repetitions=5 and read the medians.
#include <benchmark/benchmark.h>

#include "hairfab/geometry/mesh_repair.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/strands/tubify.h"
#include "hairfab/util/rng.h"

namespace {

using namespace hairfab;

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

const TriMesh& head_mesh() {
  static const TriMesh m = head().mesh(100);  // 20 x 100^2 faces
  return m;
}

const TriMesh& tubes() {
  static const TriMesh m = [] {
    HairstyleOptions o;
    o.style = HairStyle::kCurly;
    o.count = 1500;
    o.points_per_strand = 22;
    TubifyOptions t;
    t.sides = 3;
    t.radius = 0.15f;
    return tubify(generate_hairstyle(o, head()), t);
  }();
  return m;
}

const TriMesh& mesh_of(int which) {
  return which == 0 ? head_mesh() : tubes();
}

void BM_CheckPrintability(benchmark::State& state) {
  const TriMesh& m = mesh_of(int(state.range(0)));
  PrintabilityOptions o;
  o.check_self_intersections = state.range(1) != 0;
  std::size_t pairs = 0;
  for (auto _ : state) {
    const PrintabilityReport r = check_printability(m, o);
    pairs = r.self_intersecting_pairs;
    benchmark::DoNotOptimize(pairs);
  }
  state.counters["faces"] = double(m.num_faces());
  state.counters["pairs"] = double(pairs);
}
// Args: mesh (0 head, 1 tubes), self-intersection test on.
BENCHMARK(BM_CheckPrintability)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_RepairHeadMesh(benchmark::State& state) {
  MeshRepairReport rep;
  for (auto _ : state) {
    TriMesh r = repair_mesh(head_mesh(), {}, &rep);
    benchmark::DoNotOptimize(r.faces.data());
  }
  state.counters["pairs"] = double(rep.self_intersecting_pairs_before);
}
BENCHMARK(BM_RepairHeadMesh)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_MeshDistanceBuild(benchmark::State& state) {
  for (auto _ : state) {
    MeshDistance d(head_mesh());
    benchmark::DoNotOptimize(&d);
  }
}
BENCHMARK(BM_MeshDistanceBuild)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// 100k closest-point queries in the head's bounding box, single thread.
void BM_MeshDistanceClosest(benchmark::State& state) {
  const MeshDistance d(head_mesh());
  std::vector<Vec3f> q(100000);
  Rng rng(3);
  const Vec3f lo = d.bounds_min(), hi = d.bounds_max();
  for (Vec3f& p : q)
    for (int a = 0; a < 3; ++a) p[a] = float(rng.uniform(lo[a] - 2.0, hi[a] + 2.0));
  for (auto _ : state) {
    float sum = 0;
    for (const Vec3f& p : q) sum += d.closest(p).distance;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_MeshDistanceClosest)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
