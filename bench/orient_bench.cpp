// Timing of orientation_pyramid (orient/orientation_field.h: Luo et al.
// 2012 section 2, 180 oriented DoG filters on a 3-level pyramid) against
// the target of <= 0.5 s per 648x432 view on the 2-core development
// machine, and at 1296x864. The input is a synthetic "hair" image: a
// grating whose angle and period drift across the image plus noise, so
// that every pixel has a different argmax.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "hairfab/orient/orientation_field.h"

namespace {

using namespace hairfab;

Image stripes_and_noise(int w, int h) {
  Image image(w, h, 3);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.f, 0.05f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Local angle and period vary smoothly: curved, wavy strands.
      const float u = float(x) / w, v = float(y) / h;
      const float phase = 2 * 3.14159265f * (12 * u + 40 * v + 3 * std::sin(6 * u + 4 * v)) * w / 648.f;
      const float grey = 0.4f + 0.25f * std::sin(phase) + noise(rng);
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = grey * (0.9f + 0.1f * c);
    }
  return image;
}

void BM_OrientationPyramid(benchmark::State& state) {
  const int w = int(state.range(0)), h = w * 2 / 3;
  const Image image = stripes_and_noise(w, h);
  Image mask(w, h, 1, 1.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w / 8; ++x) mask.at(x, y) = 0.f;  // a background strip
  OrientationFieldOptions options;
  options.orientations = int(state.range(1));
  for (auto _ : state) {
    std::vector<Image> levels = orientation_pyramid(image, &mask, options);
    benchmark::DoNotOptimize(levels.back().data.data());
  }
  state.counters["pixels"] = double(w) * h;
}

void BM_OrientationField(benchmark::State& state) {  // level 0 only
  const int w = int(state.range(0)), h = w * 2 / 3;
  const Image image = stripes_and_noise(w, h);
  for (auto _ : state) {
    Image field = orientation_field(image, nullptr);
    benchmark::DoNotOptimize(field.data.data());
  }
}

}  // namespace

// (width, orientations): the 648x432 and 1296x864 with N = 180.
BENCHMARK(BM_OrientationPyramid)->Args({648, 180})->Args({1296, 180})->Args({648, 36})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OrientationField)->Arg(648)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
