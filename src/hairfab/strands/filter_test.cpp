#include "hairfab/strands/filter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// Straight strands along x of length 1..10, strand i with i + 1 segments.
Strands straight_strands() {
  Strands s;
  for (int i = 1; i <= 10; ++i) {
    std::vector<Vec3f> pts;
    for (int k = 0; k <= i; ++k) pts.emplace_back(float(k), float(i), 0);
    s.add_strand(pts);
  }
  s.thickness.assign(s.num_points(), 0.1f);
  return s;
}

// Two unit segments meeting at `degrees`.
std::vector<Vec3f> bent(float degrees) {
  const float a = degrees * float(M_PI) / 180.f;
  return {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1 + std::cos(a), std::sin(a), 0)};
}

TEST(FilterTest, KeepsExactlyTheStrandsInRange) {
  const Strands in = straight_strands();
  const FilterResult r = filter_strands(in, {.key = FilterKey::kLength, .min = 3, .max = 6});
  EXPECT_EQ(r.num_kept, 4u);
  EXPECT_EQ(r.num_dropped, 6u);
  EXPECT_EQ(r.kept, (std::vector<std::uint32_t>{2, 3, 4, 5}));
  ASSERT_EQ(r.strands.num_strands(), 4u);
  for (std::size_t s = 0; s < 4; ++s) EXPECT_EQ(r.strands.strand_size(s), s + 4);  // lengths 3..6
  EXPECT_EQ(r.strands.thickness.size(), r.strands.num_points());

  const FilterResult inv =
      filter_strands(in, {.key = FilterKey::kLength, .min = 3, .max = 6, .invert = true});
  EXPECT_EQ(inv.num_kept, 6u);
  EXPECT_EQ(inv.num_dropped, 4u);

  const FilterResult seg = filter_strands(in, {.key = FilterKey::kNumSegments, .min = 8});
  EXPECT_EQ(seg.kept, (std::vector<std::uint32_t>{7, 8, 9}));
  const FilterResult pts = filter_strands(in, {.key = FilterKey::kNumPoints, .max = 3});
  EXPECT_EQ(pts.kept, (std::vector<std::uint32_t>{0, 1}));
}

TEST(FilterTest, TurningAngleAndCurvatureKeys) {
  Strands in;
  for (float deg : {10.f, 30.f, 60.f, 90.f, 120.f}) in.add_strand(bent(deg));
  const FilterResult r = filter_strands(in, {.key = FilterKey::kMaxTurningAngle, .max = 60.5});
  EXPECT_EQ(r.kept, (std::vector<std::uint32_t>{0, 1, 2}));
  // Unit segments: curvature = angle in radians.
  const FilterResult c =
      filter_strands(in, {.key = FilterKey::kMeanCurvature, .min = M_PI / 2 - 1e-6});
  EXPECT_EQ(c.kept, (std::vector<std::uint32_t>{3, 4}));
  const auto v = strand_key_values(in, FilterKey::kTurningAngleSum);
  EXPECT_NEAR(v[1], 30.0, 1e-4);
}

TEST(FilterTest, KeyNamesRoundTrip) {
  for (FilterKey k :
       {FilterKey::kLength, FilterKey::kNumPoints, FilterKey::kNumSegments,
        FilterKey::kMeanCurvature, FilterKey::kMaxCurvature, FilterKey::kMaxTurningAngle,
        FilterKey::kTurningAngleSum, FilterKey::kMinSegmentLength, FilterKey::kMaxSegmentLength})
    EXPECT_EQ(parse_filter_key(filter_key_name(k)), k);
  EXPECT_FALSE(parse_filter_key("colour").has_value());
}

TEST(FilterTest, BadBoundsThrow) {
  const Strands in = straight_strands();
  EXPECT_THROW(filter_strands(in, {.min = 5, .max = 4}), InvalidArgument);
  EXPECT_THROW(filter_strands(in, {.min = std::nan("")}), InvalidArgument);
  EXPECT_THROW(filter_strands(in, {.max = std::nan("")}), InvalidArgument);
}

TEST(FilterTest, StrandsWithExtent) {
  Strands s;
  const std::vector<Vec3f> line = {Vec3f(0, 0, 0), Vec3f(0, -1, 0)};
  const std::vector<Vec3f> still = {Vec3f(1, 1, 1), Vec3f(1, 1, 1), Vec3f(1, 1, 1)};
  const std::vector<Vec3f> late = {Vec3f(2, 2, 2), Vec3f(2, 2, 2), Vec3f(2, 3, 2)};
  const std::vector<Vec3f> single = {Vec3f(3, 3, 3)};
  for (const auto* p : {&line, &still, &late, &single}) s.add_strand(*p);
  EXPECT_EQ(strands_with_extent(s), (std::vector<bool>{true, false, true, false}));
  EXPECT_TRUE(strands_with_extent(Strands{}).empty());
}

}  // namespace
}  // namespace hairfab
