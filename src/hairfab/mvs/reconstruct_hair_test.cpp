#include "hairfab/mvs/reconstruct_hair.h"

#include <gtest/gtest.h>

#include "hairfab/mvs/mvs_evaluation.h"
#include "hairfab/testing/hair_capture.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// One small tpose32 capture, truth only, shared by the tests (rendering it is
// the slow part).
const testing::HairCapture& capture() {
  static const testing::HairCapture c =
      testing::make_hair_capture(CaptureRig::kTPose32, 216, 144, HairStyle::kWavy, 3000);
  return c;
}

MvsInput oracle_input(const testing::HairCapture& c) {
  MvsInput in;
  in.scene = c.scene;
  in.unit = LengthUnit::kCentimeter;
  for (const auto& v : c.views) {
    in.masks.push_back(v.mask);
    in.orientations.push_back(v.orientation);
  }
  return in;
}

MvsOptions fast_options() {
  MvsOptions o;
  o.depth.labels = 48;
  o.mesh = false;
  return o;
}

MvsTruth truth_of(const testing::HairCapture& c) {
  MvsTruth t;
  for (const auto& v : c.views) t.depths.push_back(v.depth), t.orientations.push_back(v.orientation);
  t.strands = c.strands;
  t.mm_per_unit = 10;
  return t;
}

TEST(ReconstructHair, OracleRunOnTPose32FindsEightGroupsAndAccuratePoints) {
  MvsResult r = reconstruct_hair(oracle_input(capture()), fast_options());
  EXPECT_EQ(r.groups.size(), 8u);  // the 8 T-clusters
  for (const auto& g : r.groups) {
    EXPECT_TRUE(g.group.rig_cluster);
    EXPECT_EQ(g.group.reference % 4, 0);
    EXPECT_FALSE(r.depths[g.group.reference].empty());
  }
  ASSERT_GT(r.points.size(), 1000u);
  for (const auto& p : r.points) {
    ASSERT_TRUE(p.position.allFinite());
    ASSERT_NEAR(p.direction.norm(), 1.f, 1e-3f);
  }
  evaluate_mvs(r, truth_of(capture()));
  const double depth_median = r.report.metric("depth.median_mm"), points_median = r.report.metric("points.median_mm");
  std::printf("oracle 216x144: depth median %.1f mm, points median %.2f mm, completeness 5 mm %.0f %%, direction "
              "median %.1f deg\n",
              depth_median, points_median, 100 * r.report.metric("completeness.5mm"),
              r.report.metric("direction.median_deg"));
  // The fused (cross-checked) points lie on the hair; the raw depth maps
  // are much worse (docs/mvs.md).
  EXPECT_LT(points_median, 4.0);  // 1.5 mm pixels at this size; 0.9 mm at 648x432 (docs/mvs.md)
  EXPECT_LT(r.report.metric("depth_raw.median_mm"), 60.0);
  EXPECT_GT(r.report.metric("depth_raw.coverage"), 0.9);
  // Fusion's consistency check keeps the depths two references agree on:
  // fewer, better ones.
  EXPECT_LT(depth_median, r.report.metric("depth_raw.median_mm"));
  EXPECT_LT(r.report.metric("depth.coverage"), r.report.metric("depth_raw.coverage"));
  EXPECT_GT(r.report.metric("depth.coverage"), 0.05);
  EXPECT_DOUBLE_EQ(r.report.metric("orientation.within_10deg"), 1.0);  // the oracle's own fields
}

TEST(ReconstructHair, SameInputSameBytes) {
  // Two groups (views 0-7) are enough to see nondeterminism.
  MvsInput in = oracle_input(capture());
  in.scene.views.resize(8), in.masks.resize(8), in.orientations.resize(8);
  MvsOptions o = fast_options();
  const MvsResult a = reconstruct_hair(in, o), b = reconstruct_hair(in, o);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.depths.size(); ++i) EXPECT_EQ(a.depths[i].data, b.depths[i].data);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    ASSERT_EQ(a.points[i].position, b.points[i].position);
    ASSERT_EQ(a.points[i].direction, b.points[i].direction);
  }
}

TEST(ReconstructHair, FitsThePoissonTemplateToTheDepthMaps) {
  MvsOptions o = fast_options();
  o.mesh = true;
  MvsResult r = reconstruct_hair(oracle_input(capture()), o);
  ASSERT_FALSE(r.poisson.faces.empty());
  EXPECT_EQ(r.mesh.faces, r.poisson.faces);  // the template deformed, not remeshed
  EXPECT_NE(r.mesh.positions, r.poisson.positions);
  EXPECT_GT(r.report.stage_seconds("template"), 0.0);
  EXPECT_EQ(r.report.counter("template.vertices"), std::int64_t(r.mesh.num_vertices()));
  EXPECT_GT(r.report.counter("template.matched"), std::int64_t(r.mesh.num_vertices() / 4));
  EXPECT_EQ(r.report.count_events("template.round"), std::size_t(o.template_fit.rounds));
  EXPECT_LT(r.report.metric("template.flipped_area"), 0.02);
  evaluate_mvs(r, truth_of(capture()));
  const Report& m = r.report;
  std::printf("oracle 216x144 mesh depth: fitted %.1f / %.1f mm (coverage %.0f %%), Poisson %.1f / %.1f mm (%.0f %%); "
              "completeness 5 mm %.0f against %.0f %%\n",
              m.metric("depth_template.mean_mm"), m.metric("depth_template.median_mm"),
              100 * m.metric("depth_template.coverage"), m.metric("depth_poisson.mean_mm"),
              m.metric("depth_poisson.median_mm"), 100 * m.metric("depth_poisson.coverage"),
              100 * m.metric("template.completeness.5mm"), 100 * m.metric("poisson.completeness.5mm"));
  // At this size the depth maps are no better than the template (31.8
  // against 31.7 mm); the gain shows at 648x432 (docs/mvs.md). What holds
  // here: the fit does not spoil the template.
  EXPECT_LT(m.metric("depth_template.median_mm"), 1.1 * m.metric("depth_poisson.median_mm"));
  EXPECT_GT(m.metric("depth_template.coverage"), 0.9 * m.metric("depth_poisson.coverage"));
  // Without the fit the Poisson template is the mesh.
  o.template_fit.enabled = false;
  const MvsResult plain = reconstruct_hair(oracle_input(capture()), o);
  EXPECT_TRUE(plain.poisson.faces.empty());
  EXPECT_EQ(plain.mesh.positions, r.poisson.positions);
  EXPECT_EQ(plain.report.stage_seconds("template"), 0.0);
  // Too large a template is not fitted (a warning, not a failure).
  o.template_fit.enabled = true;
  o.template_fit.max_vertices = 1000;
  const MvsResult capped = reconstruct_hair(oracle_input(capture()), o);
  EXPECT_TRUE(capped.report.has_event("template.skipped"));
  EXPECT_EQ(capped.mesh.positions, r.poisson.positions);
}

TEST(ReconstructHair, RefusesBadInput) {
  const MvsInput good = oracle_input(capture());
  MvsOptions o = fast_options();
  {
    MvsInput in = good;
    in.scene.views.resize(1), in.masks.resize(1), in.orientations.resize(1);
    EXPECT_THROW(reconstruct_hair(in, o), InvalidArgument);
  }
  {
    MvsInput in = good;
    in.masks.pop_back();
    EXPECT_THROW(reconstruct_hair(in, o), InvalidArgument);
  }
  {
    MvsInput in = good;
    in.scene.views[3].camera.model = CameraModel::kSimpleRadial;
    in.scene.views[3].camera.k1 = 0.05;
    EXPECT_THROW(reconstruct_hair(in, o), InvalidArgument);
  }
  {
    MvsInput in = good;
    in.masks[2] = Image(10, 10, 1, 1.f);
    EXPECT_THROW(reconstruct_hair(in, o), InvalidArgument);
  }
  {
    MvsInput in = good;
    in.scene.views[0].camera.fx = 0;
    EXPECT_THROW(reconstruct_hair(in, o), InvalidArgument);
  }
  {
    MvsOptions bad = o;
    bad.near = 5, bad.far = 2;
    EXPECT_THROW(reconstruct_hair(good, bad), InvalidArgument);
  }
  {
    MvsOptions bad = o;
    bad.max_pixels = 100;
    EXPECT_THROW(reconstruct_hair(good, bad), InvalidArgument);
  }
  {
    MvsOptions bad = o;
    bad.template_fit.stiffness_end = 2 * bad.template_fit.stiffness_start;
    EXPECT_THROW(reconstruct_hair(good, bad), InvalidArgument);
  }
  {
    MvsInput in = good;
    for (auto& m : in.masks) std::fill(m.data.begin(), m.data.end(), 0.f);
    EXPECT_THROW(reconstruct_hair(in, o), InvalidData);
  }
  {
    MvsInput in = good;
    for (auto& f : in.orientations)
      for (std::size_t k = 0; k < f.data.size() / 3; ++k) f.data[k * 3 + 1] = 0.f;  // no confidence anywhere
    EXPECT_THROW(reconstruct_hair(in, o), InvalidData);
  }
  {
    MvsInput in = good;
    in.orientations[5].data[100] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(reconstruct_hair(in, o), InvalidData);
  }
}

}  // namespace
}  // namespace hairfab
