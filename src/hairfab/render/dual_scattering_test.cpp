#include "hairfab/render/dual_scattering.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "hairfab/render/melanin.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

Camera block_camera(int size) {
  return Camera::look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 14.0, size, size);
}

// Mean colour over the pixels fully covered by hair in both masks.
Rgb mean_hair_colour(const HairImage& a, const HairImage& b) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double n = 0;
  for (int y = 0; y < a.color.height; ++y)
    for (int x = 0; x < a.color.width; ++x)
      if (a.hair_alpha.at(x, y) == 1.f && b.hair_alpha.at(x, y) == 1.f) {
        for (int c = 0; c < 3; ++c) sum[c] += a.color.at(x, y, c);
        n += 1;
      }
  return n > 0 ? Rgb((sum / n).cast<float>()) : Rgb::Constant(-1.f);
}

HairRenderOptions marschner_with(const Rgb& sigma_a, int spp) {
  HairRenderOptions o;
  o.marschner.sigma_a = sigma_a;
  o.samples_per_pixel = spp;
  o.max_bounces = 40;
  return o;
}

TEST(DualScattering, TablesArePhysical) {
  const DualScatteringTables light = build_dual_scattering_tables(MarschnerOptions{});
  MarschnerOptions dark_options;
  dark_options.sigma_a = Rgb::Constant(4.f);
  const DualScatteringTables dark = build_dual_scattering_tables(dark_options);
  for (int b = 0; b < DualScatteringTables::kThetaBins; ++b) {
    const float theta = DualScatteringTables::bin_center(b);
    if (std::abs(theta) > 1.2f) continue;  // grazing: quadrature too coarse to assert
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(light.a_f[b][c], 0.f);
      EXPECT_GE(light.a_b[b][c], 0.f);
      // Marschner (unit_longitudinal) loses some energy, never creates it.
      EXPECT_LE(light.a_f[b][c] + light.a_b[b][c], 1.05f) << b;
      EXPECT_LT(dark.a_f[b][c], light.a_f[b][c]) << b;
      EXPECT_TRUE(std::isfinite(light.A_b[b][c]) && light.A_b[b][c] >= 0.f);
      EXPECT_GT(light.sigma_b[b][c], 0.f);
    }
    // Forward scattering (TT) has about Marschner's beta_TT in theta_h.
    EXPECT_GT(light.beta_f[b], 0.02f);
    EXPECT_LT(light.beta_f[b], 0.3f);
  }
  // Medium-brown red channel: mostly forward, as Zinke et al.'s measurements.
  const int mid = DualScatteringTables::kThetaBins / 2;
  EXPECT_GT(light.a_f[mid][0], light.a_b[mid][0]);

  ChiangOptions chiang;
  const DualScatteringTables c = build_dual_scattering_tables(chiang);
  // Chiang conserves energy: without absorption the halves add to ~1.
  chiang.sigma_a = Rgb::Zero();
  const DualScatteringTables white = build_dual_scattering_tables(chiang);
  EXPECT_NEAR(white.a_f[mid][1] + white.a_b[mid][1], 1.f, 0.05f);
  EXPECT_LT(c.a_f[mid][2], white.a_f[mid][2]);
}

// The headline check: the mean colour of the hair pixels of the dual
// scattering render is close to the path-traced reference for light,
// medium and dark hair (Bonneel et al.'s melanin absorption).
TEST(DualScattering, MeanColourMatchesThePathTracer) {
  const float radius = 0.01f;
  const HairScene scene(testing::wavy_hair_block(40, 10, radius), nullptr, [&] {
    HairSceneOptions o;
    o.radius = radius;
    return o;
  }());
  const Camera camera = block_camera(40);
  struct Case {
    const char* name;
    Rgb sigma_a;
    float tolerance;
  };
  // Measured (luminance; red, green, blue): light +14% (+22, +15, +2%),
  // medium -2% (0, -3, -3%), dark -2% (-2, -2, -2%).
  const Case cases[] = {{"light", bonneel_absorption(0.12f, 0.05f), 0.2f},
                        {"medium", bonneel_absorption(0.5f, 0.1f), 0.1f},
                        {"dark", bonneel_absorption(2.f, 0.2f), 0.1f}};
  float previous = 1e9f;
  for (const Case& c : cases) {
    const HairImage path = render_hair_path(scene, camera, marschner_with(c.sigma_a, 48));
    const HairRenderOptions dual_options = marschner_with(c.sigma_a, 4);
    const DualScatteringTables tables = build_dual_scattering_tables(dual_options);
    const HairImage dual = render_hair_dual(scene, camera, dual_options, tables);
    DualScatteringTables no_back = tables;
    no_back.backward_density = 0.f;
    const Rgb single = mean_hair_colour(render_hair_dual(scene, camera, dual_options, no_back), path);
    const Rgb p = mean_hair_colour(path, dual), d = mean_hair_colour(dual, path);
    ASSERT_GT(p.minCoeff(), 0.f) << c.name;
    const Rgb relative = (d - p).cwiseQuotient(p);
    std::printf("dual vs path, %s hair: path (%.4f %.4f %.4f) dual (%.4f %.4f %.4f) "
                "relative (%+.3f %+.3f %+.3f)\n",
                c.name, p[0], p[1], p[2], d[0], d[1], d[2], relative[0], relative[1],
                relative[2]);
    // Local backscattering (Psi^L) carries the multiple scattering.
    EXPECT_LT(single.mean(), d.mean()) << c.name;
    // Luminance within the tolerance; each channel within 1.5 times it.
    EXPECT_NEAR(d.mean() / p.mean(), 1.f, c.tolerance) << c.name;
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(relative[k]), 1.5f * c.tolerance) << c.name;
    EXPECT_LT(d.mean(), previous) << c.name;  // more melanin, darker
    previous = d.mean();
  }
}

TEST(DualScattering, MoreAbsorptionIsDarkerForBothModels) {
  const float radius = 0.01f;
  HairSceneOptions so;
  so.radius = radius;
  const HairScene scene(testing::wavy_hair_block(30, 6, radius), nullptr, so);
  const Camera camera = block_camera(24);
  for (HairScatteringModel model : {HairScatteringModel::kMarschner, HairScatteringModel::kChiang}) {
    float previous = 1e9f;
    for (float melanin : {0.2f, 1.f, 4.f}) {
      HairRenderOptions o;
      o.model = model;
      o.samples_per_pixel = 2;
      o.marschner.sigma_a = bonneel_absorption(melanin, 0.f);
      o.chiang.sigma_a = chiang_sigma_a_from_melanin(melanin, 0.f);
      const HairImage image = render_hair_dual(scene, camera, o);
      const float mean = mean_hair_colour(image, image).mean();
      EXPECT_GT(mean, 0.f);
      EXPECT_LT(mean, previous);
      previous = mean;
    }
  }
}

TEST(DualScattering, MasksEqualThePathIntegrators) {
  const float radius = 0.01f;
  HairSceneOptions so;
  so.radius = radius;
  TriMesh quad;  // a "head" behind part of the hair
  quad.positions = {Vec3f(-0.3f, -2, -0.5f), Vec3f(2, -2, -0.5f), Vec3f(2, 2, -0.5f),
                    Vec3f(-0.3f, 2, -0.5f)};
  quad.faces = {{0, 1, 2}, {0, 2, 3}};
  const HairScene scene(testing::wavy_hair_block(20, 3, radius), &quad, so);
  const Camera camera = block_camera(32);
  HairRenderOptions o;
  o.samples_per_pixel = 1;  // identical primary rays (pixel centres)
  o.max_bounces = 4;
  const HairImage path = render_hair_path(scene, camera, o);
  const HairImage dual = render_hair_dual(scene, camera, o);
  int hair = 0, head = 0, background = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      ASSERT_EQ(path.hair_alpha.at(x, y), dual.hair_alpha.at(x, y)) << x << " " << y;
      ASSERT_EQ(path.head_alpha.at(x, y), dual.head_alpha.at(x, y)) << x << " " << y;
      hair += dual.hair_alpha.at(x, y) == 1.f;
      head += dual.head_alpha.at(x, y) == 1.f;
      if (dual.hair_alpha.at(x, y) == 0.f && dual.head_alpha.at(x, y) == 0.f) {
        ++background;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(dual.color.at(x, y, c), o.background[c]);
      }
    }
  EXPECT_GT(hair, 50);
  EXPECT_GT(head, 50);
  EXPECT_GT(background, 50);
  // Deterministic.
  const HairImage again = render_hair_dual(scene, camera, o);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      EXPECT_EQ(again.color.at(x, y, 1), dual.color.at(x, y, 1));
}

TEST(DualScattering, BadOptionsThrow) {
  const HairScene scene(testing::wavy_hair_block(4, 1, 0.01f), nullptr, [] {
    HairSceneOptions o;
    o.radius = 0.01f;
    return o;
  }());
  const Camera camera = block_camera(8);
  HairRenderOptions o;
  o.samples_per_pixel = 0;
  EXPECT_THROW(render_hair_dual(scene, camera, o), InvalidArgument);
  o = {};
  o.exposure = 0.f;
  EXPECT_THROW(render_hair_dual(scene, camera, o), InvalidArgument);
  o = {};
  o.marschner.sigma_a = Rgb(-1.f, 0.f, 0.f);
  EXPECT_THROW(render_hair_dual(scene, camera, o), InvalidArgument);
  EXPECT_THROW(build_dual_scattering_tables(o), InvalidArgument);
  o = {};
  o.flash_strength = -1.f;
  EXPECT_THROW(render_hair_dual(scene, camera, o), InvalidArgument);
}

}  // namespace
}  // namespace hairfab

namespace hairfab {
namespace {

// The tables of Marschner fibres reuse the quadrature's terms (built once
// for the options other than sigma_a and the lobe widths): tables built
// with the terms of another material are those of a fresh quadrature.
TEST(DualScatteringTables, ReusedMarschnerQuadratureGivesFreshTables) {
  MarschnerOptions a, b, other_eta;
  b.sigma_a = Rgb(0.2f, 0.5f, 1.1f);
  b.beta_r_deg = 3.f, b.beta_tt_deg = 17.f, b.beta_trt_deg = 9.f;
  other_eta.eta = 1.6f;
  build_dual_scattering_tables(a);
  const DualScatteringTables reused = build_dual_scattering_tables(b);  // a's quadrature
  build_dual_scattering_tables(other_eta);                             // rebuilt
  const DualScatteringTables fresh = build_dual_scattering_tables(b);   // rebuilt for b
  for (int i = 0; i < DualScatteringTables::kThetaBins; ++i) {
    EXPECT_EQ(reused.a_f[i], fresh.a_f[i]);
    EXPECT_EQ(reused.A_b[i], fresh.A_b[i]);
    EXPECT_EQ(reused.sigma_b[i], fresh.sigma_b[i]);
    EXPECT_EQ(reused.beta_f[i], fresh.beta_f[i]);
  }
  // Another index of refraction is another quadrature: different tables.
  EXPECT_NE(build_dual_scattering_tables(other_eta).a_f[20], fresh.a_f[20]);
}

}  // namespace
}  // namespace hairfab
