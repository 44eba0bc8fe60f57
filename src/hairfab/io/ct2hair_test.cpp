#include "hairfab/io/ct2hair.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/cyhair.h"
#include "hairfab/io/usc_data.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::put;

const std::string kSource = "fixture.bin";

IoError expect_io_error(const std::string& bytes, const std::string& needle) {
  return testing::expect_binary_io_error([](std::span<const char> b) { parse_ct2hair(b, kSource); }, bytes,
                                         kSource, needle);
}

// Helix strands in mm with what .bin keeps: positions and colors.
Strands fixture(std::size_t n = 6, std::size_t points = 7, std::uint64_t seed = 6) {
  Strands s = testing::make_helix_strands(n, points, seed, /*vary_counts=*/true);
  s.unit = LengthUnit::kMillimeter;
  s.thickness.clear();
  return s;
}

TEST(Ct2Hair, RoundTripIsBitExactWithColors) {
  const Strands s = fixture(30, 15);
  EXPECT_EQ(parse_ct2hair(as_span(serialize_ct2hair(s)), kSource), s);
}

TEST(Ct2Hair, RoundTripOfBareGeometryAndOddStrands) {
  Strands s = fixture();
  s.colors.clear();
  s.add_strand({});
  const std::vector<Vec3f> one{{1, 2, 3}};
  s.add_strand(one);
  Ct2HairExtras extras;
  const Strands back = parse_ct2hair(as_span(serialize_ct2hair(s)), kSource, &extras);
  EXPECT_EQ(back, s);
  ASSERT_EQ(extras.vectors.size(), s.num_points());
  EXPECT_EQ(extras.vectors[0], Vec3f::Zero());
  EXPECT_EQ(extras.labels.size(), s.num_points());
}

TEST(Ct2Hair, TangentsAreNotMistakenForColors) {
  Strands s = fixture(3, 5);
  s.colors.clear();
  std::string bytes = serialize_ct2hair(s);
  // Write unit tangents into floats 3..5 of every point, as save_bin_strands does.
  std::size_t at = 4, p = 0;
  for (std::size_t i = 0; i < s.num_strands(); ++i) {
    at += 4;
    for (std::size_t k = 0; k < s.strand_size(i); ++k, ++p, at += 28) {
      const std::size_t next = k + 1 < s.strand_size(i) ? k + 1 : k - 1;
      Vec3f t = (s.strand(i)[next] - s.strand(i)[k]).normalized();
      if (next < k) t = -t;
      std::memcpy(bytes.data() + at + 12, t.data(), 12);
      put(bytes, at + 24, 7.f);  // label
    }
  }
  Ct2HairExtras extras;
  const Strands back = parse_ct2hair(as_span(bytes), kSource, &extras);
  EXPECT_TRUE(back.colors.empty());
  EXPECT_EQ(back, s);
  ASSERT_EQ(extras.vectors.size(), s.num_points());
  EXPECT_NEAR(extras.vectors[1].norm(), 1.f, 1e-6f);
  EXPECT_EQ(extras.labels.back(), 7.f);
}

TEST(Ct2Hair, WriterConvertsToMillimetres) {
  Strands cm = fixture(2, 4);
  cm.unit = LengthUnit::kCentimeter;
  const Strands mm = parse_ct2hair(as_span(serialize_ct2hair(cm)), kSource);
  EXPECT_EQ(mm.unit, LengthUnit::kMillimeter);
  for (std::size_t p = 0; p < cm.num_points(); ++p)
    EXPECT_FLOAT_EQ(mm.points[p].x(), cm.points[p].x() * 10.f);
}

TEST(Ct2Hair, RejectsBadInput) {
  const std::string good = serialize_ct2hair(fixture(2, 4));
  expect_io_error("", "empty file");
  expect_io_error(good.substr(0, 3), "truncated");
  expect_io_error(good.substr(0, good.size() - 5), "remain");
  expect_io_error(good + "x", "trailing");
  std::string huge = good;
  put<std::int32_t>(huge, 0, 0x7fffffff);
  expect_io_error(huge, "count 2147483647");
  std::string negative = good;
  put<std::int32_t>(negative, 0, -1);
  EXPECT_EQ(*expect_io_error(negative, "negative strand count").where().byte_offset, 0u);
  std::string neg_points = good;
  put<std::int32_t>(neg_points, 4, -3);
  EXPECT_EQ(*expect_io_error(neg_points, "negative point count").where().byte_offset, 4u);
  std::string nan = good;
  const std::size_t s0 = parse_ct2hair(as_span(good), kSource).strand_size(0);
  const std::size_t at = 4 + 4 + 28 * s0 + 4 + 28 * 1;  // strand 1 point 1
  put(nan, at + 8, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(*expect_io_error(nan, "strand 1 point 1 is not finite").where().byte_offset, at);
}

TEST(Ct2Hair, MutatedInputIsSafe) {
  const std::string bytes = serialize_ct2hair(fixture(3, 4));
  auto parse = [](std::span<const char> b) { parse_ct2hair(b, kSource); };
  testing::expect_truncations_are_safe(as_span(bytes), parse);
  testing::expect_bit_flips_are_safe(as_span(bytes), parse);
}

TEST(Ct2HairRealFiles, Bangs100) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.bin");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("Bangs_100.bin"));
  Ct2HairExtras extras;
  const Strands s = parse_ct2hair(bytes, "Bangs_100.bin", &extras);
  EXPECT_EQ(s.num_strands(), 100u);
  EXPECT_EQ(s.num_points(), 1165u);
  EXPECT_EQ(s.unit, LengthUnit::kMillimeter);
  EXPECT_TRUE(s.colors.empty());  // saved without tangents: all extras zero
  for (std::size_t p = 0; p < extras.vectors.size(); ++p) {
    EXPECT_EQ(extras.vectors[p], Vec3f::Zero());
    EXPECT_EQ(extras.labels[p], 0.f);
  }
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(serialize_ct2hair(s), std::string(bytes.begin(), bytes.end()));
}

// The Bangs_100 capture in three formats holds the same numbers.
TEST(Ct2HairRealFiles, Bangs100AgreesAcrossDataHairAndBin) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.bin");
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.data");
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.hair");
  const Strands bin = parse_ct2hair(read_file_bytes(testing::shared_data("Bangs_100.bin")), "bin");
  const Strands data =
      parse_usc_data(read_file_bytes(testing::shared_data("Bangs_100.data")), "data");
  const Strands hair =
      parse_cyhair(read_file_bytes(testing::shared_data("Bangs_100.hair")), "hair");
  EXPECT_TRUE(testing::strands_match(bin, data, 0.f));
  EXPECT_TRUE(testing::strands_match(bin, hair, 0.f));
  EXPECT_TRUE(testing::strands_match(data, hair, 0.f));
}

}  // namespace
}  // namespace hairfab::io
