#include "hairfab/io/tfx_ascii.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>

#include "hairfab/io/strand_io.h"
#include "hairfab/io/tfx.h"
#include "hairfab/io/tfx_follow_hairs.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"

namespace hairfab::io {
namespace {

using testing::as_span;

const std::string kSource = "fixture.tfx";

std::string number(float v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// The 2.0 header as AMD's exporter writes it (identity transform unless given).
std::string header_v2(const std::string& transform = "scale 1.0\nrotation 0 0 0\ntranslation 0 0 0\n",
                      int follow = 4, float radius = 0.5f) {
  return "version 2.0\n" + transform +
         "bothEndsImmovable 0\nmaxNumVerticesInStrand 32\nnumFollowHairsPerGuideHair " +
         std::to_string(follow) + "\nmaxRadiusAroundGuideHair " + number(radius) + "\n";
}

// numStrands, "is sorted 1" and the strand blocks of `s` (texcoord from root_uv).
std::string strand_blocks(const Strands& s) {
  std::string out = "numStrands " + std::to_string(s.num_strands()) + "\nis sorted 1\n";
  for (std::size_t i = 0; i < s.num_strands(); ++i) {
    out += "strand " + std::to_string(i) + " numVerts " + std::to_string(s.strand_size(i));
    if (!s.root_uv.empty())
      out += " texcoord " + number(s.root_uv[i].x()) + " " + number(s.root_uv[i].y());
    out += "\n";
    for (const Vec3f& p : s.strand(i))
      out += number(p.x()) + " " + number(p.y()) + " " + number(p.z()) + "\n";
  }
  return out;
}

// Guides as TressFX files hold them: geometry, root UVs, no unit.
Strands guides(std::size_t n = 3, std::size_t v = 5) {
  Strands s = testing::make_helix_strands(n, v, 3);
  s.thickness.clear();
  s.colors.clear();
  s.unit = LengthUnit::kUnknown;
  for (std::size_t i = 0; i < n; ++i) s.root_uv.emplace_back(0.25f * float(i), 0.5f);
  return s;
}

Strands parse(const std::string& text, const TfxAsciiReadOptions& options = {},
              TfxAsciiInfo* info = nullptr) {
  return parse_tfx_ascii(as_span(text), kSource, options, info);
}

// Every failure of this text parser is an IoError naming the file and a line.
void expect_text_io_error(const std::string& text, const std::string& needle,
                          const TfxAsciiReadOptions& options = {}) {
  try {
    parse(text, options);
    ADD_FAILURE() << "no IoError for a case expecting '" << needle << "'";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.path(), kSource);
    EXPECT_TRUE(e.where().line.has_value()) << what;
    EXPECT_NE(what.find(kSource + ":" + std::to_string(e.where().line.value_or(0)) + ": "),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(TfxAscii, ReadsVersion2Exactly) {
  const Strands g = guides();
  TfxAsciiInfo info;
  const Strands back = parse(header_v2() + strand_blocks(g), {}, &info);
  EXPECT_EQ(back, g);  // shortest decimals read back bit for bit
  EXPECT_EQ(info.version, 2.0f);
  EXPECT_EQ(info.guide_strands, 3u);
  EXPECT_EQ(info.follow_hairs_per_guide, 4);
  EXPECT_EQ(info.max_vertices_in_strand, 32);
  EXPECT_EQ(info.strands_grown, 0u);
}

TEST(TfxAscii, ReadsTressFx1FilesWithoutAVersionOrTexcoords) {
  Strands g = guides();
  g.root_uv.clear();
  TfxAsciiInfo info;
  EXPECT_EQ(parse(strand_blocks(g), {}, &info), g);
  EXPECT_EQ(info.version, 0.f);
  EXPECT_EQ(info.max_radius_around_guide, 0.5f);  // AssetConverter's default
  // version 1.0 then numStrands; CRLF line endings, tabs and blank lines.
  std::string text = "version 1.0\n\n" + strand_blocks(g);
  text.replace(text.find("numStrands "), 11, "numStrands\t ");
  for (std::size_t at = 0; (at = text.find('\n', at)) != std::string::npos; at += 2)
    text.replace(at, 1, "\r\n");
  EXPECT_EQ(parse(text), g);
}

TEST(TfxAscii, AcceptsTheCommaSeparatedConverterOutput) {
  // As FibermeshCurve2TressFX writes: "x, y, z" and a texcoord "0.000000 000000".
  const std::string text = header_v2() +
                           "numStrands 1\nis sorted 1\nstrand 0 numVerts 2 texcoord 0.000000 000000\n"
                           "-7.5, 21.25, 52.5\n-8, 24.75, 57\n";
  const Strands s = parse(text);
  ASSERT_EQ(s.num_points(), 2u);
  EXPECT_EQ(s.points[0], Vec3f(-7.5f, 21.25f, 52.5f));
  EXPECT_EQ(s.root_uv[0], Vec2f(0, 0));
}

// DirectXMath's row-vector matrices, written out from its documentation:
// XMMatrixRotationX(a) has rows (1 0 0), (0 c s), (0 -s c), and
// XMMatrixRotationRollPitchYaw(p, y, r) = RotationZ(r) * RotationX(p) * RotationY(y)
// (roll first), applied as v' = v M.
Eigen::Matrix3d directx_roll_pitch_yaw(double pitch, double yaw, double roll) {
  auto rx = [](double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
    return m;
  };
  auto ry = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
    return m;
  };
  auto rz = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  return rz(roll) * rx(pitch) * ry(yaw);
}

TEST(TfxAscii, AppliesScaleRotationTranslationAsTressFxDoes) {
  const Strands g = guides(4, 6);
  const float pitch = 0.3f, yaw = -1.1f, roll = 0.7f;
  const std::string transform = "scale 2.5\nrotation " + number(pitch) + " " + number(yaw) + " " +
                                number(roll) + "\ntranslation 1 -2 3\n";
  const Strands back = parse(header_v2(transform) + strand_blocks(g));
  const Eigen::Matrix3d m = directx_roll_pitch_yaw(pitch, yaw, roll);
  ASSERT_EQ(back.num_points(), g.num_points());
  for (std::size_t i = 0; i < g.num_points(); ++i) {
    const Eigen::RowVector3d v = 2.5 * g.points[i].cast<double>().transpose();
    const Eigen::RowVector3d expect = v * m + Eigen::RowVector3d(1, -2, 3);
    EXPECT_LT((back.points[i].cast<double>() - expect.transpose()).norm(), 1e-5) << i;
  }
  // Quarter turns pin the order: pitch then yaw takes +y to +x (yaw first would give +z).
  const std::string one = "numStrands 1\nstrand 0 numVerts 1\n0 1 0\n";
  auto turned = [&](const std::string& rotation) {
    return parse("version 2.0\nrotation " + rotation + "\n" + one).points[0];
  };
  const std::string q = number(float(M_PI / 2));
  EXPECT_TRUE(turned(q + " " + q + " 0").isApprox(Vec3f(1, 0, 0), 1e-6f)) << turned(q + " " + q + " 0");
  // Roll comes first: +x rolls to +y, then pitch takes +y to +z.
  const std::string x_axis = "numStrands 1\nstrand 0 numVerts 1\n1 0 0\n";
  EXPECT_TRUE(parse("version 2.0\nrotation " + q + " 0 " + q + "\n" + x_axis)
                  .points[0]
                  .isApprox(Vec3f(0, 0, 1), 1e-6f));
}

TEST(TfxAscii, GrowsFollowHairsAroundEachGuide) {
  const Strands g = guides(3, 8);
  const std::string text = header_v2("", /*follow=*/5, /*radius=*/0.2f) + strand_blocks(g);
  TfxAsciiInfo info;
  const Strands grown = parse(text, {.grow_follow_hairs = true}, &info);
  ASSERT_EQ(grown.num_strands(), 3u * 6);
  EXPECT_EQ(info.strands_grown, 15u);
  EXPECT_NO_THROW(grown.validate());
  for (std::size_t i = 0; i < 3; ++i) {
    const auto guide = g.strand(i);
    const Vec3f tangent = (guide[1] - guide[0]).normalized();
    EXPECT_TRUE(std::equal(guide.begin(), guide.end(), grown.strand(i * 6).begin()));  // TressFX's layout
    for (std::size_t j = 1; j <= 5; ++j) {
      const auto follow = grown.strand(i * 6 + j);
      ASSERT_EQ(follow.size(), guide.size());
      EXPECT_EQ(grown.root_uv[i * 6 + j], g.root_uv[i]);
      const Vec3f offset = follow[0] - guide[0];
      EXPECT_NEAR(offset.dot(tangent), 0.f, 1e-6f);  // perpendicular to the root tangent
      EXPECT_GT(offset.norm(), 0.f);
      EXPECT_LE(offset.norm(), 0.2f * std::sqrt(2.f) + 1e-6f);  // within the square of half-width r
      for (std::size_t k = 0; k < follow.size(); ++k) {  // fanning out by 1 + 5 k / n
        const Vec3f expect = guide[k] + offset * (1.f + 5.f * float(k) / float(guide.size()));
        EXPECT_LT((follow[k] - expect).norm(), 1e-5f);
      }
    }
  }
  // Deterministic for a seed, different for another.
  EXPECT_EQ(parse(text, {.grow_follow_hairs = true}), grown);
  EXPECT_NE(parse(text, {.grow_follow_hairs = true, .seed = 2}), grown);
  // Without the option: the guides only.
  EXPECT_EQ(parse(text).num_strands(), 3u);
}

TEST(TfxAscii, FollowHairsSkipGuidesWithoutARootDirection) {
  Strands s;
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0)});
  s.add_strand(std::vector<Vec3f>{Vec3f(1, 1, 1), Vec3f(1, 1, 1)});
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(0, 1, 0)});
  const Strands out = grow_tfx_follow_hairs(s, {.per_guide = 2});
  EXPECT_EQ(out.num_strands(), 1u + 1u + 3u);
  EXPECT_THROW(grow_tfx_follow_hairs(s, {.per_guide = 257}), InvalidArgument);
  EXPECT_THROW(grow_tfx_follow_hairs(s, {.max_radius = NAN}), InvalidArgument);
  EXPECT_THROW(parse("numStrands 0\n", {.tip_separation = -1}), InvalidArgument);
}

TEST(TfxAscii, DispatchTellsTextFromBinary) {
  const Strands g = guides();
  const std::string text = header_v2() + strand_blocks(g);
  EXPECT_TRUE(is_tfx_ascii(as_span(text)));
  EXPECT_TRUE(is_tfx_ascii(as_span(std::string("\n  numStrands 0\n"))));
  const std::string binary = serialize_tfx(g);
  EXPECT_FALSE(is_tfx_ascii(as_span(binary)));
  EXPECT_EQ(parse_strands(as_span(text), StrandFormat::kTfx, kSource), g);
  EXPECT_EQ(parse_strands(as_span(binary), StrandFormat::kTfx, kSource), g);
  // From a file, with the follow hairs option passed through.
  testing::TempDir dir;
  write_bytes_atomically(dir / "guides.tfx", header_v2("", 2) + strand_blocks(g));
  EXPECT_EQ(read_strands(dir / "guides.tfx").num_strands(), 3u);
  EXPECT_EQ(read_strands(dir / "guides.tfx", std::nullopt, {.tfx_ascii = {.grow_follow_hairs = true}})
                .num_strands(),
            9u);
}

TEST(TfxAscii, ErrorsNameTheFileAndLine) {
  const std::string head = header_v2();
  const std::string one = "numStrands 1\nstrand 0 numVerts 2\n0 0 0\n1 1 1\n";
  expect_text_io_error("", "empty file");
  expect_text_io_error("\n\n", "empty file");
  expect_text_io_error("version 4.0\n" + one, "unsupported TressFX text version");
  expect_text_io_error("version two\n" + one, "expected a number for version");
  expect_text_io_error("version 2.0\n", "ends after the version");
  expect_text_io_error("version 2.0\nscale 1\n", "ends in the header");
  expect_text_io_error("version 2.0\nhairColor 1 0 0\n" + one, "unknown header key 'hairColor'");
  expect_text_io_error("version 2.0\nscale 1\nscale 2\n" + one, "appears twice");
  expect_text_io_error("version 2.0\nscale 0\n" + one, "scale 0.0");
  expect_text_io_error("version 2.0\nscale nan\n" + one, "scale 'nan' is not finite");
  expect_text_io_error("version 2.0\nrotation 0 0\n" + one, "expected rotation angle");
  expect_text_io_error("version 2.0\ntranslation 0 0 0 0\n" + one, "unexpected '0'");
  expect_text_io_error("version 2.0\nnumFollowHairsPerGuideHair -1\n" + one, "outside [0,");
  expect_text_io_error("version 2.0\nmaxRadiusAroundGuideHair -1\n" + one, "must be >= 0");
  expect_text_io_error(head + "numStrands -1\n", "numStrands -1 is outside");
  expect_text_io_error(head + "numStrands 1e12\n", "expected an integer for numStrands");
  expect_text_io_error(head + "numStrands 1000000000000\n", "numStrands 1000000000000 is outside");
  expect_text_io_error(head + "numStrands 4000000000\nstrand 0 numVerts 1\n0 0 0\n",
                       "ends after 1 of the 4000000000 strands");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts -1\n", "numVerts -1 is outside");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 99999999999\n", "is outside");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 4000000000\n0 0 0\n",
                       "ends in strand 0 after 1 of its 4000000000 points");
  expect_text_io_error(head + "numStrands 2\nstrand 0 numVerts 3\n0 0 0\nstrand 1 numVerts 1\n0 0 0\n",
                       "strand 0 has 1 points, but its numVerts says 3");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 1\n0 0 0 0\n", "unexpected '0'");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 1\n0 0\n", "expected z");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 1\n0 nan 0\n",
                       "strand 0 point 0 is not finite");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 1\n-1.#INF 0 0\n",
                       "expected a number for x, got '-1.#INF'");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 1\n1e39 0 0\n", "not finite");
  expect_text_io_error(head + "numStrands 1\nhair 0 numVerts 1\n0 0 0\n", "expected 'strand 0");
  expect_text_io_error(head + "numStrands 1\nstrand 0 nVerts 1\n0 0 0\n", "expected 'numVerts'");
  expect_text_io_error(head + "numStrands 1\nstrand 0 numVerts 1 uv 0 0\n0 0 0\n",
                       "expected 'texcoord u v'");
  expect_text_io_error(head + "numStrands 2\nstrand 0 numVerts 1 texcoord 0 0\n0 0 0\n"
                              "strand 1 numVerts 1\n0 0 0\n",
                       "strand 1 has no texcoord but strand 0 has one");
  expect_text_io_error(head + one + "strand 1 numVerts 1\n0 0 0\n", "unexpected 'strand' after the last");
  expect_text_io_error(head + "numStrands 1\nis sorted yes\n", "expected an integer for is sorted");
  expect_text_io_error("version 2.0\nscale 3e38\ntranslation 3e38 0 0\n" + one,
                       "not finite after the header");
  expect_text_io_error("version 2.0\nmaxRadiusAroundGuideHair 3e38\n" + one,
                       "not finite after the header", {.grow_follow_hairs = true});
}

TEST(TfxAscii, AbsurdFollowHairCountsAreRefusedOnlyWhenGrowing) {
  const std::string text = header_v2("", /*follow=*/1000000000) + strand_blocks(guides());
  EXPECT_EQ(parse(text).num_strands(), 3u);
  expect_text_io_error(text, "numFollowHairsPerGuideHair 1000000000 exceeds 256",
                       {.grow_follow_hairs = true});
}

// Truncation at every byte and random bit flips: every failure is an IoError
// naming the file and a line (never a crash, a hang or another exception).
void expect_mutations_give_line_errors(const std::string& text, const TfxAsciiReadOptions& options) {
  auto check = [&](std::span<const char> b) {
    try {
      parse_tfx_ascii(b, kSource, options);
    } catch (const IoError& e) {
      if (e.path() != kSource || !e.where().line) ADD_FAILURE() << "error without a line: " << e.what();
    }
  };
  const auto bytes = as_span(text);
  for (std::size_t n = 0; n <= bytes.size(); ++n) check(bytes.first(n));
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string m = text;
    for (int f = 0; f < 3; ++f) {
      const std::size_t at = rng() % m.size();
      m[at] = static_cast<char>(m[at] ^ (1 << (rng() % 8)));
    }
    check(as_span(m));
  }
}

TEST(TfxAscii, MutatedInputGivesLineErrors) {
  const std::string text = header_v2("scale 1.5\nrotation 0.1 0.2 0.3\ntranslation 1 2 3\n", 3, 0.4f) +
                           strand_blocks(guides(3, 4));
  expect_mutations_give_line_errors(text, {});
  expect_mutations_give_line_errors(text, {.grow_follow_hairs = true});
  // The generic drivers too (truncation at every byte, bit flips).
  auto any = [](std::span<const char> b) { parse_tfx_ascii(b, kSource, {.grow_follow_hairs = true}); };
  testing::expect_truncations_are_safe(as_span(text), any);
  testing::expect_bit_flips_are_safe(as_span(text), any, 1000, 2);
}

}  // namespace
}  // namespace hairfab::io
