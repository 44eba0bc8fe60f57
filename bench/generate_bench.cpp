// Procedural hairstyle generation: 10,000 strands x 64 points on the
// parametric head (target: under 1 s on 2 cores), head mesh construction,
// and growth on a mesh head (BVH distance queries instead of the analytic
// field).
#include <benchmark/benchmark.h>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"

namespace {

using namespace hairfab;

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

void generate(benchmark::State& state, HairStyle style) {
  HairstyleOptions o;
  o.style = style;
  o.count = 10000;
  o.points_per_strand = 64;
  for (auto _ : state) {
    Strands s = generate_hairstyle(o, head());
    benchmark::DoNotOptimize(s.points.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(o.count));
}

void BM_GenerateStraight10k(benchmark::State& state) {
  generate(state, HairStyle::kStraight);
}
void BM_GenerateCurly10k(benchmark::State& state) {
  generate(state, HairStyle::kCurly);
}
BENCHMARK(BM_GenerateStraight10k)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GenerateCurly10k)->Unit(benchmark::kMillisecond)->UseRealTime();

// Building a ParametricHead (its scalp sampling mesh, resolution 48).
void BM_ParametricHeadBuild(benchmark::State& state) {
  for (auto _ : state) {
    ParametricHead h;
    benchmark::DoNotOptimize(&h);
  }
}
BENCHMARK(BM_ParametricHeadBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

// The head's closed mesh at resolution r (20 r^2 faces).
void BM_HeadMesh(benchmark::State& state) {
  const int resolution = static_cast<int>(state.range(0));
  for (auto _ : state) {
    TriMesh m = head().mesh(resolution);
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.counters["faces"] = 20.0 * resolution * resolution;
}
BENCHMARK(BM_HeadMesh)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

// 2,000 straight strands x 64 points on the head's mesh (resolution 32).
void BM_GenerateMeshHead2k(benchmark::State& state) {
  const MeshHead mesh_head(head().mesh(32));
  HairstyleOptions o;
  o.count = 2000;
  for (auto _ : state) {
    Strands s = generate_hairstyle(o, mesh_head);
    benchmark::DoNotOptimize(s.points.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(o.count));
}
BENCHMARK(BM_GenerateMeshHead2k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
