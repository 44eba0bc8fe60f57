// Reading and writing the real hair files (issue target: < 20 ms each on the
// 2-core development machine). Files come from ../shared/data/hair; missing
// ones are skipped with a message.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/strand_io.h"

namespace {

using hairfab::io::StrandFormat;

std::filesystem::path data_file(const char* name) {
  return std::filesystem::path(HAIRFAB_SHARED_DATA) / name;
}

void BM_Read(benchmark::State& state, const char* name) {
  auto path = data_file(name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("real data file not found");
    return;
  }
  std::size_t points = 0;
  for (auto _ : state) {
    hairfab::Strands s = hairfab::io::read_strands(path);
    points = s.num_points();
    benchmark::DoNotOptimize(s.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(path));
}

void BM_Write(benchmark::State& state, const char* name) {
  auto path = data_file(name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("real data file not found");
    return;
  }
  hairfab::Strands s = hairfab::io::read_strands(path);
  auto out = std::filesystem::temp_directory_path() /
             ("hairfab_bench_" + path.filename().string());
  for (auto _ : state) hairfab::io::write_strands(s, out);
  std::filesystem::remove(out);
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(path));
}

BENCHMARK_CAPTURE(BM_Read, harolongo_data, "harolongo.data")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Write, harolongo_data, "harolongo.data")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Read, sintel_tfx, "sintel.tfx")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Write, sintel_tfx, "sintel.tfx")->Unit(benchmark::kMillisecond);
// Baseline in the same run: the raw cost of pulling the bytes in.
void BM_ReadBytesOnly(benchmark::State& state) {
  auto path = data_file("harolongo.data");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("real data file not found");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(hairfab::io::read_file_bytes(path).data());
}
BENCHMARK(BM_ReadBytesOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
