// Reading and writing the real hair files (issue target: < 20 ms each on the
// 2-core development machine). Files come from ../shared/data/hair; missing
// ones are skipped with a message.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/ply.h"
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

// The generic PLY parser on ~10 MB of binary: 550k vertices (x y z float,
// red green blue uchar) and 110k quads (was a 2 s bound in ply_test).
void BM_ParseLargeBinaryPly(benchmark::State& state) {
  const std::size_t nv = 550000, nf = 110000;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  hairfab::io::PlyElement v{.name = "vertex", .count = nv};
  std::vector<float> c(nv);
  for (const char* name : {"x", "y", "z"}) {
    for (float& x : c) x = u(rng);
    v.properties.push_back(hairfab::io::PlyProperty::scalar<float>(name, c));
  }
  const std::vector<std::uint8_t> color(nv, 7);
  for (const char* name : {"red", "green", "blue"})
    v.properties.push_back(hairfab::io::PlyProperty::scalar<std::uint8_t>(name, color));
  hairfab::io::PlyElement f{.name = "face", .count = nf};
  std::vector<std::int32_t> indices(4 * nf);
  std::vector<std::uint64_t> offsets(nf + 1);
  for (auto& i : indices) i = static_cast<std::int32_t>(rng() % nv);
  for (std::size_t i = 0; i <= nf; ++i) offsets[i] = 4 * i;
  f.properties.push_back(hairfab::io::PlyProperty::list<std::int32_t>(
      "vertex_indices", hairfab::io::PlyType::kUint8, indices, offsets));
  hairfab::io::PlyFile ply;
  ply.elements = {v, f};
  const std::string bytes = hairfab::io::serialize_ply(ply);
  for (auto _ : state)
    benchmark::DoNotOptimize(hairfab::io::parse_ply({bytes.data(), bytes.size()}, "big.ply"));
  state.SetBytesProcessed(state.iterations() * bytes.size());
}
BENCHMARK(BM_ParseLargeBinaryPly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
