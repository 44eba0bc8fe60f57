#include "hairfab/io/tfx.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::put;

const std::string kSource = "fixture.tfx";

template <typename T>
T get(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}

IoError expect_io_error(const std::string& bytes, const std::string& needle) {
  return testing::expect_binary_io_error([](std::span<const char> b) { parse_tfx(b, kSource); }, bytes,
                                         kSource, needle);
}

// Uniform helix strands with what TressFX keeps: root UVs, one thickness per
// strand, RGB colors; no unit.
Strands fixture(std::size_t n = 5, std::size_t v = 8) {
  Strands s = testing::make_helix_strands(n, v, 4);
  s.unit = LengthUnit::kUnknown;
  for (std::size_t i = 0; i < n; ++i) {
    s.root_uv.emplace_back(0.1f * float(i), 1.f - 0.05f * float(i));
    for (std::size_t k = 0; k < v; ++k) s.thickness[i * v + k] = 0.5f + 0.1f * float(i);
  }
  return s;
}

TEST(Tfx, RoundTripIsBitExact) {
  const Strands s = fixture(40, 16);
  TfxFileInfo info;
  EXPECT_EQ(parse_tfx(as_span(serialize_tfx(s)), kSource, &info), s);
  EXPECT_EQ(info.layout, 4);
  EXPECT_EQ(info.version, 4.0f);
  EXPECT_EQ(info.immovable_vertices, 2);  // the default
  EXPECT_FALSE(info.has_vertex_uv);
}

TEST(Tfx, ImmovableVerticesOptionSetsW) {
  const Strands s = fixture(3, 4);
  for (int pinned : {0, 1, 3, 4}) {
    TfxFileInfo info;
    parse_tfx(as_span(serialize_tfx(s, {.immovable_vertices = pinned})), kSource, &info);
    EXPECT_EQ(info.immovable_vertices, pinned);
  }
  EXPECT_THROW(serialize_tfx(s, {.immovable_vertices = -1}), InvalidArgument);
  EXPECT_THROW(serialize_tfx(s, {.immovable_vertices = 65}), InvalidArgument);
  try {
    serialize_tfx(s, {.immovable_vertices = 65});
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "tfx.immovable_vertices must be in [0, 64], got 65");
  }
}

TEST(Tfx, GeometryOnlyWritesPositionsOnly) {
  Strands s = fixture(3, 4);
  s.root_uv.clear();
  s.thickness.clear();
  s.colors.clear();
  const std::string bytes = serialize_tfx(s);
  EXPECT_EQ(bytes.size(), 160u + 3 * 4 * 16);
  for (std::size_t at = 16; at < 32; at += 4) EXPECT_EQ(get<std::uint32_t>(bytes, at), 0u);
  EXPECT_EQ(parse_tfx(as_span(bytes), kSource), s);
}

TEST(Tfx, PerPointThicknessIsAveragedPerStrand) {
  Strands s = testing::make_helix_strands(2, 5);  // thickness falls along each strand
  const Strands back = parse_tfx(as_span(serialize_tfx(s)), kSource);
  ASSERT_EQ(back.thickness.size(), s.thickness.size());
  for (std::size_t i = 0; i < 2; ++i) {
    double mean = 0;
    for (std::size_t k = 0; k < 5; ++k) mean += s.thickness[i * 5 + k] / 5.0;
    for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(back.thickness[i * 5 + k], mean, 1e-7);
  }
  EXPECT_TRUE(testing::strands_match(back, s, 0.f));
}

TEST(Tfx, WriterNeedsUniformStrands) {
  const Strands s = testing::make_helix_strands(6, 8, 5, /*vary_counts=*/true);
  std::size_t first = 1;
  while (s.strand_size(first) == s.strand_size(0)) ++first;
  try {
    serialize_tfx(s);
    FAIL() << "non-uniform strands were written";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("strand " + std::to_string(first) + " has"),
              std::string::npos)
        << e.what();
  }
  Strands empty;
  EXPECT_EQ(parse_tfx(as_span(serialize_tfx(empty)), kSource), empty);
}

TEST(Tfx, ReadsTheVersion3Layout) {
  // TressFXFileObject: 296-byte header, float3 positions at verticesOffset,
  // per-strand thickness and UVs, no colors.
  const Strands s = fixture(3, 4);
  std::string bytes(296, '\0');
  put(bytes, 0, 3.0f);
  put<std::uint32_t>(bytes, 4, 3);
  put<std::uint32_t>(bytes, 8, 4);
  put<std::uint32_t>(bytes, 144, 296);                    // vertices
  put<std::uint32_t>(bytes, 148, 296 + 12 * 12);          // thickness
  put<std::uint32_t>(bytes, 152, 296 + 12 * 12 + 3 * 4);  // strand UVs
  for (const Vec3f& p : s.points) append_pod_array(bytes, p.data(), 3);
  for (std::size_t i = 0; i < 3; ++i) append_pod(bytes, s.thickness[i * 4]);
  for (const Vec2f& uv : s.root_uv) append_pod_array(bytes, uv.data(), 2);
  TfxFileInfo info;
  Strands back = parse_tfx(as_span(bytes), kSource, &info);
  EXPECT_EQ(info.layout, 3);
  EXPECT_EQ(info.immovable_vertices, 2);
  Strands expect = s;
  expect.colors.clear();
  EXPECT_EQ(back, expect);
  bytes[16] = 1;  // bothEndsImmovable: tips pinned too
  parse_tfx(as_span(bytes), kSource, &info);
  EXPECT_EQ(info.immovable_vertices, -1);
  testing::expect_truncations_are_safe(as_span(bytes),
                                       [](std::span<const char> b) { parse_tfx(b, kSource); });
}

TEST(Tfx, RejectsBadHeaders) {
  const std::string good = serialize_tfx(fixture());
  expect_io_error("", "empty file");
  std::string version = good;
  put(version, 0, 2.0f);
  EXPECT_EQ(*expect_io_error(version, "unsupported TressFX version").where().byte_offset, 0u);
  put(version, 0, std::numeric_limits<float>::quiet_NaN());
  expect_io_error(version, "unsupported TressFX version");
  expect_io_error(good.substr(0, 100), "header");
  std::string inside = good;
  put<std::uint32_t>(inside, 12, 8);
  EXPECT_EQ(*expect_io_error(inside, "inside the 160-byte header").where().byte_offset, 12u);
  std::string past = good;
  put<std::uint32_t>(past, 16, 0xfffffff0u);
  EXPECT_EQ(*expect_io_error(past, "strand UVs").where().byte_offset, 16u);
  std::string no_pos = good;
  put<std::uint32_t>(no_pos, 12, 0);
  expect_io_error(no_pos, "no vertex positions");
  std::string zero_v = good;
  put<std::uint32_t>(zero_v, 8, 0);
  expect_io_error(zero_v, "0 vertices");
  expect_io_error(good + std::string(8, '\0'), "trailing");
}

TEST(Tfx, RejectsAbsurdCounts) {
  const std::string good = serialize_tfx(fixture());
  std::string strands = good;
  put<std::uint32_t>(strands, 4, 0x7fffffff);
  expect_io_error(strands, "2147483647 strands");
  std::string both = good;
  put<std::uint32_t>(both, 4, 0xffffffffu);
  put<std::uint32_t>(both, 8, 0xffffffffu);
  expect_io_error(both, "exceed");
  std::string many = good;  // 2^28 x 8 points fit 32 bits but not the file
  put<std::uint32_t>(many, 4, 1u << 28);
  EXPECT_EQ(*expect_io_error(many, "truncated: vertex positions").where().byte_offset, 12u);
}

TEST(Tfx, RejectsNonFiniteValuesNamingThem) {
  const std::string good = serialize_tfx(fixture(3, 4));
  std::string point = good;
  put(point, 160 + (1 * 4 + 3) * 16 + 4, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(*expect_io_error(point, "strand 1 point 3 is not finite").where().byte_offset,
            160u + 7 * 16);
  std::string thick = good;
  put(thick, get<std::uint32_t>(good, 24) + 2 * 4, -0.5f);
  expect_io_error(thick, "thickness of strand 2");
  std::string uv = good;
  put(uv, get<std::uint32_t>(good, 16), std::numeric_limits<float>::infinity());
  expect_io_error(uv, "UV of strand 0");
}

TEST(Tfx, MutatedInputIsSafe) {
  const std::string bytes = serialize_tfx(fixture(2, 4));
  auto parse = [](std::span<const char> b) { parse_tfx(b, kSource); };
  testing::expect_truncations_are_safe(as_span(bytes), parse);
  testing::expect_bit_flips_are_safe(as_span(bytes), parse, 2000, 2);
}

void expect_unit_free_head(const Strands& s) {
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.unit, LengthUnit::kUnknown);
}

TEST(TfxRealFiles, Sintel) {
  HAIRFAB_REQUIRE_SHARED_DATA("sintel.tfx");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("sintel.tfx"));
  TfxFileInfo info;
  const Strands s = parse_tfx(bytes, "sintel.tfx", &info);
  EXPECT_EQ(s.num_strands(), 11400u);
  EXPECT_EQ(s.num_points(), 11400u * 16);
  EXPECT_EQ(info.layout, 4);
  EXPECT_EQ(info.immovable_vertices, 1);
  EXPECT_TRUE(s.root_uv.empty() && s.thickness.empty() && s.colors.empty());
  expect_unit_free_head(s);
  EXPECT_EQ(serialize_tfx(s, {.immovable_vertices = info.immovable_vertices}),
            std::string(bytes.begin(), bytes.end()));
}

TEST(TfxRealFiles, RatboyMohawk) {
  HAIRFAB_REQUIRE_SHARED_DATA("ratboy_mohawk.tfx");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("ratboy_mohawk.tfx"));
  TfxFileInfo info;
  const Strands s = parse_tfx(bytes, "ratboy_mohawk.tfx", &info);
  EXPECT_EQ(s.num_strands(), 2228u);
  EXPECT_EQ(s.num_points(), 2228u * 32);
  EXPECT_EQ(info.layout, 4);
  EXPECT_EQ(info.immovable_vertices, 2);
  ASSERT_EQ(s.root_uv.size(), 2228u);
  for (const Vec2f& uv : s.root_uv) {
    EXPECT_GE(uv.minCoeff(), 0.f);
    EXPECT_LE(uv.maxCoeff(), 1.f);
  }
  expect_unit_free_head(s);
  EXPECT_EQ(serialize_tfx(s, {.immovable_vertices = 2}), std::string(bytes.begin(), bytes.end()));
}

TEST(TfxRealFiles, TestHair1IsVersion3) {
  HAIRFAB_REQUIRE_SHARED_DATA("testhair1.tfx");
  const std::vector<char> bytes = read_file_bytes(testing::shared_data("testhair1.tfx"));
  TfxFileInfo info;
  const Strands s = parse_tfx(bytes, "testhair1.tfx", &info);
  EXPECT_EQ(info.layout, 3);
  EXPECT_EQ(info.version, 3.0f);
  EXPECT_EQ(s.num_strands(), 10027u);
  EXPECT_EQ(s.num_points(), 10027u * 4);
  expect_unit_free_head(s);
  // Written as version 4 it reads back point for point.
  EXPECT_TRUE(testing::strands_match(parse_tfx(as_span(serialize_tfx(s)), "v4"), s, 0.f));
}

}  // namespace
}  // namespace hairfab::io
