#include "hairfab/strands/strand_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

Strands make_strands(const std::vector<std::vector<Vec3f>>& list) {
  Strands s;
  for (const auto& pts : list) s.add_strand(pts);
  return s;
}

double find_field(const std::vector<std::pair<std::string, double>>& f, const std::string& name) {
  for (const auto& [n, v] : f)
    if (n == name) return v;
  ADD_FAILURE() << "no field " << name;
  return std::nan("");
}

TEST(StrandStatsTest, SummarizeMatchesHandComputedQuantiles) {
  std::vector<double> v;
  for (int i = 101; i >= 1; --i) v.push_back(i);  // 1..101, reversed
  const Distribution d = summarize(v);
  EXPECT_EQ(d.count, 101u);
  EXPECT_DOUBLE_EQ(d.min, 1);
  EXPECT_DOUBLE_EQ(d.max, 101);
  EXPECT_DOUBLE_EQ(d.mean, 51);
  EXPECT_DOUBLE_EQ(d.median, 51);
  EXPECT_DOUBLE_EQ(d.p5, 6);  // rank 0.05 * 100 = 5
  EXPECT_DOUBLE_EQ(d.p95, 96);
  EXPECT_NEAR(d.std, std::sqrt((101.0 * 101.0 - 1) / 12.0), 1e-9);
  std::vector<double> two{0, 10};
  EXPECT_DOUBLE_EQ(summarize(two).p95, 9.5);  // interpolated
  EXPECT_EQ(summarize(std::span<double>{}).count, 0u);
}

TEST(StrandStatsTest, StraightStrandLengths) {
  const Strands s =
      make_strands({{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(3, 0, 0), Vec3f(6, 0, 0)}});
  const StrandStats st = compute_strand_stats(s);
  EXPECT_EQ(st.num_strands, 1u);
  EXPECT_EQ(st.num_points, 4u);
  EXPECT_EQ(st.num_segments, 3u);
  EXPECT_DOUBLE_EQ(st.total_length, 6);
  EXPECT_DOUBLE_EQ(st.strand_length.mean, 6);
  EXPECT_DOUBLE_EQ(st.segment_length.min, 1);
  EXPECT_DOUBLE_EQ(st.segment_length.max, 3);
  EXPECT_DOUBLE_EQ(st.segment_length.median, 2);
  EXPECT_NEAR(st.segment_length.std, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(st.mean_curvature, 0);
  EXPECT_EQ(st.bbox_min, Vec3f(0, 0, 0));
  EXPECT_EQ(st.bbox_max, Vec3f(6, 0, 0));
}

TEST(StrandStatsTest, CurvatureOfCornerAndCircle) {
  // One right angle between unit segments: angle pi/2 over mean length 1.
  const StrandMeasures corner =
      measure_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 1, 0)});
  EXPECT_NEAR(corner.max_turning_angle, 90.0, 1e-5);
  EXPECT_NEAR(corner.mean_curvature, M_PI / 2, 1e-6);
  EXPECT_EQ(corner.num_curvature_points, 1u);

  // A finely sampled circle of radius R has curvature 1 / R.
  const float R = 2.5f;
  std::vector<Vec3f> circle;
  for (int i = 0; i <= 200; ++i) {
    const float a = 1.5f * float(M_PI) * i / 200;
    circle.emplace_back(R * std::cos(a), R * std::sin(a), 0);
  }
  const StrandMeasures m = measure_strand(circle);
  EXPECT_NEAR(m.mean_curvature, 1.0 / R, 0.01 / R);
  EXPECT_NEAR(m.max_curvature, 1.0 / R, 0.01 / R);
  EXPECT_NEAR(m.turning_angle_sum, 270.0 * 199 / 200, 0.1);
  EXPECT_NEAR(m.length, 1.5 * M_PI * R, 1e-3);
}

TEST(StrandStatsTest, CountsDefects) {
  Strands s =
      make_strands({{Vec3f(0, 0, 0)},
                    {Vec3f(0, 0, 0), Vec3f(0, 0, 0), Vec3f(1, 0, 0)},
                    {Vec3f(0, 0, 0), Vec3f(std::nanf(""), 0, 0), Vec3f(2, 0, 0), Vec3f(3, 0, 0)}});
  s.thickness.assign(s.num_points(), 0.1f);
  const StrandStats st = compute_strand_stats(s);
  EXPECT_EQ(st.num_degenerate_strands, 1u);
  EXPECT_EQ(st.num_zero_length_segments, 1u);
  EXPECT_EQ(st.num_non_finite_points, 1u);
  EXPECT_EQ(st.min_points_per_strand, 1u);
  EXPECT_EQ(st.max_points_per_strand, 4u);
  EXPECT_TRUE(st.has_thickness);
  EXPECT_FALSE(st.has_colors);
  EXPECT_TRUE(std::isfinite(st.total_length));
  EXPECT_DOUBLE_EQ(st.total_length, 2.0);  // 1 (second strand) + 1 (the finite segment)
  EXPECT_EQ(st.bbox_max, Vec3f(3, 0, 0));
}

TEST(StrandStatsTest, EmptyStrandsGiveZeros) {
  const StrandStats st = compute_strand_stats(Strands{});
  EXPECT_EQ(st.num_strands, 0u);
  EXPECT_FALSE(format_strand_stats(st).empty());
}

TEST(StrandStatsTest, FormatAndFieldsAgreeWithStats) {
  Strands s = make_strands({{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(3, 0, 0), Vec3f(6, 0, 0)}});
  s.unit = LengthUnit::kCentimeter;
  const StrandStats st = compute_strand_stats(s);
  const std::string text = format_strand_stats(st, LengthUnit::kMillimeter);
  EXPECT_NE(text.find("total length             60 mm"), std::string::npos) << text;
  EXPECT_NE(text.find("unit                     cm"), std::string::npos) << text;
  const auto fields = strand_stats_fields(st);
  EXPECT_EQ(find_field(fields, "num_strands"), 1);
  EXPECT_EQ(find_field(fields, "total_length"), 6);
  EXPECT_EQ(find_field(fields, "segment_length.max"), 3);
  EXPECT_EQ(find_field(fields, "has_colors"), 0);
}

// Speed: bench/strand_ops_bench.cpp (BM_StrandStats10k).
TEST(StrandStatsTest, LargeInputIsDeterministic) {
  const Strands s = testing::make_helix_strands(10000, 100, 3);
  const StrandStats a = compute_strand_stats(s);
  const StrandStats b = compute_strand_stats(s);
  EXPECT_EQ(a.strand_length.mean, b.strand_length.mean);
  EXPECT_EQ(a.segment_length.median, b.segment_length.median);
  EXPECT_EQ(a.mean_curvature, b.mean_curvature);
  EXPECT_EQ(a.num_segments, 10000u * 99u);
  EXPECT_GT(a.mean_curvature, 0);
}

}  // namespace
}  // namespace hairfab
