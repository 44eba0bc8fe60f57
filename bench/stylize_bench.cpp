// Timing of hairfab stylize (stylize_mesh) against the target: a
// 500K-vertex proxy with 8 views at 2592 x 1728 fully stylized (2
// iterations + geometry) in <= 3 minutes on the 2-core development
// machine, peak memory <= 8 GB; and the scaling over 100K, 250K and 500K
// vertices. The proxy is an analytic striped sphere (testing/
// striped_sphere.h) photographed by the paper's eight views (two rings of
// four) with their masks; the photos are made once per size, outside the
// timing. One full
// pipeline run per benchmark; per-stage seconds and the process's peak
// resident memory are reported as counters.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>

#include "hairfab/stylize/stylize_mesh.h"
#include "hairfab/testing/striped_sphere.h"
#include "hairfab/util/log.h"

namespace {

using namespace hairfab;

void BM_StylizeSphere(benchmark::State& state) {
  set_log_level(LogLevel::kWarning);
  const int vertices = int(state.range(0));
  const int width = int(state.range(1)), height = width * 2 / 3;
  // rings x 2 rings segments + 2 vertices.
  const int rings = int(std::lround(std::sqrt(vertices / 2.0)));
  TriMesh proxy = testing::make_uv_sphere(1.f, rings, 2 * rings);
  proxy.hair_mask.resize(proxy.num_vertices());
  for (std::size_t v = 0; v < proxy.num_vertices(); ++v) proxy.hair_mask[v] = proxy.positions[v].y() > -0.3f;
  std::vector<Camera> cameras = testing::sphere_ring_cameras(4, 30.0, width, height);
  for (const Camera& c : testing::sphere_ring_cameras(4, -10.0, width, height)) cameras.push_back(c);
  std::vector<Image> photos, masks;
  for (const Camera& c : cameras) {
    photos.push_back(testing::photograph_striped_sphere(c));
    masks.push_back(testing::striped_sphere_mask(c));  // a capture's hair masks
  }
  StylizeMeshOptions options;
  options.print_height_mm = 60;
  StylizeMeshReport report;
  for (auto _ : state) {
    StylizeMeshResult r = stylize_mesh(proxy, cameras, photos, masks, options);
    benchmark::DoNotOptimize(r.mesh.colors.data());
    report = std::move(r.report);
  }
  state.counters["vertices"] = double(proxy.num_vertices());
  for (const StageTime& stage : report.run.stages) state.counters[stage.name + "_s"] += stage.seconds;
  state.counters["printable"] = report.check.printable() ? 1 : 0;
  for (const std::string& p : report.check.problems) std::fprintf(stderr, "not printable: %s\n", p.c_str());
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_gb"] = double(usage.ru_maxrss) / (1024.0 * 1024.0);
}

}  // namespace

// (vertices, photo width): the three sizes at the paper's 2592 x 1728,
// and a quick case.
BENCHMARK(BM_StylizeSphere)
    ->Args({20'000, 648})
    ->Args({100'000, 2592})
    ->Args({250'000, 2592})
    ->Args({500'000, 2592})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_MAIN();
