// Strand operations on a realistic load: 10,000 strands x 100 points grown
// on the parametric head (resample, statistics, head penetration). These
// timings were assertions in the unit tests before; speed lives here.
#include <benchmark/benchmark.h>

#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/strands/penetration.h"
#include "hairfab/strands/resample.h"
#include "hairfab/strands/strand_stats.h"

namespace {

using namespace hairfab;

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

const Strands& hair() {
  static const Strands s = [] {
    HairstyleOptions o;
    o.style = HairStyle::kWavy;
    o.count = 10000;
    o.points_per_strand = 100;
    return generate_hairstyle(o, head());
  }();
  return s;
}

void BM_Resample10kTo64(benchmark::State& state, ResampleSpacing spacing) {
  ResampleOptions o;
  o.mode = ResampleMode::kPointCount;
  o.num_points = 64;
  o.spacing = spacing;
  for (auto _ : state) {
    Strands out = resample(hair(), o);
    benchmark::DoNotOptimize(out.points.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(hair().num_points()));
}
BENCHMARK_CAPTURE(BM_Resample10kTo64, arc, ResampleSpacing::kArcLength)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Resample10kTo64, chord, ResampleSpacing::kChord)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StrandStats10k(benchmark::State& state) {
  for (auto _ : state) {
    StrandStats s = compute_strand_stats(hair());
    benchmark::DoNotOptimize(s.mean_curvature);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(hair().num_points()));
}
BENCHMARK(BM_StrandStats10k)->Unit(benchmark::kMillisecond)->UseRealTime();

// Every point against the head mesh (resolution 48, 46k faces); the BVH is
// built once outside the loop, as autofix and penetration --fix use it.
void BM_Penetration10k(benchmark::State& state) {
  static const MeshDistance md(head().mesh(48));
  PenetrationOptions o;
  o.margin = static_cast<float>(state.range(0)) * 1e-3f;
  for (auto _ : state) {
    PenetrationReport r = find_penetrations(hair(), md, o);
    benchmark::DoNotOptimize(r.num_points_inside);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(hair().num_points()));
}
BENCHMARK(BM_Penetration10k)->Arg(0)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
