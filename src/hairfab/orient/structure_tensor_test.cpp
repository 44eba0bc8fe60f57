#include "hairfab/orient/structure_tensor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kPi = 3.14159265358979f;

// A sinusoidal grating whose stripes run at screen angle `angle` (counter-
// clockwise from +x with the image's y pointing down), period 8 px.
Image grating(float angle, int size = 64, int channels = 1) {
  Image image(size, size, channels);
  // Unit normal to the stripes, in pixel coordinates (y down).
  const float nx = -std::sin(angle), ny = -std::cos(angle);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      for (int c = 0; c < channels; ++c)
        image.at(x, y, c) = 0.5f + 0.4f * std::sin(2 * kPi * (nx * x + ny * y) / 8.f) * (c + 1) / channels;
  return image;
}

float angle_error(float a, float b) {
  float d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

TEST(StructureTensor, RecoversTheOrientationOfAGrating) {
  for (const float degrees : {0.f, 17.f, 45.f, 90.f, 120.f, 163.f}) {
    const float angle = degrees * kPi / 180;
    for (const int channels : {1, 3}) {
      const Image tensor = structure_tensor(grating(angle, 64, channels));
      ASSERT_EQ(tensor.channels, 3);
      const LocalOrientation o = orientation_at(tensor, 32, 32);
      EXPECT_LT(angle_error(o.angle, angle) * 180 / kPi, 1.0) << degrees << " deg, " << channels << " channels";
      EXPECT_GT(o.anisotropy, 0.9f);
      EXPECT_NEAR(o.gradient.dot(o.tangent), 0.f, 1e-5f);
      EXPECT_NEAR(o.tangent.norm(), 1.f, 1e-5f);
    }
  }
}

TEST(StructureTensor, AngleConventionMatchesTheCaptureMaps) {
  // Vertical stripes: a vertical strand is pi/2; lower left to upper right
  // on screen is pi/4.
  Image vertical(32, 32, 1), diagonal(32, 32, 1);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      vertical.at(x, y) = (x / 4) % 2 ? 1.f : 0.f;
      diagonal.at(x, y) = ((x + 64 - y) / 4) % 2 ? 1.f : 0.f;  // constant along x = y + c
    }
  EXPECT_NEAR(orientation_at(structure_tensor(vertical), 16, 16).angle, kPi / 2, 0.02f);
  // Along x - y = c on screen (y down): from upper left to lower right.
  EXPECT_NEAR(orientation_at(structure_tensor(diagonal), 16, 16).angle, 3 * kPi / 4, 0.02f);
}

TEST(StructureTensor, FlatAndIsotropicPatchesHaveNoAnisotropy) {
  const Image flat(16, 16, 3, 0.4f);
  const Image tensor = structure_tensor(flat);
  const LocalOrientation o = orientation_at(tensor, 8, 8);
  EXPECT_EQ(o.anisotropy, 0.f);
  const Image map = orientation_map(tensor);
  EXPECT_EQ(map.at(8, 8, 2), 0.f);  // no structure: not valid
  // Two crossing gratings of equal strength: isotropic.
  const Image a = grating(0.f), b = grating(kPi / 2);
  Image cross(64, 64, 1);
  for (std::size_t i = 0; i < cross.data.size(); ++i) cross.data[i] = 0.5f * (a.data[i] + b.data[i]);
  EXPECT_LT(orientation_at(structure_tensor(cross, {.sigma_d = 8}), 32, 32).anisotropy, 0.2f);
}

TEST(StructureTensor, EigenAnalysisOfKnownTensors) {
  LocalOrientation o = local_orientation(4, 0, 1);
  EXPECT_FLOAT_EQ(o.lambda1, 4);
  EXPECT_FLOAT_EQ(o.lambda2, 1);
  EXPECT_NEAR(std::abs(o.gradient.x()), 1.f, 1e-6f);
  EXPECT_NEAR(o.anisotropy, 0.6f, 1e-6f);
  o = local_orientation(1, 1, 1);  // rank one along (1, 1)
  EXPECT_NEAR(o.lambda1, 2.f, 1e-6f);
  EXPECT_NEAR(o.lambda2, 0.f, 1e-6f);
  EXPECT_NEAR(std::abs(o.gradient.dot(Eigen::Vector2f(1, 1).normalized())), 1.f, 1e-6f);
}

TEST(StructureTensor, BadInputIsRefused) {
  EXPECT_THROW(structure_tensor(Image{}), InvalidArgument);
  EXPECT_THROW(structure_tensor(Image(4, 4, 1), {.sigma_d = -1}), InvalidArgument);
  EXPECT_THROW(orientation_map(Image(4, 4, 1)), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
