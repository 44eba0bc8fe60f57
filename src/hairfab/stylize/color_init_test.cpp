// Stage 2 of the mesh pipeline: colour initialisation (sections 5.1-5.3).
#include "hairfab/stylize/color_init.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "hairfab/core/color_space.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

Image random_rgb(int w, int h, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Image image(w, h, channels);
  for (float& x : image.data) x = u(rng);
  return image;
}

Image constant(int w, int h, const Eigen::Vector3f& c) {
  Image image(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) image.at(x, y, k) = c[k];
  return image;
}

Eigen::Vector3f pixel_of(const Image& image, int x, int y) {
  return {image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)};
}

// Cameras only give sizes to initialize_vertex_colors.
std::vector<Camera> cameras(std::size_t n, int w = 32, int h = 24) {
  std::vector<Camera> cams;
  for (std::size_t j = 0; j < n; ++j)
    cams.push_back(Camera::look_at(Vec3d(double(j), 0, 5), Vec3d::Zero(), Vec3d(0, 1, 0), 40.0, w, h));
  return cams;
}

// Hand-built VertexViews: per vertex a list of (view, weight, pixel).
VertexViews make_views(const std::vector<std::vector<ViewSample>>& rows) {
  VertexViews views;
  views.offsets.push_back(0);
  for (const auto& row : rows) {
    std::int32_t best = -1;
    float best_w = -1;
    for (const ViewSample& s : row) {
      if (s.weight > best_w) best_w = s.weight, best = std::int32_t(views.samples.size());
      views.samples.push_back(s);
    }
    views.offsets.push_back(std::uint32_t(views.samples.size()));
    views.best.push_back(best);
    views.pixel_size.push_back(best >= 0 ? 0.01f : 0.f);
  }
  return views;
}

// Bands given directly: low = constant disc colour, high = constant offset.
ViewBands bands_of(const Eigen::Vector3f& low, const Eigen::Vector3f& high, int w = 32, int h = 24) {
  return {constant(w, h, low), constant(w, h, high)};
}

TEST(ColorBands, LowPlusHighIsTheImageInDiscHsv) {
  const Image rgb = random_rgb(40, 30, 3, 1);
  const ViewBands b = split_view_bands(rgb);
  ASSERT_EQ(b.low.channels, 3);
  ASSERT_EQ(b.high.width, 40);
  double high_energy = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      const Eigen::Vector3f disc = rgb_to_hsv_disc(pixel_of(rgb, x, y));
      EXPECT_LT((pixel_of(b.low, x, y) + pixel_of(b.high, x, y) - disc).norm(), 1e-6f);
      high_energy += pixel_of(b.high, x, y).squaredNorm();
    }
  // Noise is high-frequency: almost all of it ends up in the high band, and
  // the low band is nearly flat (its V spreads far less than the image's;
  // not zero on so small an image, whose replicated borders weigh in).
  EXPECT_GT(high_energy / (40 * 30), 0.05);
  const auto v_std = [](const Image& image, bool disc) {
    double sum = 0, sum2 = 0;
    const int n = image.width * image.height;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const double v = disc ? image.at(x, y, 2) : rgb_to_hsv(pixel_of(image, x, y)).z();
        sum += v, sum2 += v * v;
      }
    return std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  };
  EXPECT_LT(v_std(b.low, true), 0.15 * v_std(rgb, false));
}

TEST(ColorBands, GrayAlphaAndNoSplit) {
  // 1 channel: gray, no chroma; a 4th channel is ignored.
  Image gray(8, 8, 1, 0.3f);
  const ViewBands g = split_view_bands(gray);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(g.low.at(3, 3, k), k == 2 ? 0.3f : 0.f, 1e-6f);
  EXPECT_NEAR(pixel_of(g.high, 3, 3).norm(), 0.f, 1e-6f);
  const Image rgb = random_rgb(12, 10, 3, 2);
  Image rgba(12, 10, 4);
  std::mt19937 rng(5);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 12; ++x) {
      for (int k = 0; k < 3; ++k) rgba.at(x, y, k) = rgb.at(x, y, k);
      rgba.at(x, y, 3) = float(rng() % 2);
    }
  ColorBandOptions options;
  options.dog_sigma_px = 2;
  const ViewBands a = split_view_bands(rgb, options), b = split_view_bands(rgba, options);
  EXPECT_EQ(a.low.data, b.low.data);
  EXPECT_EQ(a.high.data, b.high.data);
  // sigma 0: everything is low.
  options.dog_sigma_px = 0;
  const ViewBands all = split_view_bands(rgb, options);
  for (float v : all.high.data) EXPECT_EQ(v, 0.f);
}

TEST(ColorBands, MaskKeepsTheBackdropOutOfTheLowBand) {
  // Brown hair on the left, a blue backdrop on the right, the mask on the
  // boundary: with the mask the hair's low band is the hair's colour up to
  // the edge; without, it takes in blue there.
  const Eigen::Vector3f brown(0.4f, 0.25f, 0.1f), blue(0.1f, 0.2f, 0.9f);
  Image rgb(40, 20, 3), mask(40, 20, 1);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      const Eigen::Vector3f c = x < 20 ? brown : blue;
      for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = c[k];
      mask.at(x, y) = x < 20 ? 1.f : 0.f;
    }
  ColorBandOptions options;
  options.dog_sigma_px = 5;
  const ViewBands with = split_view_bands(rgb, options, &mask), without = split_view_bands(rgb, options);
  const Eigen::Vector3f brown_disc = rgb_to_hsv_disc(brown), blue_disc = rgb_to_hsv_disc(blue);
  EXPECT_LT((pixel_of(with.low, 19, 10) - brown_disc).norm(), 1e-5f);
  EXPECT_LT((pixel_of(with.low, 20, 10) - blue_disc).norm(), 1e-5f);
  EXPECT_GT((pixel_of(without.low, 19, 10) - brown_disc).norm(), 0.1f);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x)
      EXPECT_LT((pixel_of(with.low, x, y) + pixel_of(with.high, x, y) - rgb_to_hsv_disc(pixel_of(rgb, x, y))).norm(),
                1e-6f);
}

TEST(ColorInit, LowIsTheForeshorteningWeightedAverage) {
  // Constant-colour views: their low bands are those colours (eq. 1's c^j).
  const std::vector<Eigen::Vector3f> rgb = {{0.8f, 0.2f, 0.1f}, {0.3f, 0.6f, 0.2f}, {0.2f, 0.3f, 0.9f}};
  const std::vector<Camera> cams = cameras(3);
  std::vector<ViewBands> bands;
  for (const auto& c : rgb) bands.push_back(split_view_bands(constant(32, 24, c)));
  const VertexViews views = make_views({{{0, 0.2f, {3.f, 4.f}}, {1, 0.5f, {10.5f, 7.5f}}, {2, 0.9f, {31.f, 23.f}}},
                                        {},
                                        {{1, 0.7f, {5.f, 5.f}}}});
  const VertexColors colors = initialize_vertex_colors(views, cams, bands);
  ASSERT_EQ(colors.low.size(), 3u);
  const Eigen::Vector3f expected =
      (0.2f * rgb_to_hsv_disc(rgb[0]) + 0.5f * rgb_to_hsv_disc(rgb[1]) + 0.9f * rgb_to_hsv_disc(rgb[2])) / 1.6f;
  EXPECT_LT((colors.low[0] - expected).norm(), 1e-5f);
  EXPECT_LT((colors.low[2] - rgb_to_hsv_disc(rgb[1])).norm(), 1e-5f);
  EXPECT_LT(colors.high[0].norm(), 1e-5f);  // flat views: no high band
  // Unseen: zeros.
  EXPECT_EQ(colors.low[1], Eigen::Vector3f::Zero());
  EXPECT_EQ(colors.high[1], Eigen::Vector3f::Zero());
  EXPECT_EQ(colors.equalization[1], 0.f);
}

TEST(ColorInit, HighComesFromTheBestViewAtItsPixel) {
  // Same low band everywhere (no equalisation); the high bands differ.
  const Eigen::Vector3f low(0.1f, 0.0f, 0.5f);
  const std::vector<Camera> cams = cameras(3);
  std::vector<ViewBands> bands = {bands_of(low, {0.01f, 0.02f, 0.03f}), bands_of(low, {-0.02f, 0.01f, -0.04f}),
                                  bands_of(low, Eigen::Vector3f::Zero())};
  // View 2's high band: a ramp in x (index space), to check the pixel.
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) bands[2].high.at(x, y, 2) = 0.001f * float(x);
  const VertexViews views = make_views({{{0, 0.3f, {4.f, 4.f}}, {1, 0.8f, {4.f, 4.f}}, {2, 0.5f, {4.f, 4.f}}},
                                        {{0, 0.9f, {4.f, 4.f}}, {1, 0.2f, {4.f, 4.f}}},
                                        {{2, 0.6f, {10.5f, 5.5f}}},
                                        {{2, 0.6f, {10.f, 5.5f}}}});
  const VertexColors colors = initialize_vertex_colors(views, cams, bands, {.high_boost = 1.0});
  EXPECT_LT((colors.high[0] - Eigen::Vector3f(-0.02f, 0.01f, -0.04f)).norm(), 1e-6f);
  EXPECT_LT((colors.high[1] - Eigen::Vector3f(0.01f, 0.02f, 0.03f)).norm(), 1e-6f);
  // COLMAP pixel 10.5 is pixel 10's centre; 10.0 is half-way to pixel 9.
  EXPECT_NEAR(colors.high[2].z(), 0.010f, 1e-6f);
  EXPECT_NEAR(colors.high[3].z(), 0.0095f, 1e-6f);
  for (float f : colors.equalization) EXPECT_NEAR(f, 1.f, 1e-6f);
}

TEST(ColorInit, ContrastEqualisationFollowsEquationTwo) {
  const std::vector<Camera> cams = cameras(3);
  const Eigen::Vector3f h(0.01f, -0.02f, 0.05f);
  // Low intensities l^j: 0.4, 0.2, 0.01.
  const std::vector<ViewBands> bands = {bands_of({0.f, 0.f, 0.4f}, h), bands_of({0.f, 0.f, 0.2f}, h),
                                        bands_of({0.f, 0.f, 0.01f}, h)};
  const VertexViews views = make_views({{{0, 0.9f, {4.f, 4.f}}, {1, 0.5f, {4.f, 4.f}}},    // best 0, l darker
                                        {{0, 0.5f, {4.f, 4.f}}, {1, 0.9f, {4.f, 4.f}}},    // best 1, l brighter
                                        {{1, 0.5f, {4.f, 4.f}}, {2, 0.9f, {4.f, 4.f}}},    // best 2: l* ~ 0
                                        {{1, 0.5f, {4.f, 4.f}}}});                         // one view: l = l*
  ColorBandOptions options;
  options.high_boost = 1.0;  // the equalisation alone
  const VertexColors colors = initialize_vertex_colors(views, cams, bands, options);
  const float l0 = (0.9f * 0.4f + 0.5f * 0.2f) / 1.4f, l1 = (0.5f * 0.4f + 0.9f * 0.2f) / 1.4f;
  const float expected[4] = {0.4f / l0, l1 / 0.2f, float(options.max_equalization), 1.f};
  for (int v = 0; v < 4; ++v) {
    EXPECT_GE(colors.equalization[v], 1.f);
    EXPECT_NEAR(colors.equalization[v], expected[v], 1e-5f) << v;
    // Only V is equalised.
    EXPECT_NEAR(colors.high[v].x(), h.x(), 1e-6f);
    EXPECT_NEAR(colors.high[v].y(), h.y(), 1e-6f);
    EXPECT_NEAR(colors.high[v].z(), expected[v] * h.z(), 1e-6f) << v;
  }
  // Without the clamp (up to 100) the third factor is the formula's.
  options.max_equalization = 100;
  const VertexColors loose = initialize_vertex_colors(views, cams, bands, options);
  const float l2 = (0.5f * 0.2f + 0.9f * 0.01f) / 1.4f;
  EXPECT_NEAR(loose.equalization[2], l2 / 0.01f, 1e-3f);
  // The boost scales all of h after the equalisation.
  options = {};
  options.high_boost = 2.5;
  const VertexColors boosted = initialize_vertex_colors(views, cams, bands, options);
  for (int v = 0; v < 4; ++v) {
    EXPECT_LT((boosted.high[v] - 2.5f * colors.high[v]).norm(), 1e-6f);
    EXPECT_EQ(boosted.low[v], colors.low[v]);
    EXPECT_EQ(boosted.equalization[v], colors.equalization[v]);
  }
}

TEST(ColorInit, HueStaysRedAcrossZero) {
  // Two reds either side of hue 0 (0.98 and 0.02): their average is red,
  // not the cyan (0.5) of a plain hue average.
  const std::vector<Camera> cams = cameras(2);
  const Eigen::Vector3f a = hsv_to_rgb({0.98f, 0.8f, 0.6f}), b = hsv_to_rgb({0.02f, 0.8f, 0.6f});
  const std::vector<ViewBands> bands = {split_view_bands(constant(32, 24, a)), split_view_bands(constant(32, 24, b))};
  const VertexViews views = make_views({{{0, 0.5f, {4.f, 4.f}}, {1, 0.5f, {4.f, 4.f}}}});
  const VertexColors colors = initialize_vertex_colors(views, cams, bands);
  const Eigen::Vector3f hsv = rgb_to_hsv(hsv_disc_to_rgb(colors.low[0]));
  EXPECT_LT(std::min(hsv.x(), 1.f - hsv.x()), 2e-3f);
  EXPECT_NEAR(hsv.z(), 0.6f, 1e-4f);
  EXPECT_GT(hsv.y(), 0.75f);  // the chord shortens the radius by cos(7.2 deg) only
}

TEST(ColorInit, RefusesBadInput) {
  const std::vector<Camera> cams = cameras(2);
  const std::vector<ViewBands> bands = {bands_of({0, 0, 0.5f}, {0, 0, 0}), bands_of({0, 0, 0.5f}, {0, 0, 0})};
  const VertexViews views = make_views({{{0, 0.5f, {4.f, 4.f}}, {1, 0.6f, {4.f, 4.f}}}});
  EXPECT_NO_THROW(initialize_vertex_colors(views, cams, bands));
  EXPECT_THROW(initialize_vertex_colors(views, cams, std::span<const ViewBands>(bands).first(1)), InvalidArgument);
  std::vector<ViewBands> wrong = bands;
  wrong[1].high = Image(16, 24, 3);
  EXPECT_THROW(initialize_vertex_colors(views, cams, wrong), InvalidArgument);
  wrong = bands;
  wrong[0].low = Image();
  EXPECT_THROW(initialize_vertex_colors(views, cams, wrong), InvalidArgument);
  wrong = bands;
  wrong[0].low = Image(32, 24, 1);
  EXPECT_THROW(initialize_vertex_colors(views, cams, wrong), InvalidArgument);
  VertexViews bad = views;
  bad.samples[1].view = 2;
  EXPECT_THROW(initialize_vertex_colors(bad, cams, bands), InvalidArgument);
  bad = views;
  bad.offsets.pop_back();
  EXPECT_THROW(initialize_vertex_colors(bad, cams, bands), InvalidArgument);
  bad = views;
  bad.best[0] = 5;
  EXPECT_THROW(initialize_vertex_colors(bad, cams, bands), InvalidArgument);
  bad = views;
  bad.samples[0].weight = std::nanf("");
  EXPECT_THROW(initialize_vertex_colors(bad, cams, bands), InvalidArgument);
  ColorBandOptions options;
  options.max_equalization = 0.5;
  EXPECT_THROW(initialize_vertex_colors(views, cams, bands, options), InvalidArgument);
  options = {};
  options.high_boost = -1;
  EXPECT_THROW(initialize_vertex_colors(views, cams, bands, options), InvalidArgument);
  options = {};
  options.dog_sigma_px = -1;
  EXPECT_THROW(split_view_bands(Image(4, 4, 3), options), InvalidArgument);
  EXPECT_THROW(split_view_bands(Image()), InvalidArgument);
  Image nan_image(4, 4, 3, 0.5f);
  nan_image.at(2, 1, 1) = std::nanf("");
  EXPECT_THROW(split_view_bands(nan_image), InvalidArgument);
  const Image small_mask(3, 4, 1);
  EXPECT_THROW(split_view_bands(Image(4, 4, 3), {}, &small_mask), InvalidArgument);
}

// Stages 1 and 2 end to end on a sphere of ~164K vertices and 8 views of
// 640x480 (the paper's 8 views: front, back, sides at two elevations), with
// the time printed. Constant-colour views: every seen vertex gets exactly
// that colour and no high band.
TEST(ColorInit, EndToEndTimingOn164KVertices) {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  TriMesh m = testing::make_icosphere(1.f, 7);
  m.compute_vertex_normals();
  std::vector<Camera> cams;
  for (int i = 0; i < 8; ++i) {
    const double a = i * M_PI / 2 + (i >= 4 ? M_PI / 4 : 0), elevation = i >= 4 ? 1.5 : -1.5;
    cams.push_back(Camera::look_at(Vec3d(4 * std::cos(a), elevation, 4 * std::sin(a)), Vec3d::Zero(),
                                   Vec3d(0, 1, 0), 40.0, 640, 480));
  }
  const Eigen::Vector3f rgb(0.45f, 0.3f, 0.15f);
  std::vector<Image> images(8, constant(640, 480, rgb));
  for (Image& image : images) {  // fine noise, to give the high band work
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-0.05f, 0.05f);
    for (float& x : image.data) x += u(rng);
  }
  auto t1 = Clock::now();
  const VertexViews views = compute_vertex_views(m, cams);
  auto t2 = Clock::now();
  std::vector<ViewBands> bands;
  for (const Image& image : images) bands.push_back(split_view_bands(image));
  auto t3 = Clock::now();
  const VertexColors colors = initialize_vertex_colors(views, cams, bands);
  auto t4 = Clock::now();
  const auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::cout << "[ timing ] " << m.num_vertices() << " vertices, 8 views 640x480: fixture " << ms(t0, t1)
            << " ms, compute_vertex_views " << ms(t1, t2) << " ms (" << views.samples.size() << " samples, "
            << views.num_unseen() << " unseen), split_view_bands x8 " << ms(t2, t3)
            << " ms, initialize_vertex_colors " << ms(t3, t4) << " ms\n";
  EXPECT_EQ(views.num_unseen(), 0u);  // 8 views all round
  const Eigen::Vector3f disc = rgb_to_hsv_disc(rgb);
  double max_low_error = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    max_low_error = std::max(max_low_error, double((colors.low[v] - disc).norm()));
    ASSERT_GE(colors.equalization[v], 1.f);
    ASSERT_TRUE(colors.high[v].allFinite());
  }
  // The noise (+-0.05) averages out in the low band (sigma 10 px: ~60
  // pixels' worth), and the disc is not linear in RGB: a loose bound.
  std::cout << "[ timing ] max |low - colour| " << max_low_error << "\n";
  EXPECT_LT(max_low_error, 0.03);
}

}  // namespace
}  // namespace hairfab
