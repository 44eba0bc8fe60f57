// Timing of Bonneel et al. 2009's feature and search (issue 13 targets on
// the 2-core development machine: the feature of a 640x480 image <= 60 ms,
// Bonneel ~600 ms; an exact search over 5,000 signatures <= 0.5 s, Bonneel
// ~20 s), and one 50 x 50 EMD against OpenCV's cv::EMD on the same pair.
//
// The inputs are renders, not noise, because the pruning depends on how the
// database's features spread: a generated hairstyle on the parametric head,
// back view, flash, Marschner fibres with Bonneel's radius. The feature is
// timed on one 640x480 dual-scattering render (mask by sec. 4.2's rule).
// The database: 500 materials drawn as sec. 4.2 (m1_hat, m2_hat ~ U[0, 1],
// lobe widths ~ U[2, 20] deg), each re-shaded (DualReshader) at 160x120 in
// 10 views jittered by +-2.5 deg (camera and flash), 5,000 features; the
// queries are 16 other materials in an 11th view. Clumps of 10 views per
// material leave a query farther from its nearest neighbour than 5,000
// distinct materials would, so the pruning here is if anything
// pessimistic. Building the database (the materials' dual scattering
// tables, mostly) takes about a minute on the idle machine. Run with
// --benchmark_repetitions=5 for medians.
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/appearance/hair_feature.h"
#include "hairfab/appearance/signature_search.h"
#include "hairfab/render/dual_reshade.h"
#include "hairfab/render/framing.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/melanin.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/util/log.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace {

using namespace hairfab;

constexpr int kMaterials = 500, kViews = 10, kQueries = 16;

constexpr int kDatabaseWidth = 160, kDatabaseHeight = 120;

// The hairstyle and one 640x480 render of it.
struct Scene {
  TriMesh head = ParametricHead{}.mesh(32);
  Strands hair;
  HairScene scene;
  Image render;  // linear RGB
  Image render_mask;

  static Strands make_hair() {
    HairstyleOptions o;
    o.count = 8000;
    o.points_per_strand = 32;
    return generate_hairstyle(o, ParametricHead{});
  }
  static HairSceneOptions scene_options(const Strands& s) {
    HairSceneOptions o;
    o.radius = bonneel_fibre_radius(s);
    return o;
  }
  // The back view (-z) turned by yaw about +y and pitch about +x.
  Camera camera(int width, int height, double yaw_deg, double pitch_deg) const {
    const auto [lo, hi] = scene.bounds();
    const double yaw = yaw_deg * M_PI / 180, pitch = pitch_deg * M_PI / 180;
    const Eigen::Vector3d direction(-std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                                    -std::cos(yaw) * std::cos(pitch));
    return frame_box(lo.cast<double>(), hi.cast<double>(), direction, width, height);
  }

  Scene() : hair(make_hair()), scene(hair, &head, scene_options(hair)) {
    set_log_level(LogLevel::kWarning);
    render = render_hair(scene, camera(640, 480, 0, 0)).color;
    render_mask = blue_background_mask(render);
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

// Sec. 4.2's sampling of the fibre material.
HairRenderOptions random_material(Rng& rng) {
  HairRenderOptions o;
  const float m1 = bonneel_melanin_from_hat(float(1 - rng.uniform()));
  const float m2 = bonneel_melanin_from_hat(float(1 - rng.uniform()));
  o.marschner.sigma_a = bonneel_absorption(m1, m2);
  o.marschner.beta_r_deg = float(rng.uniform(2, 20));
  o.marschner.beta_tt_deg = float(rng.uniform(2, 20));
  o.marschner.beta_trt_deg = float(rng.uniform(2, 20));
  return o;
}

// The database and the queries: features of re-shaded renders.
struct Database {
  std::vector<ColorSignature> signatures;  // material m, view v at m * kViews + v
  std::vector<ColorSignature> queries;

  Database() {
    const Scene& s = scene();
    Rng rng(2009);
    std::vector<HairRenderOptions> views;  // the last one: the queries'
    std::vector<DualReshader> reshaders;
    reshaders.reserve(kViews + 1);
    for (int v = 0; v < kViews + 1; ++v) {
      HairRenderOptions g;
      g.flash_elevation_deg = 15.f + float(rng.uniform(-2.5, 2.5));
      g.flash_azimuth_deg = float(rng.uniform(-2.5, 2.5));
      views.push_back(g);
      reshaders.emplace_back(
          s.scene,
          s.camera(kDatabaseWidth, kDatabaseHeight, rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5)),
          g);
    }
    std::vector<HairRenderOptions> materials;
    for (int m = 0; m < kMaterials + kQueries; ++m) materials.push_back(random_material(rng));
    signatures.resize(kMaterials * kViews);
    queries.resize(kQueries);
    parallel_for(
        0, materials.size(),
        [&](std::size_t m) {
          HairRenderOptions o = materials[m];
          const DualScatteringTables tables = build_dual_scattering_tables(o);
          const bool query = m >= std::size_t(kMaterials);
          for (int v = query ? kViews : 0; v < (query ? kViews + 1 : kViews); ++v) {
            o.flash_elevation_deg = views[v].flash_elevation_deg;
            o.flash_azimuth_deg = views[v].flash_azimuth_deg;
            const Image color = reshaders[v].shade(o, tables).color;
            ColorSignature f = hair_color_signature(color, blue_background_mask(color));
            (query ? queries[m - kMaterials] : signatures[m * kViews + v]) = std::move(f);
          }
        },
        1);
  }
};

const Database& database() {
  static const Database d;
  return d;
}

void BM_Feature640x480(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) {
    ColorSignature f = hair_color_signature(s.render, s.render_mask);
    benchmark::DoNotOptimize(f.weights.data());
  }
  int pixels = 0;
  for (const float m : s.render_mask.data) pixels += m > 0.5f;
  state.counters["hair_pixels"] = pixels;
  state.counters["clusters"] = double(hair_color_signature(s.render, s.render_mask).size());
}

void BM_BlueBackgroundMask640x480(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) {
    Image mask = blue_background_mask(s.render);
    benchmark::DoNotOptimize(mask.data.data());
  }
}

// One query per iteration (cycling through the queries), k = 1 or 10.
void BM_Search5000(benchmark::State& state) {
  const Database& s = database();
  const SignatureIndex index(s.signatures);
  const std::size_t k = std::size_t(state.range(0));
  std::size_t q = 0, evaluated = 0, searches = 0;
  for (auto _ : state) {
    SignatureSearchStats stats;
    auto matches = index.nearest(s.queries[q++ % s.queries.size()], k, &stats);
    benchmark::DoNotOptimize(matches.data());
    evaluated += stats.evaluated;
    ++searches;
  }
  state.counters["emd_evaluated_fraction"] = double(evaluated) / double(searches * index.size());
}

// The same without pruning (k = every signature): the brute-force reference.
void BM_Search5000AllDistances(benchmark::State& state) {
  const Database& s = database();
  const SignatureIndex index(s.signatures);
  std::size_t q = 0;
  for (auto _ : state) {
    auto matches = index.nearest(s.queries[q++ % s.queries.size()], index.size());
    benchmark::DoNotOptimize(matches.data());
  }
}

// A pair of 50-cluster render features (two database materials).
std::pair<const ColorSignature*, const ColorSignature*> emd_pair() {
  const ColorSignature* a = nullptr;
  for (const ColorSignature& f : database().signatures)
    if (f.size() == 50) {
      if (!a)
        a = &f;
      else if (&f - a >= kViews)
        return {a, &f};
    }
  return {nullptr, nullptr};
}

void BM_Emd50x50(benchmark::State& state) {
  const auto [a, b] = emd_pair();
  if (!a) return state.SkipWithError("no 50-cluster pair");
  for (auto _ : state) benchmark::DoNotOptimize(earth_movers_distance(*a, *b));
  state.counters["emd"] = earth_movers_distance(*a, *b);
}

cv::Mat opencv_signature(const ColorSignature& s) {
  cv::Mat m(int(s.size()), 4, CV_32F);
  for (int i = 0; i < int(s.size()); ++i) {
    m.at<float>(i, 0) = s.weights[i];
    for (int k = 0; k < 3; ++k) m.at<float>(i, k + 1) = s.colors[i][k];
  }
  return m;
}

void BM_OpenCvEmd50x50(benchmark::State& state) {
  const auto [a, b] = emd_pair();
  if (!a) return state.SkipWithError("no 50-cluster pair");
  const cv::Mat sa = opencv_signature(*a), sb = opencv_signature(*b);
  for (auto _ : state) benchmark::DoNotOptimize(cv::EMD(sa, sb, cv::DIST_L2));
  state.counters["emd"] = cv::EMD(sa, sb, cv::DIST_L2);
}

BENCHMARK(BM_Feature640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BlueBackgroundMask640x480)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Search5000)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Search5000AllDistances)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Emd50x50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvEmd50x50)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
