#include "hairfab/core/color_space.h"

#include <gtest/gtest.h>

#include <random>

namespace hairfab {
namespace {

void expect_near(const Eigen::Vector3f& got, const Eigen::Vector3f& want, float tolerance) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], tolerance) << "component " << i;
}

// Published L*a*b* (D65) of the sRGB primaries and of white and black
// (Lindbloom's calculator; the same to 0.01 in every colour library).
TEST(LinearRgbToLab, KnownValues) {
  expect_near(linear_rgb_to_lab({1, 1, 1}), {100, 0, 0}, 1e-3f);
  expect_near(linear_rgb_to_lab({0, 0, 0}), {0, 0, 0}, 1e-5f);
  expect_near(linear_rgb_to_lab({1, 0, 0}), {53.2408f, 80.0925f, 67.2032f}, 0.01f);
  expect_near(linear_rgb_to_lab({0, 1, 0}), {87.7347f, -86.1827f, 83.1793f}, 0.01f);
  expect_near(linear_rgb_to_lab({0, 0, 1}), {32.2970f, 79.1875f, -107.8602f}, 0.01f);
}

// Grays have a* = b* = 0 and L* = 116 Y^(1/3) - 16 (CIE 15 eq. 8.6), or
// 903.3 Y in the linear branch below Y = (6/29)^3.
TEST(LinearRgbToLab, GraysFollowTheLightnessFormula) {
  for (const float y : {0.001f, 0.005f, 0.0089f, 0.01f, 0.18f, 0.5f, 0.9f}) {
    const Eigen::Vector3f lab = linear_rgb_to_lab({y, y, y});
    const float want = y > 0.008856f ? 116 * std::cbrt(y) - 16 : 903.2963f * y;
    EXPECT_NEAR(lab.x(), want, 2e-3f) << y;
    EXPECT_NEAR(lab.y(), 0, 1e-3f) << y;
    EXPECT_NEAR(lab.z(), 0, 1e-3f) << y;
  }
}

TEST(LinearRgbToLab, RoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.05f, 1.2f);  // a little outside the gamut too
  for (int t = 0; t < 2000; ++t) {
    const Eigen::Vector3f rgb(u(rng), u(rng), u(rng));
    expect_near(lab_to_linear_rgb(linear_rgb_to_lab(rgb)), rgb, 2e-5f);
  }
  // And from Lab: in-gamut Lab values of dark and light colours.
  for (const Eigen::Vector3f& lab :
       {Eigen::Vector3f(5, 2, -3), Eigen::Vector3f(40, 20, 30), Eigen::Vector3f(75, -10, 5)})
    expect_near(linear_rgb_to_lab(lab_to_linear_rgb(lab)), lab, 1e-3f);
}

// L* increases with every channel (the luminance reweighting of Bonneel et
// al. sec. 4.1 relies on L* ordering colours by brightness).
TEST(LinearRgbToLab, LightnessIsMonotoneInEachChannel) {
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3f rgb(0.2f, 0.3f, 0.1f);
    float previous = -1;
    for (int s = 0; s <= 20; ++s) {
      rgb[c] = s / 20.f;
      const float l = linear_rgb_to_lab(rgb).x();
      EXPECT_GT(l, previous);
      previous = l;
    }
  }
}

}  // namespace
}  // namespace hairfab
