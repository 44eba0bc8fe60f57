#include "hairfab/strands/resample.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/strands/strand_stats.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

void expect_endpoints_kept(const Strands& in, const Strands& out) {
  ASSERT_EQ(in.num_strands(), out.num_strands());
  for (std::size_t s = 0; s < in.num_strands(); ++s) {
    EXPECT_EQ(out.strand(s).front(), in.strand(s).front()) << "strand " << s;
    EXPECT_EQ(out.strand(s).back(), in.strand(s).back()) << "strand " << s;
  }
}

TEST(ResampleTest, ChordSpacingGivesEqualSegmentsAndKeepsEnds) {
  const Strands in = testing::make_helix_strands(60, 100, 2, true);
  ResampleOptions opt;
  opt.segment_length = 0.05;
  opt.spacing = ResampleSpacing::kChord;
  const Strands out = resample(in, opt);
  out.validate();
  expect_endpoints_kept(in, out);
  for (std::size_t s = 0; s < out.num_strands(); ++s) {
    const auto p = out.strand(s);
    ASSERT_GE(p.size(), 2u);
    const double first = (p[1] - p[0]).norm();
    for (std::size_t i = 1; i < p.size(); ++i)
      ASSERT_NEAR((p[i] - p[i - 1]).norm(), first, 1e-4 * first)
          << "strand " << s << " segment " << i;
    const double L_in = measure_strand(in.strand(s)).length, L_out = measure_strand(p).length;
    EXPECT_NEAR(L_out, L_in, 0.01 * L_in);
    EXPECT_NEAR(first, 0.05, 0.5 * 0.05);  // segment count follows the target
  }
  EXPECT_EQ(out.thickness.size(), out.num_points());
  EXPECT_EQ(out.colors.size(), out.num_points());
}

TEST(ResampleTest, ArcLengthSpacingIsUniformAlongTheInputCurve) {
  // Uneven points on a straight line: arc-length resampling gives exact
  // positions i L / n.
  Strands in;
  in.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(3, 0, 0), Vec3f(6, 0, 0)});
  in.thickness = {0.f, 1.f, 3.f, 6.f};  // thickness = x, so interpolation is checkable
  in.transparency = {0.f, 0.1f, 0.3f, 0.6f};
  in.root_uv = {Vec2f(0.25f, 0.75f)};
  ResampleOptions opt;
  opt.mode = ResampleMode::kPointCount;
  opt.num_points = 13;
  const Strands out = resample(in, opt);
  ASSERT_EQ(out.num_points(), 13u);
  for (std::size_t i = 0; i < 13; ++i) {
    EXPECT_NEAR(out.points[i].x(), 0.5 * i, 1e-6);
    EXPECT_NEAR(out.thickness[i], 0.5 * i, 1e-6);
    EXPECT_NEAR(out.transparency[i], 0.05 * i, 1e-6);
  }
  EXPECT_EQ(out.root_uv, in.root_uv);

  const Strands helix = testing::make_helix_strands(40, 100, 4);
  const Strands h = resample(helix, {.segment_length = 0.04});
  expect_endpoints_kept(helix, h);
  for (std::size_t s = 0; s < h.num_strands(); ++s) {
    const double L_in = measure_strand(helix.strand(s)).length;
    EXPECT_NEAR(measure_strand(h.strand(s)).length, L_in, 0.01 * L_in);
    const auto p = h.strand(s);
    const double target = L_in / double(p.size() - 1);
    for (std::size_t i = 1; i < p.size(); ++i)
      ASSERT_NEAR((p[i] - p[i - 1]).norm(), target, 1e-3 * target);
  }
}

TEST(ResampleTest, PointCountModeGivesThatManyPoints) {
  const Strands in = testing::make_helix_strands(30, 57, 5, true);
  for (ResampleSpacing spacing : {ResampleSpacing::kArcLength, ResampleSpacing::kChord}) {
    ResampleOptions opt;
    opt.mode = ResampleMode::kPointCount;
    opt.num_points = 20;
    opt.spacing = spacing;
    const Strands out = resample(in, opt);
    for (std::size_t s = 0; s < out.num_strands(); ++s) EXPECT_EQ(out.strand_size(s), 20u);
    expect_endpoints_kept(in, out);
  }
}

TEST(ResampleTest, DegenerateStrandsAreCopied) {
  Strands in;
  in.add_strand(std::vector<Vec3f>{Vec3f(1, 2, 3)});
  in.add_strand(std::vector<Vec3f>{Vec3f(1, 1, 1), Vec3f(1, 1, 1), Vec3f(1, 1, 1)});
  in.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0)});
  const Strands out = resample(in, {.segment_length = 0.25});
  EXPECT_EQ(out.strand_size(0), 1u);
  EXPECT_EQ(out.strand_size(1), 3u);
  EXPECT_EQ(out.strand_size(2), 5u);
  // A target longer than the strand still leaves min_segments segments.
  EXPECT_EQ(resample(in, {.segment_length = 100}).strand_size(2), 2u);
}

TEST(ResampleTest, TinyTargetIsCappedNotExploded) {
  Strands in;
  in.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1e6f, 0, 0)});
  ResampleOptions opt;
  opt.segment_length = 1e-30;
  opt.max_points_per_strand = 1000;
  EXPECT_EQ(resample(in, opt).num_points(), 1000u);
}

TEST(ResampleTest, BadOptionsThrow) {
  const Strands in = testing::make_helix_strands(2, 10);
  EXPECT_THROW(resample(in, {.segment_length = 0}), InvalidArgument);
  EXPECT_THROW(resample(in, {.segment_length = std::nan("")}), InvalidArgument);
  EXPECT_THROW(resample(in, {.segment_length = INFINITY}), InvalidArgument);
  EXPECT_THROW(resample(in, {.min_segments = 0}), InvalidArgument);
  ResampleOptions opt;
  opt.mode = ResampleMode::kPointCount;
  opt.num_points = 1;
  EXPECT_THROW(resample(in, opt), InvalidArgument);
  opt.num_points = 200000;
  EXPECT_THROW(resample(in, opt), InvalidArgument);
  try {
    resample(in, {.segment_length = -1});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "resample.segment_length");
    EXPECT_STREQ(e.what(), "resample.segment_length must be > 0, got -1");
  }
}

// Speed: bench/strand_ops_bench.cpp (BM_Resample10kTo64).
TEST(ResampleTest, LargeInputGivesEveryStrandItsPoints) {
  const Strands in = testing::make_helix_strands(10000, 100, 6);
  for (ResampleSpacing spacing : {ResampleSpacing::kArcLength, ResampleSpacing::kChord}) {
    ResampleOptions opt;
    opt.mode = ResampleMode::kPointCount;
    opt.num_points = 64;
    opt.spacing = spacing;
    const Strands out = resample(in, opt);
    EXPECT_EQ(out.num_points(), 640000u);
    for (std::size_t s = 0; s < out.num_strands(); s += 997) EXPECT_EQ(out.strand(s).size(), 64u);
  }
}

}  // namespace
}  // namespace hairfab

namespace hairfab {
namespace {

TEST(ResampleTest, TotalPointCapThrows) {
  const Strands in = testing::make_helix_strands(100, 10);
  ResampleOptions opt;
  opt.mode = ResampleMode::kPointCount;
  opt.num_points = 1000;
  opt.max_total_points = 50000;
  EXPECT_THROW(resample(in, opt), InvalidArgument);
  opt.max_total_points = 100000;
  EXPECT_EQ(resample(in, opt).num_points(), 100000u);
}

}  // namespace
}  // namespace hairfab
