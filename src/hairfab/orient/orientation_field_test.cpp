#include "hairfab/orient/orientation_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include "hairfab/io/capture_folder.h"
#include "hairfab/io/image_io.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180;

// A sinusoidal grating whose stripes run at screen angle `angle`
// (counter-clockwise from +x, y pointing down in the pixels): the intensity
// varies along the normal (sin a, cos a) of the strand direction
// (cos a, -sin a).
Image grating(float angle, int w = 96, int h = 80, float period = 7.f, int channels = 1) {
  Image image(w, h, channels);
  const float nx = std::sin(angle), ny = std::cos(angle);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c)
        image.at(x, y, c) = 0.5f + 0.4f * std::sin(2 * kPi * (nx * x + ny * y) / period + 0.3f);
  return image;
}

float angle_error(float a, float b) {
  float d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

float median(std::vector<float> v) {
  if (v.empty()) return std::numeric_limits<float>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Median angle error (radians) and median confidence over the pixels at
// least `margin` from the border.
std::pair<float, float> grating_stats(const Image& field, float truth, int margin = 12) {
  std::vector<float> errors, confidences;
  for (int y = margin; y < field.height - margin; ++y)
    for (int x = margin; x < field.width - margin; ++x) {
      errors.push_back(angle_error(field.at(x, y, 0), truth));
      confidences.push_back(field.at(x, y, 1));
    }
  return {median(errors), median(confidences)};
}

TEST(OrientationField, RecoversGratingAnglesToASubDegree) {
  for (const float degrees : {0.f, 0.4f, 1.f, 17.f, 37.3f, 45.f, 89.6f, 90.f, 120.f, 163.f, 179.3f, 179.8f}) {
    const Image field = orientation_field(grating(degrees * kDeg), nullptr);
    ASSERT_EQ(field.width, 96);
    ASSERT_EQ(field.height, 80);
    ASSERT_EQ(field.channels, 3);
    const auto [error, confidence] = grating_stats(field, degrees * kDeg);
    EXPECT_LT(error / kDeg, 1.0) << degrees << " deg";
    EXPECT_GT(confidence, 0.8f) << degrees << " deg";
    for (std::size_t p = 0; p < field.data.size(); p += 3) {
      ASSERT_GE(field.data[p], 0.f);
      ASSERT_LT(field.data[p], kPi);
      ASSERT_GE(field.data[p + 1], 0.f);
      ASSERT_LE(field.data[p + 1], 1.f);
      ASSERT_EQ(field.data[p + 2], 1.f);
    }
  }
}

TEST(OrientationField, SubBinRefinementBeatsTheBinWidth) {
  // 36 bins of 5 degrees: the parabola must place 37.3 and 12.9 degrees far
  // closer than the nearest bin (2.3 and 2.1 degrees off).
  OrientationFieldOptions options;
  options.orientations = 36;
  for (const float degrees : {37.3f, 12.9f}) {
    const auto [error, confidence] = grating_stats(orientation_field(grating(degrees * kDeg), nullptr, options),
                                                   degrees * kDeg);
    EXPECT_LT(error / kDeg, 1.0) << degrees;
  }
}

TEST(OrientationField, OnScreenConvention) {
  // Vertical stripes (intensity varies with x only): pi/2.
  Image vertical(64, 64, 1), diagonal(64, 64, 1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      vertical.at(x, y) = 0.5f + 0.4f * std::cos(2 * kPi * x / 7.f);
      // Constant along (1, -1) in pixels: lower left to upper right on screen.
      diagonal.at(x, y) = 0.5f + 0.4f * std::cos(2 * kPi * (x + y) / 9.f);
    }
  EXPECT_LT(grating_stats(orientation_field(vertical, nullptr), kPi / 2).first / kDeg, 0.5);
  EXPECT_LT(grating_stats(orientation_field(diagonal, nullptr), kPi / 4).first / kDeg, 0.5);
}

TEST(OrientationField, RotatingTheStripesShiftsTheAngle) {
  for (const float base : {10.f, 70.f, 150.f})
    for (const float turn : {25.f, 61.5f}) {
      const float a = base * kDeg, b = (base + turn) * kDeg;
      const Image fa = orientation_field(grating(a, 64, 64), nullptr), fb = orientation_field(grating(b, 64, 64), nullptr);
      std::vector<float> shift;
      for (int y = 12; y < 52; ++y)
        for (int x = 12; x < 52; ++x) {
          float d = fb.at(x, y, 0) - fa.at(x, y, 0);
          d = std::fmod(d + 2 * kPi, kPi);  // the shift mod pi
          shift.push_back(d);
        }
      EXPECT_NEAR(median(shift) / kDeg, std::fmod(turn, 180.f), 1.0) << base << " + " << turn;
    }
}

TEST(OrientationField, ColourUsesLuminance) {
  const Image grey = orientation_luminance(grating(0.7f, 40, 40, 7.f, 3));
  ASSERT_EQ(grey.channels, 1);
  EXPECT_NEAR(grey.at(5, 7), grating(0.7f, 40, 40, 7.f, 1).at(5, 7), 1e-5);
  const auto [error, confidence] = grating_stats(orientation_field(grating(0.7f, 64, 64, 7.f, 3), nullptr), 0.7f);
  EXPECT_LT(error / kDeg, 1.0);
}

TEST(OrientationField, FlatAndNoiseHaveLowConfidence) {
  const Image flat = orientation_field(Image(50, 40, 3, 0.25f), nullptr);
  for (std::size_t p = 0; p < flat.data.size(); p += 3) {
    ASSERT_EQ(flat.data[p + 1], 0.f);
    ASSERT_TRUE(std::isfinite(flat.data[p]));
    ASSERT_EQ(flat.data[p + 2], 1.f);
  }
  // Nearly flat: a pattern of a few parts in 1e6 is at the float DFT's round-off.
  Image faint(50, 40, 1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) faint.at(x, y) = 0.5f + 1e-6f * float((x * 7 + y * 3) % 5);
  const Image ff = orientation_field(faint, nullptr);
  for (std::size_t p = 0; p < ff.data.size(); p += 3) ASSERT_LT(ff.data[p + 1], 1e-6f);
  // White noise: each pixel has some random local orientation, but a much
  // less clean one than a grating's (~1 at the DoG's peak period).
  Image noise(96, 96, 1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (float& v : noise.data) v = u(rng);
  const float confidence = grating_stats(orientation_field(noise, nullptr), 0.f).second;
  EXPECT_LT(confidence, 0.65f);
  EXPECT_GT(grating_stats(orientation_field(grating(0.9f, 96, 96, 6.5f), nullptr), 0.9f).second, 0.95f);
}

TEST(OrientationField, MaskIsRespected) {
  const Image image = grating(0.4f, 64, 48);
  Image mask(64, 48, 1);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) mask.at(x, y) = x > 20 && y < 30 ? 1.f : 0.f;
  const Image field = orientation_field(image, &mask);
  const Image unmasked = orientation_field(image, nullptr);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      if (mask.at(x, y) > 0.5f) {
        EXPECT_EQ(field.at(x, y, 2), 1.f);
        // The filters see the whole image: inside, the same as without a mask.
        EXPECT_EQ(field.at(x, y, 0), unmasked.at(x, y, 0));
        EXPECT_EQ(field.at(x, y, 1), unmasked.at(x, y, 1));
      } else {
        EXPECT_EQ(field.at(x, y, 0), 0.f);
        EXPECT_EQ(field.at(x, y, 1), 0.f);
        EXPECT_EQ(field.at(x, y, 2), 0.f);
      }
    }
  // Weighted O = exp(2 i Theta): zero outside, unit length where confidence is 1.
  const Image o = orientation_complex(field);
  ASSERT_EQ(o.channels, 2);
  EXPECT_EQ(o.at(3, 40, 0), 0.f);
  const float c = field.at(40, 15, 1), t = field.at(40, 15, 0);
  EXPECT_NEAR(o.at(40, 15, 0), c * std::cos(2 * t), 1e-6);
  EXPECT_NEAR(o.at(40, 15, 1), c * std::sin(2 * t), 1e-6);
  EXPECT_THROW(orientation_complex(Image(4, 4, 1)), InvalidArgument);
}

TEST(OrientationField, PyramidSizesAndLevels) {
  const Image image = grating(1.1f, 101, 67, 5.f);
  Image mask(101, 67, 1, 0.f);
  for (int y = 0; y < 67; ++y)
    for (int x = 0; x < 50; ++x) mask.at(x, y) = 1.f;
  const std::vector<Image> levels = orientation_pyramid(image, &mask);
  ASSERT_EQ(levels.size(), 3u);
  const int widths[] = {101, 51, 26}, heights[] = {67, 34, 17};
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(levels[l].width, widths[l]);
    EXPECT_EQ(levels[l].height, heights[l]);
    EXPECT_EQ(levels[l].channels, 3);
    // The mask shrinks too: the right part stays out.
    EXPECT_EQ(levels[l].at(levels[l].width - 1, 3, 2), 0.f);
    EXPECT_EQ(levels[l].at(2, 3, 2), 1.f);
  }
  EXPECT_TRUE(levels[0].at(10, 30, 0) == orientation_field(image, &mask).at(10, 30, 0));
  // Level 1 of a period-10 grating is a period-5 one at the same angle.
  const Image coarse = orientation_pyramid(grating(1.1f, 128, 128, 10.f), nullptr)[1];
  EXPECT_LT(grating_stats(coarse, 1.1f, 10).first / kDeg, 1.0);
}

TEST(OrientationField, RejectsBadInput) {
  const Image image = grating(0.3f, 32, 32);
  EXPECT_THROW(orientation_field(Image(), nullptr), InvalidArgument);
  EXPECT_THROW(orientation_luminance(Image()), InvalidArgument);
  Image nan = image;
  nan.at(5, 9) = std::numeric_limits<float>::quiet_NaN();
  try {
    orientation_field(nan, nullptr);
    ADD_FAILURE() << "NaN accepted";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("(5, 9)"), std::string::npos) << e.what();
  }
  Image inf = image;
  inf.at(1, 2) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(orientation_pyramid(inf, nullptr), InvalidData);
  const Image small_mask(31, 32, 1, 1.f);
  EXPECT_THROW(orientation_field(image, &small_mask), InvalidArgument);
  EXPECT_THROW(orientation_pyramid(image, &small_mask), InvalidArgument);
  for (const int n : {1, 0, -3, 3601}) {
    OrientationFieldOptions o;
    o.orientations = n;
    EXPECT_THROW(orientation_field(image, nullptr, o), InvalidArgument) << n;
  }
  OrientationFieldOptions o;
  o.levels = 0;
  EXPECT_THROW(orientation_pyramid(image, nullptr, o), InvalidArgument);
  o.levels = 3;  // 32 -> 16 -> 8: fine
  EXPECT_EQ(orientation_pyramid(image, nullptr, o).size(), 3u);
  o.levels = 4;  // top 4 px
  EXPECT_THROW(orientation_pyramid(image, nullptr, o), InvalidArgument);
  o.levels = 1;
  EXPECT_THROW(orientation_pyramid(Image(5, 20, 1, 0.f), nullptr, o), InvalidArgument);
  OrientationFieldOptions s;
  s.sigma_across_px = 0;
  EXPECT_THROW(orientation_field(image, nullptr, s), InvalidArgument);
  s = {};
  s.dog_ratio = 1;
  EXPECT_THROW(orientation_field(image, nullptr, s), InvalidArgument);
  s = {};
  s.sigma_along_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(orientation_field(image, nullptr, s), InvalidArgument);
}

// A capture folder of `hairfab capture` (images/, masks/, orientation/
// ground truth) named by HAIRFAB_TEST_CAPTURE: the field of each photo
// against the traced tangents where both are confident.
TEST(OrientationField, MatchesASyntheticCapture) {
  const char* dir = std::getenv("HAIRFAB_TEST_CAPTURE");
  if (!dir || !*dir)
    GTEST_SKIP() << "set HAIRFAB_TEST_CAPTURE to a `hairfab capture` folder (with orientation/ ground truth) to run";
  const io::CaptureFolder capture = io::read_capture_folder(dir);
  ASSERT_FALSE(capture.images.empty());
  std::vector<float> errors;
  const std::size_t views = std::min<std::size_t>(capture.images.size(), 4);
  for (std::size_t i = 0; i < views; ++i) {
    const std::filesystem::path truth_path = std::filesystem::path(dir) / "orientation" /
        std::filesystem::path(capture.scene.views[i].image_name).stem().concat(".exr");
    const Image truth = io::read_image(truth_path);
    const Image* mask = capture.masks.empty() || capture.masks[i].empty() ? nullptr : &capture.masks[i];
    const Image field = orientation_field(capture.images[i], mask);
    ASSERT_EQ(truth.width, field.width);
    ASSERT_EQ(truth.height, field.height);
    for (int y = 0; y < field.height; ++y)
      for (int x = 0; x < field.width; ++x)
        if (truth.at(x, y, 2) > 0.5f && truth.at(x, y, 1) > 0.5f && field.at(x, y, 2) > 0.5f &&
            field.at(x, y, 1) > 0.5f)
          errors.push_back(angle_error(field.at(x, y, 0), truth.at(x, y, 0)));
  }
  ASSERT_GT(errors.size(), 100u);
  const float error = median(errors) / kDeg;
  std::printf("median angle error %.2f deg over %zu pixels of %zu views\n", error, errors.size(), views);
  EXPECT_LT(error, 5.0);
}

}  // namespace
}  // namespace hairfab
