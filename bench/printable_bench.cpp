// Timing of hairfab printable (make_printable) per method on a 10k-strand
// hairstyle at ~100k faces (issue target: chen and wrap <= 10 s on the
// 2-core development machine) and on sintel.tfx. Each benchmark is one
// full pipeline run; run with --benchmark_repetitions=5 for medians. The
// voxel baseline on the same input is the reference measured in the same
// run. Per-stage seconds are reported as counters.
#include <benchmark/benchmark.h>

#include "bench_data.h"

#include <filesystem>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/util/log.h"

namespace {

using namespace hairfab;

const Strands& generated_10k() {
  static const Strands s = [] {
    HairstyleOptions o;
    o.style = HairStyle::kWavy;
    o.count = 10'000;
    return generate_hairstyle(o, ParametricHead{});
  }();
  return s;
}

const Strands* sintel() { return bench::shared_strands("sintel.tfx"); }

void run(benchmark::State& state, PrintableMethod method, const Strands* strands, int wrap_blocks = 2) {
  set_log_level(LogLevel::kWarning);
  if (!strands) {
    state.SkipWithError("shared data not found");
    return;
  }
  PrintableOptions options;
  options.method = method;
  options.wrap.blocks = wrap_blocks;
  PrintableReport report;
  for (auto _ : state) {
    TriMesh mesh = make_printable(*strands, nullptr, options, &report);
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  state.counters["faces"] = double(report.fidelity ? report.fidelity->faces : 0);
  for (const StageTime& stage : report.run.stages) state.counters[stage.name + "_s"] = stage.seconds;
}

void BM_Generated10k(benchmark::State& state, PrintableMethod method) {
  run(state, method, &generated_10k());
}
// The wrap in one piece (wrap.blocks = 1): what the parallel halves save.
void BM_Generated10kOneWrap(benchmark::State& state) { run(state, PrintableMethod::kWrap, &generated_10k(), 1); }
void BM_Sintel(benchmark::State& state, PrintableMethod method) { run(state, method, sintel()); }

BENCHMARK_CAPTURE(BM_Generated10k, voxel_baseline, PrintableMethod::kVoxel)
    ->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Generated10k, chen, PrintableMethod::kChen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Generated10k, wrap, PrintableMethod::kWrap)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Generated10k, sdf, PrintableMethod::kSdf)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Generated10kOneWrap)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Sintel, chen, PrintableMethod::kChen)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Sintel, wrap, PrintableMethod::kWrap)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
