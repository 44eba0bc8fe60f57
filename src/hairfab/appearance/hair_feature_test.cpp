#include "hairfab/appearance/hair_feature.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "hairfab/core/color_space.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/melanin.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// Flat colours in horizontal bands of the given heights, 80 pixels wide.
struct Bands {
  std::vector<Eigen::Vector3f> colors{
      {0.30f, 0.12f, 0.05f}, {0.05f, 0.03f, 0.02f}, {0.70f, 0.55f, 0.30f}, {0.15f, 0.15f, 0.16f}};
  std::vector<int> heights{30, 50, 20, 25};
  Image image;
  Image mask;

  Bands() {
    int h = 0;
    for (const int r : heights) h += r;
    image = Image(80, h, 3);
    mask = Image(80, h, 1, 1.f);
    int y = 0;
    for (std::size_t c = 0; c < colors.size(); ++c)
      for (int r = 0; r < heights[c]; ++r, ++y)
        for (int x = 0; x < 80; ++x)
          for (int k = 0; k < 3; ++k) image.at(x, y, k) = colors[c][k];
  }
  // Sec. 4.1's weights: count * L*, normalised.
  std::vector<double> expected_weights() const {
    std::vector<double> w;
    double sum = 0;
    for (std::size_t c = 0; c < colors.size(); ++c) {
      w.push_back(80.0 * heights[c] * linear_rgb_to_lab(colors[c]).x());
      sum += w.back();
    }
    for (double& x : w) x /= sum;
    return w;
  }
};

// Index of the band colour nearest to a Lab colour.
std::size_t nearest_band(const Bands& bands, const Eigen::Vector3f& lab) {
  std::size_t best = 0;
  for (std::size_t c = 1; c < bands.colors.size(); ++c)
    if ((linear_rgb_to_lab(bands.colors[c]) - lab).norm() <
        (linear_rgb_to_lab(bands.colors[best]) - lab).norm())
      best = c;
  return best;
}

void expect_well_formed(const ColorSignature& s) {
  ASSERT_EQ(s.colors.size(), s.weights.size());
  ASSERT_GT(s.size(), 0u);
  double sum = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(s.colors[i].allFinite()) << i;
    EXPECT_GT(s.weights[i], 0.f) << i;
    sum += s.weights[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-5);
  EXPECT_NO_THROW(validate_signature(s, "feature"));
}

bool same_bytes(const ColorSignature& a, const ColorSignature& b) {
  return a.size() == b.size() &&
         std::memcmp(a.colors.data(), b.colors.data(), a.size() * sizeof(Eigen::Vector3f)) == 0 &&
         std::memcmp(a.weights.data(), b.weights.data(), a.size() * sizeof(float)) == 0;
}

// Four flat colours and 50 clusters asked: k-means++ finds only four seeds
// (every pixel then lies on one), so the feature has exactly the four Lab
// colours with sec. 4.1's weights count * L* / N.
TEST(HairColorSignature, FlatColoursAreRecoveredWithLuminanceWeights) {
  const Bands bands;
  const ColorSignature s = hair_color_signature(bands.image, bands.mask);
  expect_well_formed(s);
  ASSERT_EQ(s.size(), bands.colors.size());
  const std::vector<double> want = bands.expected_weights();
  std::vector<int> seen(bands.colors.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t c = nearest_band(bands, s.colors[i]);
    ++seen[c];
    const Eigen::Vector3f lab = linear_rgb_to_lab(bands.colors[c]);
    EXPECT_LT((s.colors[i] - lab).norm(), 1e-4f) << i;
    EXPECT_NEAR(s.weights[i], want[c], 1e-6) << i;
  }
  for (const int n : seen) EXPECT_EQ(n, 1);
}

// The same bands with noise: the 50 clusters split each band, but every
// centre is a mean of its band's pixels, so it lies within the band's
// spread in Lab, and each band's total weight is its count * L* share.
TEST(HairColorSignature, NoisyBandsKeepTheirWeightShares) {
  Bands bands;
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.f, 0.004f);
  for (float& v : bands.image.data) v = std::max(0.f, v + noise(rng));
  std::vector<float> spread(bands.colors.size(), 0.f);  // farthest pixel from the band colour
  for (int y = 0; y < bands.image.height; ++y)
    for (int x = 0; x < bands.image.width; ++x) {
      const Eigen::Vector3f lab = linear_rgb_to_lab(
          {bands.image.at(x, y, 0), bands.image.at(x, y, 1), bands.image.at(x, y, 2)});
      const std::size_t c = nearest_band(bands, lab);
      spread[c] = std::max(spread[c], (lab - linear_rgb_to_lab(bands.colors[c])).norm());
    }
  const ColorSignature s = hair_color_signature(bands.image, bands.mask);
  expect_well_formed(s);
  EXPECT_GT(s.size(), bands.colors.size());
  EXPECT_LE(s.size(), 50u);
  const std::vector<double> want = bands.expected_weights();
  std::vector<double> share(bands.colors.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::size_t c = nearest_band(bands, s.colors[i]);
    EXPECT_LE((s.colors[i] - linear_rgb_to_lab(bands.colors[c])).norm(), spread[c] + 1e-3f) << i;
    share[c] += s.weights[i];
  }
  for (std::size_t c = 0; c < share.size(); ++c) EXPECT_NEAR(share[c], want[c], 0.01) << c;
}

// Fewer distinct colours than clusters, in a pattern that sends every
// seed's neighbourhood through Lloyd: no empty, NaN or zero-weight cluster.
TEST(HairColorSignature, FewDistinctColoursGiveNoEmptyClusters) {
  Image image(64, 64, 3), mask(64, 64, 1, 1.f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const int c = (x * 7 + y * 3) % 5;  // 5 grey levels, interleaved
      for (int k = 0; k < 3; ++k) image.at(x, y, k) = 0.1f + 0.15f * c;
    }
  for (const int clusters : {1, 3, 5, 6, 50}) {
    HairFeatureOptions o;
    o.clusters = clusters;
    const ColorSignature s = hair_color_signature(image, mask, o);
    expect_well_formed(s);
    EXPECT_EQ(s.size(), std::size_t(std::min(clusters, 5))) << clusters;
  }
  // A black band has L* = 0 and so no weight: its cluster is dropped.
  Image dark = image;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      for (int k = 0; k < 3; ++k) dark.at(x, y, k) = 0.f;
  const ColorSignature s = hair_color_signature(dark, mask);
  expect_well_formed(s);
  for (const Eigen::Vector3f& c : s.colors) EXPECT_GT(c.x(), 0.f);
}

Image noisy_image(int w, int h, std::uint32_t seed) {
  Image image(w, h, 3);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float t = u(rng);  // a brown ramp with chroma noise
      image.at(x, y, 0) = 0.05f + 0.5f * t * t;
      image.at(x, y, 1) = (0.03f + 0.3f * t * t) * (0.9f + 0.2f * u(rng));
      image.at(x, y, 2) = (0.02f + 0.15f * t * t) * (0.9f + 0.2f * u(rng));
    }
  return image;
}

TEST(HairColorSignature, SameSeedSameBytesWhateverTheThreads) {
  const Image image = noisy_image(160, 120, 11);
  const Image mask(160, 120, 1, 1.f);
  const ColorSignature a = hair_color_signature(image, mask);
  expect_well_formed(a);
  EXPECT_EQ(a.size(), 50u);
  EXPECT_TRUE(same_bytes(a, hair_color_signature(image, mask)));
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_TRUE(same_bytes(a, hair_color_signature(image, mask)));
  }
  HairFeatureOptions other;
  other.seed = 2;
  EXPECT_FALSE(same_bytes(a, hair_color_signature(image, mask, other)));
}

// Pixels outside the mask, even NaN ones, do not change the feature; an
// image saturated above 1 reads as 1.
TEST(HairColorSignature, MaskIsHonouredAndValuesClamped) {
  Image image = noisy_image(120, 90, 4);
  Image mask(120, 90, 1, 0.f);
  for (int y = 10; y < 80; ++y)
    for (int x = 20; x < 70; ++x) mask.at(x, y) = 1.f;
  const ColorSignature s = hair_color_signature(image, mask);
  Image changed = image;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x)
      if (mask.at(x, y) == 0.f)
        for (int k = 0; k < 3; ++k)
          changed.at(x, y, k) = x % 2 ? std::numeric_limits<float>::quiet_NaN() : 0.9f;
  EXPECT_TRUE(same_bytes(s, hair_color_signature(changed, mask)));
  // Only the masked colours: a masked red square in a green image.
  Image two(60, 60, 3), square(60, 60, 1, 0.f);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) {
      const bool in = x < 40 && y < 40;
      two.at(x, y, 0) = in ? 0.6f : 0.02f;
      two.at(x, y, 1) = in ? 0.05f : 0.5f;
      two.at(x, y, 2) = 0.03f;
      square.at(x, y) = in ? 1.f : 0.f;
    }
  const ColorSignature red = hair_color_signature(two, square);
  ASSERT_EQ(red.size(), 1u);
  EXPECT_LT((red.colors[0] - linear_rgb_to_lab({0.6f, 0.05f, 0.03f})).norm(), 1e-4f);

  Image bright(40, 40, 3, 2.5f), white(40, 40, 3, 1.f);
  const Image full(40, 40, 1, 1.f);
  EXPECT_TRUE(same_bytes(hair_color_signature(bright, full), hair_color_signature(white, full)));
}

TEST(HairColorSignature, BadInputIsRefused) {
  const Image image = noisy_image(64, 48, 1);
  const Image mask(64, 48, 1, 1.f);
  EXPECT_THROW(hair_color_signature(image, Image(64, 47, 1, 1.f)), InvalidArgument);
  EXPECT_THROW(hair_color_signature(image, Image(64, 48, 3, 1.f)), InvalidArgument);
  EXPECT_THROW(hair_color_signature(Image(64, 48, 4, 0.5f), mask), InvalidArgument);
  EXPECT_THROW(hair_color_signature(Image(), Image()), InvalidArgument);
  Image nan = image;
  nan.at(10, 20, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(hair_color_signature(nan, mask), InvalidData);
  Image inf = image;
  inf.at(3, 4, 0) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(hair_color_signature(inf, mask), InvalidData);
  Image nan_mask = mask;
  nan_mask.at(0, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(hair_color_signature(image, nan_mask), InvalidData);
  // A mask of a few pixels: too few for the feature.
  Image few(64, 48, 1, 0.f);
  for (int x = 0; x < 30; ++x) few.at(x, 5) = 1.f;
  try {
    hair_color_signature(image, few);
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "mask");
  }
  HairFeatureOptions lenient;
  lenient.min_pixels = 30;
  expect_well_formed(hair_color_signature(image, few, lenient));
  EXPECT_THROW(hair_color_signature(image, Image(64, 48, 1, 0.f), lenient), InvalidArgument);
  // All black: L* = 0 everywhere, no weight to normalise.
  EXPECT_THROW(hair_color_signature(Image(64, 48, 3, 0.f), mask), InvalidData);
  for (const auto& bad :
       {HairFeatureOptions{.clusters = 0}, HairFeatureOptions{.subsample = 0},
        HairFeatureOptions{.max_iterations = 0}, HairFeatureOptions{.min_pixels = 0}})
    EXPECT_THROW(hair_color_signature(image, mask, bad), InvalidArgument);
}

// Sec. 4.2's mask on a synthetic render: hair (brown) rectangles on the
// blue background with a blended (bluish) rim, and a one-pixel strand. The
// mask is the non-blue region eroded by one pixel.
TEST(BlueBackgroundMask, ExcludesBlueAndErodes) {
  const int w = 40, h = 30;
  Image rgb(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rgb.at(x, y, 2) = 1.f;  // the background
  const auto paint = [&](int x, int y, Eigen::Vector3f c) {
    for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = c[k];
  };
  for (int y = 5; y < 20; ++y)
    for (int x = 8; x < 30; ++x) paint(x, y, {0.3f, 0.15f, 0.1f});
  for (int x = 8; x < 30; ++x) paint(x, 20, {0.2f, 0.1f, 0.6f});  // blended: b > g, b > r
  for (int y = 0; y < h; ++y) paint(35, y, {0.3f, 0.2f, 0.1f});   // a thin strand
  paint(2, 2, {0.5f, 0.5f, 0.5f});                                // b == g == r: kept, then eroded
  const Image mask = blue_background_mask(rgb);
  ASSERT_EQ(mask.channels, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool want = x >= 9 && x <= 28 && y >= 6 && y <= 18;
      EXPECT_EQ(mask.at(x, y), want ? 1.f : 0.f) << x << ", " << y;
    }
}

// The rule and erosion agree with OpenCV (cv::erode, 3x3, its default
// border that never erodes) on random images.
TEST(BlueBackgroundMask, AgreesWithOpenCvErode) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Image rgb(37, 23, 3);
  for (float& v : rgb.data) v = u(rng);
  for (int t = 0; t < 200; ++t) rgb.at(int(u(rng) * 37), int(u(rng) * 23), 2) = 0.f;  // hair blobs
  cv::Mat keep(23, 37, CV_8U);
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) {
      const float r = rgb.at(x, y, 0), g = rgb.at(x, y, 1), b = rgb.at(x, y, 2);
      keep.at<std::uint8_t>(y, x) = (b > g && b > r) ? 0 : 1;
    }
  cv::Mat eroded;
  cv::erode(keep, eroded, cv::Mat::ones(3, 3, CV_8U));
  const Image mask = blue_background_mask(rgb);
  int kept = 0;
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) {
      EXPECT_EQ(mask.at(x, y), float(eroded.at<std::uint8_t>(y, x))) << x << ", " << y;
      kept += eroded.at<std::uint8_t>(y, x);
    }
  EXPECT_GT(kept, 0);
  EXPECT_THROW(blue_background_mask(Image(4, 4, 1)), InvalidArgument);
}

// End to end on the renderer: the same hair rendered light and dark on the
// blue background; through the mask, the dark render's feature has the
// lower weighted lightness, and neither holds the background's blue.
TEST(HairColorSignature, RenderedHairOnBlue) {
  const float radius = 0.01f;
  const HairScene scene(testing::wavy_hair_block(40, 4, radius), nullptr,
                        HairSceneOptions{.radius = radius});
  const Camera camera = Camera::look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 30.0, 96, 72);
  const auto feature = [&](float eumelanin) {
    HairRenderOptions o;
    o.marschner.sigma_a = bonneel_absorption(eumelanin, 0.f);
    const Image color = render_hair(scene, camera, o).color;
    return hair_color_signature(color, blue_background_mask(color));
  };
  const ColorSignature light = feature(0.3f), dark = feature(3.f);
  expect_well_formed(light);
  expect_well_formed(dark);
  const auto mean_lightness = [](const ColorSignature& s) {
    double l = 0;
    for (std::size_t i = 0; i < s.size(); ++i) l += s.weights[i] * s.colors[i].x();
    return l;
  };
  EXPECT_LT(mean_lightness(dark), mean_lightness(light) - 5);
  const Eigen::Vector3f blue = linear_rgb_to_lab({0, 0, 1});
  for (const ColorSignature* s : {&light, &dark})
    for (const Eigen::Vector3f& c : s->colors) EXPECT_GT((c - blue).norm(), 40.f);
}

TEST(ValidateSignature, RefusesBrokenSignatures) {
  const ColorSignature good{{{50, 10, 20}, {30, 5, 5}}, {0.25f, 0.75f}};
  EXPECT_NO_THROW(validate_signature(good, "db"));
  ColorSignature s = good;
  s.weights.pop_back();
  EXPECT_THROW(validate_signature(s, "db"), InvalidData);
  EXPECT_THROW(validate_signature(ColorSignature{}, "db"), InvalidData);
  s = good;
  s.colors[1].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(validate_signature(s, "db"), InvalidData);
  s = good;
  s.weights = {-0.25f, 1.25f};
  EXPECT_THROW(validate_signature(s, "db"), InvalidData);
  s = good;
  s.weights = {0.25f, 0.5f};
  try {
    validate_signature(s, "db.bin sample 7");
    FAIL() << "no throw";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("db.bin sample 7"), std::string::npos) << e.what();
  }
  s = good;
  s.weights = {0.f, 1.f};  // zero weights are allowed
  EXPECT_NO_THROW(validate_signature(s, "db"));
  s.colors.assign(300, Eigen::Vector3f(50, 0, 0));
  s.weights.assign(300, 1.f / 300);
  EXPECT_THROW(validate_signature(s, "db"), InvalidData);
}

}  // namespace
}  // namespace hairfab
