// check_printability on the parametric head's closed mesh at 200k faces
// (resolution 100: 20 r^2 faces): topology alone, with the self-intersection
// test (BVH broad phase + exact-enough narrow phase), and with the wall
// thickness at print size (one Embree ray per face). These timings were
// assertions in geometry's unit tests before.
#include <benchmark/benchmark.h>

#include "hairfab/geometry/printability.h"
#include "hairfab/spatial/parametric_head.h"

namespace {

using namespace hairfab;

const TriMesh& head_mesh() {
  static const TriMesh m = ParametricHead{}.mesh(100);
  return m;
}

void BM_CheckPrintability200k(benchmark::State& state, bool self_intersections, bool thickness) {
  PrintabilityOptions o;
  o.check_self_intersections = self_intersections;
  o.print_height_mm = thickness ? 200.0 : 0.0;
  for (auto _ : state) {
    PrintabilityReport r = check_printability(head_mesh(), o);
    benchmark::DoNotOptimize(r.shells);
  }
  state.counters["faces"] = static_cast<double>(head_mesh().num_faces());
}
BENCHMARK_CAPTURE(BM_CheckPrintability200k, topology, false, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_CheckPrintability200k, self_intersections, true, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_CheckPrintability200k, thickness, false, true)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
