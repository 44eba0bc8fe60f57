#include "hairfab/render/hair_renderer.h"

#include <gtest/gtest.h>

#include "hairfab/render/dual_scattering.h"
#include "hairfab/render/framing.h"
#include "hairfab/render/melanin.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A patch of parallel strands along x in the plane z = 0 (a flat "scalp
// layer" seen from +z), spacing 3 radii, plus a few crossing layers so that
// light scatters between fibres.
Strands hair_patch(int count, float radius) {
  Strands s;
  for (int layer = 0; layer < 3; ++layer)
    for (int i = 0; i < count; ++i) {
      const float y = (i - count / 2) * 3.f * radius + layer * radius;
      const float z = -layer * 2.5f * radius;
      std::vector<Vec3f> pts;
      for (int k = 0; k <= 8; ++k) pts.emplace_back(-1.f + 0.25f * k, y, z);
      s.add_strand(pts);
    }
  return s;
}

Camera patch_camera(int size) {
  return Camera::look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 20.0, size, size);
}

double mean_over(const Image& color, const Image& alpha, int channel) {
  double sum = 0, n = 0;
  for (int y = 0; y < color.height; ++y)
    for (int x = 0; x < color.width; ++x)
      if (alpha.at(x, y) == 1.f) sum += color.at(x, y, channel), n += 1;
  return n > 0 ? sum / n : -1;
}

TEST(HairRenderer, WhiteFurnaceIsOneEverywhere) {
  // No absorption (hair and head), uniform environment of radiance 1, no
  // other light: every path's radiance is 1 (energy conservation of the
  // Chiang model, and of the integrator's sampling and Russian roulette).
  const Strands s = hair_patch(40, 0.02f);
  TriMesh ground = testing::make_box_mesh({-2.f, -2.f, -0.6f}, {2.f, 2.f, -0.3f});
  const HairScene scene(s, &ground, {.radius = 0.02f});
  HairRenderOptions o;
  o.model = HairScatteringModel::kChiang;
  o.chiang.sigma_a = Rgb::Zero();
  o.head_albedo = Rgb::Ones();
  o.environment = Rgb::Ones();
  o.background = Rgb::Ones();
  o.flash_strength = 0.f;
  o.samples_per_pixel = 64;
  o.max_bounces = 1000;
  const HairImage im = render_hair_path(scene, patch_camera(24), o);
  double hair_pixels = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) hair_pixels += im.hair_alpha.at(x, y);
  EXPECT_GT(hair_pixels, 100.0);
  const double hair = mean_over(im.color, im.hair_alpha, 1);
  EXPECT_NEAR(hair, 1.0, 0.03);
  double all = 0;
  for (float v : im.color.data) all += v;
  EXPECT_NEAR(all / double(im.color.data.size()), 1.0, 0.02);
}

TEST(HairRenderer, MoreEumelaninIsDarker) {
  const Strands s = hair_patch(40, 0.02f);
  const HairScene scene(s, nullptr, {.radius = 0.02f});
  for (const auto model : {HairScatteringModel::kChiang, HairScatteringModel::kMarschner}) {
    double previous = 1e9;
    for (const float eumelanin : {0.1f, 0.8f, 3.f}) {
      HairRenderOptions o;
      o.model = model;
      o.chiang.sigma_a = chiang_sigma_a_from_melanin(eumelanin, 0.f);
      o.marschner.sigma_a = chiang_sigma_a_from_melanin(eumelanin, 0.f);
      o.samples_per_pixel = 16;
      o.max_bounces = 16;
      const HairImage im = render_hair_path(scene, patch_camera(24), o);
      const double mean = mean_over(im.color, im.hair_alpha, 0);
      EXPECT_GT(mean, 0.0);
      EXPECT_LT(mean, previous) << "eumelanin " << eumelanin;
      previous = mean;
    }
  }
}

TEST(HairRenderer, HairAlphaIsTheProjectedFibreArea) {
  // One straight fibre across the view: its coverage is its projected
  // width x length in pixels.
  Strands s;
  s.add_strand(std::vector<Vec3f>{{-0.5f, 0.f, 0.f}, {0.5f, 0.f, 0.f}});
  const float r = 0.01f;
  const HairScene scene(s, nullptr, {.radius = r});
  const Camera cam = patch_camera(200);
  HairRenderOptions o;
  o.samples_per_pixel = 64;
  o.max_bounces = 1;
  const HairImage im = render_hair_path(scene, cam, o);
  double coverage = 0;
  for (float v : im.hair_alpha.data) coverage += v;
  const double pixels_per_unit = cam.fx / 4.0;  // at depth 4
  // Capsule: the cylinder's rectangle plus the two half-disc caps.
  const double expected = (1.0 * 2 * r + M_PI * r * r) * pixels_per_unit * pixels_per_unit;
  EXPECT_NEAR(coverage, expected, 0.05 * expected);
  for (float v : im.head_alpha.data) EXPECT_EQ(v, 0.f);
}

TEST(HairRenderer, DeterministicAndLinearInTheFlash) {
  const Strands s = hair_patch(20, 0.02f);
  const HairScene scene(s, nullptr, {.radius = 0.02f});
  HairRenderOptions o;
  o.samples_per_pixel = 4;
  o.background = Rgb::Zero();
  const HairImage a = render_hair_path(scene, patch_camera(16), o);
  const HairImage b = render_hair_path(scene, patch_camera(16), o);
  EXPECT_EQ(a.color.data, b.color.data);
  o.flash_strength = 2.f;
  const HairImage c = render_hair_path(scene, patch_camera(16), o);
  for (std::size_t i = 0; i < a.color.data.size(); ++i)
    EXPECT_NEAR(c.color.data[i], 2.f * a.color.data[i], 1e-5f + 1e-5f * a.color.data[i]);
}

TEST(HairRenderer, BadOptionsThrow) {
  const Strands s = hair_patch(4, 0.02f);
  const HairScene scene(s, nullptr, {.radius = 0.02f});
  const Camera cam = patch_camera(8);
  auto expect_bad = [&](auto change) {
    HairRenderOptions o;
    change(o);
    EXPECT_THROW(render_hair_path(scene, cam, o), InvalidArgument);
  };
  expect_bad([](HairRenderOptions& o) { o.samples_per_pixel = 0; });
  expect_bad([](HairRenderOptions& o) { o.max_bounces = 0; });
  expect_bad([](HairRenderOptions& o) { o.exposure = NAN; });
  expect_bad([](HairRenderOptions& o) { o.flash_strength = -1.f; });
  expect_bad([](HairRenderOptions& o) { o.head_albedo = Rgb(2, 0, 0); });
  expect_bad([](HairRenderOptions& o) { o.sun_direction = Eigen::Vector3f::Zero(); });
  expect_bad([](HairRenderOptions& o) { o.marschner.sigma_a = Rgb(NAN, 0, 0); });
  Camera bad = cam;
  bad.fx = 0;
  EXPECT_THROW(render_hair_path(scene, bad), InvalidArgument);
}

// Library defaults are the CLI's: auto samples per pixel are 4 with dual
// scattering and 16 path-traced, and render_hair runs the integrator the
// options name (the same image as calling it directly).
TEST(HairRenderer, AutoSamplesAndIntegratorChoice) {
  HairRenderOptions o;
  EXPECT_EQ(o.samples_per_pixel_for(HairIntegrator::kDual), 4);
  EXPECT_EQ(o.samples_per_pixel_for(HairIntegrator::kPath), 16);
  o.samples_per_pixel = 2;
  EXPECT_EQ(o.samples_per_pixel_for(HairIntegrator::kPath), 2);
  const HairScene scene(hair_patch(10, 0.02f), nullptr, {.radius = 0.02f});
  const Camera cam = patch_camera(6);
  o.max_bounces = 4;
  o.integrator = HairIntegrator::kPath;
  const HairImage path = render_hair(scene, cam, o);
  EXPECT_EQ(path.color.data, render_hair_path(scene, cam, o).color.data);
  o.integrator = HairIntegrator::kDual;
  const HairImage dual = render_hair(scene, cam, o);
  EXPECT_EQ(dual.color.data, render_hair_dual(scene, cam, o).color.data);
  EXPECT_NE(dual.color.data, path.color.data);
}

}  // namespace
}  // namespace hairfab
