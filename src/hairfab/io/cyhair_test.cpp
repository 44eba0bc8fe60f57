#include "hairfab/io/cyhair.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::put;

const std::string kSource = "fixture.hair";

IoError expect_io_error(const std::string& bytes, const std::string& needle) {
  return testing::expect_binary_io_error([](std::span<const char> b) { parse_cyhair(b, kSource); }, bytes,
                                         kSource, needle);
}

// Helix strands with every attribute cyHair stores.
Strands fixture(std::size_t n = 6, std::size_t points = 7, std::uint64_t seed = 2) {
  Strands s = testing::make_helix_strands(n, points, seed, /*vary_counts=*/true);
  s.unit = LengthUnit::kUnknown;  // cyHair carries no unit
  for (std::size_t p = 0; p < s.num_points(); ++p)
    s.transparency.push_back(static_cast<float>(p % 5) / 5.f);
  return s;
}

TEST(CyHair, RoundTripIsBitExactWithAllAttributes) {
  const Strands s = fixture(30, 12);
  EXPECT_EQ(parse_cyhair(as_span(serialize_cyhair(s)), kSource), s);
}

TEST(CyHair, RoundTripOfBareGeometryAddsNoAttributes) {
  Strands s = fixture();
  s.thickness.clear();
  s.transparency.clear();
  s.colors.clear();
  const std::string bytes = serialize_cyhair(s);
  EXPECT_EQ(bytes.size(), 128 + 2 * s.num_strands() + 12 * s.num_points());
  EXPECT_EQ(parse_cyhair(as_span(bytes), kSource), s);
}

TEST(CyHair, SinglePointStrandsRoundTripButEmptyOnesCannotBeWritten) {
  Strands s;
  const std::vector<Vec3f> one{{1, 2, 3}}, two{{0, 0, 0}, {0, -1, 0}};
  s.add_strand(one);
  s.add_strand(two);
  EXPECT_EQ(parse_cyhair(as_span(serialize_cyhair(s)), kSource), s);
  s.add_strand({});
  try {
    serialize_cyhair(s);
    FAIL() << "an empty strand was written";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("strand 2"), std::string::npos) << e.what();
  }
}

TEST(CyHair, TooLongStrandCannotBeWritten) {
  Strands s;
  s.add_strand(std::vector<Vec3f>(65537, Vec3f(0, 0, 0)));
  EXPECT_THROW(serialize_cyhair(s), InvalidData);
}

TEST(CyHair, DefaultsFillAbsentArraysOnlyWhenSet) {
  Strands s = fixture(3, 4);
  s.thickness.clear();
  s.transparency.clear();
  s.colors.clear();
  std::string bytes = serialize_cyhair(s);
  // cyHairFile's own defaults (1, 0, white) mean "not set": no attributes.
  EXPECT_TRUE(parse_cyhair(as_span(bytes), kSource).colors.empty());
  put(bytes, 20, 0.25f);  // default thickness
  put(bytes, 24, 0.5f);   // default transparency
  put(bytes, 28, 0.1f);   // default color red
  const Strands filled = parse_cyhair(as_span(bytes), kSource);
  ASSERT_EQ(filled.thickness.size(), s.num_points());
  ASSERT_EQ(filled.transparency.size(), s.num_points());
  ASSERT_EQ(filled.colors.size(), s.num_points());
  EXPECT_EQ(filled.thickness.back(), 0.25f);
  EXPECT_EQ(filled.transparency.front(), 0.5f);
  EXPECT_EQ(filled.colors[1], Vec3f(0.1f, 1.f, 1.f));
  put(bytes, 20, std::numeric_limits<float>::quiet_NaN());
  expect_io_error(bytes, "default thickness");
}

TEST(CyHair, DefaultSegmentCountWithoutSegmentsArray) {
  // Hand-made: 3 hairs of default 2 segments, points only.
  std::string bytes = serialize_cyhair(testing::make_helix_strands(3, 3));
  Strands expect = parse_cyhair(as_span(bytes), kSource);
  std::string no_seg = bytes.substr(0, 128) + bytes.substr(128 + 6, 3 * 3 * 12);
  put<std::uint32_t>(no_seg, 12, 2);  // points only
  put<std::uint32_t>(no_seg, 16, 2);  // default segments
  expect.thickness.clear();
  expect.colors.clear();
  EXPECT_EQ(parse_cyhair(as_span(no_seg), kSource), expect);
  put<std::uint32_t>(no_seg, 16, 3);  // 3 x 4 != 9 points
  EXPECT_EQ(*expect_io_error(no_seg, "default segments").where().byte_offset, 16u);
}

TEST(CyHair, RejectsBadHeaders) {
  const std::string good = serialize_cyhair(fixture());
  expect_io_error("", "empty file");
  expect_io_error("HAI", "cyHair header");
  std::string sig = good;
  sig[0] = 'h';
  expect_io_error(sig, "signature");
  std::string bits = good;
  put<std::uint32_t>(bits, 12, 0x23);
  EXPECT_EQ(*expect_io_error(bits, "unknown bits").where().byte_offset, 12u);
  std::string no_points = good;
  put<std::uint32_t>(no_points, 12, 1);
  expect_io_error(no_points, "no point array");
  expect_io_error(good + "zz", "trailing");
  expect_io_error(good.substr(0, good.size() - 3), "truncated");
}

TEST(CyHair, RejectsAbsurdCountsBeforeAllocating) {
  const std::string good = serialize_cyhair(fixture());
  std::string hairs = good;
  put<std::uint32_t>(hairs, 4, 0x7fffffff);
  EXPECT_EQ(*expect_io_error(hairs, "2147483647 hairs").where().byte_offset, 4u);
  std::string points = good;
  put<std::uint32_t>(points, 8, 0xffffffff);
  expect_io_error(points, "4294967295 points");
}

TEST(CyHair, RejectsSegmentsThatDoNotAddUp) {
  std::string bytes = serialize_cyhair(fixture());
  put<std::uint16_t>(bytes, 128, 1);  // hair 0 loses points
  EXPECT_EQ(*expect_io_error(bytes, "add up").where().byte_offset, 128u);
  put<std::uint16_t>(bytes, 128, 60000);
  expect_io_error(bytes, "add up");
}

TEST(CyHair, RejectsNonFiniteValuesNamingThePoint) {
  Strands s;
  const std::vector<Vec3f> a{{0, 0, 0}, {0, -1, 0}}, b{{1, 0, 0}, {1, -1, 0}, {1, -2, 0}};
  s.add_strand(a);
  s.add_strand(b);
  s.thickness.assign(5, 0.1f);
  std::string bytes = serialize_cyhair(s);
  const std::size_t points_at = 128 + 4;
  std::string nan_point = bytes;
  put(nan_point, points_at + 3 * 12 + 8, std::numeric_limits<float>::infinity());
  EXPECT_EQ(*expect_io_error(nan_point, "strand 1 point 1 is not finite").where().byte_offset,
            points_at + 3 * 12);
  std::string neg_thick = bytes;
  put(neg_thick, points_at + 5 * 12 + 4 * 4, -1.f);
  expect_io_error(neg_thick, "thickness of strand 1 point 2");
}

TEST(CyHair, MutatedInputIsSafe) {
  const std::string bytes = serialize_cyhair(fixture(3, 4));
  auto parse = [](std::span<const char> b) { parse_cyhair(b, kSource); };
  testing::expect_truncations_are_safe(as_span(bytes), parse);
  testing::expect_bit_flips_are_safe(as_span(bytes), parse, 2000, 2);
}

TEST(CyHairRealFiles, Bangs100) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.hair");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("Bangs_100.hair"));
  const Strands s = parse_cyhair(bytes, "Bangs_100.hair");
  EXPECT_EQ(s.num_strands(), 100u);
  EXPECT_EQ(s.num_points(), 1165u);
  EXPECT_TRUE(s.thickness.empty() && s.transparency.empty() && s.colors.empty());
  EXPECT_NO_THROW(s.validate());
  // Flags 3 (segments + points) with cyHairFile's defaults: our writer's bytes.
  EXPECT_EQ(serialize_cyhair(s), std::string(bytes.begin(), bytes.end()));
}

}  // namespace
}  // namespace hairfab::io
