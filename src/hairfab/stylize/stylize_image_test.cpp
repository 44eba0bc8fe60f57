// The 2D filter's building blocks (LIC, shock) and the whole filter.
#include "hairfab/stylize/stylize_image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hairfab/core/color_space.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kPi = 3.14159265358979f;

// Horizontal stripes (the "hair" runs along x), period 16 px, plus noise.
Image noisy_stripes(int w, int h, float noise, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, noise);
  Image image(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) image.at(x, y) = 0.5f + 0.3f * std::sin(2 * kPi * y / 16.f) + n(rng);
  return image;
}

double rms_against_clean(const Image& image) {
  double sum = 0;
  int n = 0;
  for (int y = 8; y < image.height - 8; ++y)
    for (int x = 8; x < image.width - 8; ++x, ++n) {
      const double d = image.at(x, y, 0) - (0.5 + 0.3 * std::sin(2 * kPi * y / 16.0));
      sum += d * d;
    }
  return std::sqrt(sum / n);
}

TEST(LineIntegralConvolution, SmoothsAlongTheStrandsNotAcross) {
  const Image clean = noisy_stripes(96, 96, 0.f), noisy = noisy_stripes(96, 96, 0.1f);
  // The guide's orientation: the clean stripes' (as a converged iteration).
  const Image tensor = structure_tensor(clean);
  const Image smoothed = line_integral_convolution(noisy, tensor);
  // Noise averaged away along x (~ 1 / sqrt(effective samples)), stripes kept.
  EXPECT_LT(rms_against_clean(smoothed), 0.35 * rms_against_clean(noisy));
  // The same blur across the stripes would wash them out: compare with an
  // isotropic 2D filter of the same sigma, which keeps far less contrast.
  float lo = 1, hi = 0;
  for (int y = 20; y < 76; ++y) lo = std::min(lo, smoothed.at(48, y)), hi = std::max(hi, smoothed.at(48, y));
  EXPECT_GT(hi - lo, 0.5f);  // clean contrast 0.6
}

TEST(LineIntegralConvolution, AnisotropyAdaptationShortensTheKernelOnIsotropicPatches) {
  // Pure noise: anisotropy ~0, so sigma~ = sigma_t / 4 and less smoothing
  // than with the adaptation off.
  const Image noise = noisy_stripes(64, 64, 0.2f, 3);
  Image flat = noise;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) flat.at(x, y) = noise.at(x, y) - (0.5f + 0.3f * std::sin(2 * kPi * y / 16.f));
  const Image tensor = structure_tensor(flat);
  auto variance = [](const Image& im) {
    double s = 0, s2 = 0;
    for (float v : im.data) s += v, s2 += double(v) * v;
    const double m = s / im.data.size();
    return s2 / im.data.size() - m * m;
  };
  const double adapted = variance(line_integral_convolution(flat, tensor));
  const double fixed = variance(line_integral_convolution(flat, tensor, {.adapt_to_anisotropy = false}));
  EXPECT_GT(adapted, 1.5 * fixed);
}

TEST(LineIntegralConvolution, MaskKeepsBackgroundOut) {
  Image image = noisy_stripes(64, 64, 0.05f);
  Image mask(64, 64, 1, 0.f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 40; ++x) mask.at(x, y) = 1.f;
  for (int y = 0; y < 64; ++y)
    for (int x = 40; x < 64; ++x) image.at(x, y) = 10.f;  // background
  const Image out = line_integral_convolution(image, structure_tensor(noisy_stripes(64, 64, 0.f)), {}, &mask);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (x < 40)
        ASSERT_LT(out.at(x, y), 1.5f) << x << "," << y;
      else
        ASSERT_EQ(out.at(x, y), 10.f);
    }
}

TEST(ShockFilter, SharpensAnEdgeAcrossTheGradientWithoutNewValues) {
  // A soft vertical edge (gradient along x).
  Image edge(64, 32, 1);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) edge.at(x, y) = 1.f / (1.f + std::exp(-(x - 32.f) / 3.f));
  auto transition = [](const Image& im) {
    int n = 0;
    for (int x = 0; x < im.width; ++x) n += im.at(x, 16) > 0.1f && im.at(x, 16) < 0.9f;
    return n;
  };
  const Image sharp = shock_filter(edge, 0, structure_tensor(edge));
  EXPECT_LT(transition(sharp), 0.6 * transition(edge));  // measured: 13 -> 7 pixels
  float lo = 1, hi = 0;
  for (float v : sharp.data) lo = std::min(lo, v), hi = std::max(hi, v);
  float in_lo = 1, in_hi = 0;
  for (float v : edge.data) in_lo = std::min(in_lo, v), in_hi = std::max(in_hi, v);
  EXPECT_GE(lo, in_lo);
  EXPECT_LE(hi, in_hi);
  // r = 0 is the identity.
  EXPECT_EQ(shock_filter(edge, 0, structure_tensor(edge), {.radius = 0}).data, edge.data);
}

// Mean over the rows (along the hair) of the standard deviation within a row.
double along_row_noise(const Image& image) {
  double total = 0;
  for (int y = 8; y < image.height - 8; ++y) {
    double s = 0, s2 = 0;
    int n = 0;
    for (int x = 8; x < image.width - 8; ++x, ++n) s += image.at(x, y), s2 += double(image.at(x, y)) * image.at(x, y);
    total += std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  }
  return total / (image.height - 16);
}

TEST(StylizeImage, RemovesNoiseAlongTheHairAndKeepsTheLocks) {
  const Image noisy = noisy_stripes(96, 96, 0.1f, 7);
  Report report;
  const Image out = stylize_image(noisy, {}, nullptr, &report);
  ASSERT_EQ(out.channels, 3);
  // Gray in, gray out: every channel carries V.
  EXPECT_NEAR(out.at(40, 40, 0), out.at(40, 40, 2), 1e-5f);
  Image v(96, 96, 1);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) v.at(x, y) = out.at(x, y, 0);
  EXPECT_LT(along_row_noise(v), 0.5 * along_row_noise(noisy));  // measured: 0.39
  // The locks (stripes) keep their contrast; the shock filter squares them.
  float lo = 1, hi = 0;
  for (int y = 20; y < 76; ++y) lo = std::min(lo, v.at(48, y)), hi = std::max(hi, v.at(48, y));
  EXPECT_GT(hi - lo, 0.5f);  // clean: 0.6
  // Stages: tensor, lic, shock per iteration, then the antialiasing pass.
  EXPECT_EQ(report.stages.size(), 3u * 3u + 1u);
}

TEST(StylizeImage, HueIsFilteredAsAnAngle) {
  // Red hair whose hue alternates across 0 (0.98 and 0.02): stays red.
  Image red(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const Eigen::Vector3f rgb = hsv_to_rgb({(x + y) % 2 ? 0.98f : 0.02f, 0.8f, 0.6f});
      for (int c = 0; c < 3; ++c) red.at(x, y, c) = rgb[c];
    }
  const Image out = stylize_image(red);
  for (int y = 4; y < 28; ++y)
    for (int x = 4; x < 28; ++x) {
      const Eigen::Vector3f hsv = rgb_to_hsv({out.at(x, y, 0), out.at(x, y, 1), out.at(x, y, 2)});
      ASSERT_LT(std::min(hsv.x(), 1.f - hsv.x()), 0.03f) << x << "," << y;
    }
}

TEST(ColorSpace, HsvRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3f rgb(u(rng), u(rng), u(rng));
    EXPECT_LT((hsv_to_rgb(rgb_to_hsv(rgb)) - rgb).cwiseAbs().maxCoeff(), 1e-5f);
  }
  EXPECT_NEAR(rgb_to_hsv({0, 1, 0}).x(), 1.f / 3, 1e-6f);
  EXPECT_NEAR(rgb_to_hsv({0, 0, 1}).x(), 2.f / 3, 1e-6f);
  EXPECT_EQ(rgb_to_hsv({0.5f, 0.5f, 0.5f}).y(), 0.f);
}

TEST(StylizeImage, BadInputIsRefused) {
  EXPECT_THROW(stylize_image(Image{}), InvalidArgument);
  const Image image(8, 8, 3, 0.5f), wrong_mask(4, 8, 1, 1.f);
  EXPECT_THROW(stylize_image(image, {}, &wrong_mask), InvalidArgument);
  StylizeImageOptions o;
  o.iterations = 0;
  EXPECT_THROW(stylize_image(image, o), InvalidArgument);
  o = {};
  o.lic.sigma_t = -1;
  EXPECT_THROW(stylize_image(image, o), InvalidArgument);
  EXPECT_THROW(shock_filter(image, 3, structure_tensor(image)), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
