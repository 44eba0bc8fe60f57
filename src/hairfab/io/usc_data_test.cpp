#include "hairfab/io/usc_data.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::put;

const std::string kSource = "fixture.data";

Strands geometry_only(Strands s) {
  s.thickness.clear();
  s.transparency.clear();
  s.colors.clear();
  s.root_uv.clear();
  return s;
}

// Parses and expects an IoError naming the fixture, a byte offset and `needle`.
IoError expect_io_error(const std::string& bytes, const std::string& needle) {
  return testing::expect_binary_io_error([](std::span<const char> b) { parse_usc_data(b, kSource); }, bytes,
                                         kSource, needle);
}

TEST(UscData, RoundTripIsBitExact) {
  const Strands s = testing::make_helix_strands(25, 14, 3, /*vary_counts=*/true);
  const Strands back = parse_usc_data(as_span(serialize_usc_data(s)), kSource);
  EXPECT_EQ(back, geometry_only(s));  // the format keeps geometry only, in cm
  EXPECT_EQ(back.unit, LengthUnit::kCentimeter);
}

TEST(UscData, KeepsEmptyAndSinglePointStrands) {
  Strands s;
  s.unit = LengthUnit::kCentimeter;
  const std::vector<Vec3f> one{{1, 2, 3}}, three{{0, 0, 0}, {0, -1, 0}, {0, -2, 0.5f}};
  s.add_strand(one);
  s.add_strand({});
  s.add_strand(three);
  const Strands back = parse_usc_data(as_span(serialize_usc_data(s)), kSource);
  EXPECT_EQ(back, s);
  EXPECT_EQ(back.strand_size(1), 0u);
}

TEST(UscData, EmptyStrandSetRoundTrips) {
  Strands s;
  s.unit = LengthUnit::kCentimeter;
  const std::string bytes = serialize_usc_data(s);
  EXPECT_EQ(bytes.size(), 4u);
  EXPECT_EQ(parse_usc_data(as_span(bytes), kSource), s);
}

TEST(UscData, WriterConvertsToCentimetres) {
  Strands mm = geometry_only(testing::make_helix_strands(3, 5));
  mm.unit = LengthUnit::kMillimeter;
  const Strands cm = parse_usc_data(as_span(serialize_usc_data(mm)), kSource);
  ASSERT_EQ(cm.num_points(), mm.num_points());
  for (std::size_t p = 0; p < mm.num_points(); ++p)
    EXPECT_FLOAT_EQ(cm.points[p].y(), mm.points[p].y() * 0.1f);
  Strands unknown = mm;
  unknown.unit = LengthUnit::kUnknown;  // written unchanged
  EXPECT_TRUE(testing::strands_match(parse_usc_data(as_span(serialize_usc_data(unknown)), kSource),
                                     unknown, 0.f));
}

TEST(UscData, RejectsEmptyTruncatedAndTrailing) {
  expect_io_error("", "empty file");
  const std::string good = serialize_usc_data(testing::make_helix_strands(2, 4));
  expect_io_error(good.substr(0, good.size() - 1), "remain");
  expect_io_error(good + "x", "trailing");
}

TEST(UscData, RejectsAbsurdAndNegativeCounts) {
  std::string bytes = serialize_usc_data(testing::make_helix_strands(2, 4));
  std::string huge = bytes;
  put<std::int32_t>(huge, 0, 0x7fffffff);
  expect_io_error(huge, "count 2147483647");
  std::string negative = bytes;
  put<std::int32_t>(negative, 0, -5);
  EXPECT_EQ(*expect_io_error(negative, "negative strand count").where().byte_offset, 0u);
  std::string neg_points = bytes;
  put<std::int32_t>(neg_points, 4, -1);
  EXPECT_EQ(*expect_io_error(neg_points, "negative point count").where().byte_offset, 4u);
  std::string huge_points = bytes;
  put<std::int32_t>(huge_points, 4, 0x7fffffff);
  expect_io_error(huge_points, "points of strand 0");
}

TEST(UscData, RejectsNonFinitePointNamingIt) {
  std::string bytes = serialize_usc_data(testing::make_helix_strands(2, 4));
  // strand 1 point 2, y coordinate: 4 + (4 + 48) + 4 + 2 * 12 + 4
  const std::size_t at = 4 + (4 + 4 * 12) + 4 + 2 * 12;
  put(bytes, at + 4, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(*expect_io_error(bytes, "strand 1 point 2 is not finite").where().byte_offset, at);
  put(bytes, at + 4, std::numeric_limits<float>::infinity());
  expect_io_error(bytes, "strand 1 point 2");
}

TEST(UscData, MutatedInputIsSafe) {
  const std::string bytes = serialize_usc_data(testing::make_helix_strands(4, 5, 9, true));
  auto parse = [](std::span<const char> b) { parse_usc_data(b, kSource); };
  testing::expect_truncations_are_safe(as_span(bytes), parse);
  testing::expect_bit_flips_are_safe(as_span(bytes), parse);
}

TEST(UscDataRealFiles, Bangs100) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.data");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("Bangs_100.data"));
  const Strands s = parse_usc_data(bytes, "Bangs_100.data");
  EXPECT_EQ(s.num_strands(), 100u);
  EXPECT_EQ(s.num_points(), 1165u);
  EXPECT_EQ(s.unit, LengthUnit::kCentimeter);
  EXPECT_NO_THROW(s.validate());
  const std::string again = serialize_usc_data(s);
  EXPECT_EQ(again, std::string(bytes.begin(), bytes.end()));
}

TEST(UscDataRealFiles, Harolongo) {
  HAIRFAB_REQUIRE_SHARED_DATA("harolongo.data");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("harolongo.data"));
  const Strands s = parse_usc_data(bytes, "harolongo.data");
  EXPECT_EQ(s.num_strands(), 7905u);
  EXPECT_NO_THROW(s.validate({.allow_empty_strands = true}));
  // A head of hair in centimetres: tens of cm across, not metres or microns.
  Vec3f lo = s.points[0], hi = s.points[0];
  for (const Vec3f& p : s.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const float extent = (hi - lo).maxCoeff();
  EXPECT_GT(extent, 10.f);
  EXPECT_LT(extent, 100.f);
  EXPECT_EQ(serialize_usc_data(s), std::string(bytes.begin(), bytes.end()));
}

}  // namespace
}  // namespace hairfab::io
