#include "hairfab/io/ply_strands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/ply.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

std::span<const char> as_bytes(const std::string& s) { return testing::as_span(s); }

// Helix strands whose colors are exact multiples of 1/255 (PLY stores uchar
// colors), with every attribute the layout can carry.
Strands make_fixture(std::size_t strands = 6, std::size_t points = 9) {
  Strands s = testing::make_helix_strands(strands, points, 5, /*vary_counts=*/true);
  for (Vec3f& c : s.colors)
    for (int k = 0; k < 3; ++k) c[k] = std::round(c[k] * 255.f) / 255.f;
  s.transparency.resize(s.num_points());
  for (std::size_t i = 0; i < s.num_points(); ++i) s.transparency[i] = 0.1f + 0.013f * float(i);
  for (std::size_t i = 0; i < s.num_strands(); ++i) s.root_uv.emplace_back(0.1f * float(i), 1.f / 3.f);
  return s;
}

std::vector<char> read_shared(const std::string& name) {
  return read_file_bytes(testing::shared_data(name));
}

TEST(PlyStrands, BinaryRoundTripIsBitExact) {
  Strands s = make_fixture();
  ASSERT_EQ(s.unit, LengthUnit::kCentimeter);
  std::string bytes = serialize_ply_strands(s, /*ascii=*/false);
  Strands back = parse_ply_strands(as_bytes(bytes), "rt.ply");
  EXPECT_TRUE(back == s);
  EXPECT_TRUE(testing::strands_match(back, s, 0.f));
}

TEST(PlyStrands, AsciiRoundTripIsExact) {
  Strands s = make_fixture();
  std::string bytes = serialize_ply_strands(s, /*ascii=*/true);
  EXPECT_EQ(bytes.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  Strands back = parse_ply_strands(as_bytes(bytes), "rt.ply");
  EXPECT_TRUE(back == s);
}

TEST(PlyStrands, ColorsAreQuantizedToUchar) {
  Strands s = testing::make_helix_strands(3, 5, 9);
  Strands back = parse_ply_strands(as_bytes(serialize_ply_strands(s, false)), "q.ply");
  ASSERT_EQ(back.colors.size(), s.colors.size());
  for (std::size_t i = 0; i < s.colors.size(); ++i)
    EXPECT_LE((back.colors[i] - s.colors[i]).cwiseAbs().maxCoeff(), 0.5f / 255.f + 1e-6f);
  EXPECT_EQ(back.points, s.points);
  EXPECT_EQ(back.thickness, s.thickness);
}

TEST(PlyStrands, WithoutOptionalAttributes) {
  Strands s = testing::make_helix_strands(4, 6, 2);
  s.colors.clear();
  s.thickness.clear();
  s.unit = LengthUnit::kUnknown;
  std::string bytes = serialize_ply_strands(s, false);
  EXPECT_EQ(bytes.find("red"), std::string::npos);
  EXPECT_TRUE(parse_ply_strands(as_bytes(bytes), "plain.ply") == s);
  Strands empty;
  EXPECT_TRUE(parse_ply_strands(as_bytes(serialize_ply_strands(empty, true)), "e.ply") == empty);
  Strands single;
  std::vector<Vec3f> one = {Vec3f(1, 2, 3)};
  single.add_strand(one);
  EXPECT_TRUE(parse_ply_strands(as_bytes(serialize_ply_strands(single, false)), "1.ply") == single);
}

TEST(PlyStrands, WriterRejectsEmptyStrands) {
  Strands s = testing::make_helix_strands(2, 4);
  s.colors.clear();
  s.thickness.clear();
  s.offsets.push_back(s.offsets.back());  // an empty third strand
  EXPECT_THROW(serialize_ply_strands(s, false), InvalidData);
}

TEST(PlyStrands, HeaderFollowsTheHairutilLayout) {
  std::string bytes = serialize_ply_strands(testing::make_helix_strands(2, 3), false);
  std::string header = bytes.substr(0, bytes.find("end_header"));
  for (const char* line :
       {"element vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
        "property uchar red\nproperty uchar green\nproperty uchar blue\n",
        "element strand 2\nproperty ushort nsegs\n",
        "element edge 4\nproperty int vertex1\nproperty int vertex2\n"})
    EXPECT_NE(header.find(line), std::string::npos) << line << "\nin\n" << header;
}

TEST(PlyStrands, RealBangsAsciiAndBinaryAgree) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100_ascii.ply");
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100_binary.ply");
  std::vector<char> a = read_shared("Bangs_100_ascii.ply");
  std::vector<char> b = read_shared("Bangs_100_binary.ply");
  Strands sa = parse_ply_strands(a, "Bangs_100_ascii.ply");
  Strands sb = parse_ply_strands(b, "Bangs_100_binary.ply");
  EXPECT_EQ(sa.num_strands(), 100u);
  EXPECT_EQ(sa.num_points(), 1165u);
  EXPECT_TRUE(testing::strands_match(sa, sb, 0.f));
  EXPECT_EQ(sa.points, sb.points);  // bit for bit: hapPLY's ascii has 9 digits
  EXPECT_EQ(sa.offsets, sb.offsets);
  // The colors differ: hairutil picks a random color per strand on each save.
  ASSERT_EQ(sa.colors.size(), 1165u);
  ASSERT_EQ(sb.colors.size(), 1165u);
  EXPECT_TRUE(sa.thickness.empty());
  EXPECT_NO_THROW(sa.validate());
  // Colors are per strand in these files (hairutil assigns one per strand).
  for (std::size_t s = 0; s < sa.num_strands(); ++s)
    for (std::uint32_t p = sa.begin(s); p < sa.end(s); ++p) {
      EXPECT_EQ(sa.colors[p], sa.colors[sa.begin(s)]);
      EXPECT_EQ(sb.colors[p], sb.colors[sb.begin(s)]);
    }

  // Our writer keeps the same layout: what we write from Bangs reads back the same.
  for (bool ascii : {false, true}) {
    std::string ours = serialize_ply_strands(sa, ascii);
    EXPECT_TRUE(parse_ply_strands(as_bytes(ours), "ours.ply") == sa);
    PlyFile theirs = parse_ply_header(a, "a");
    PlyFile mine = parse_ply_header(as_bytes(ours), "b");
    ASSERT_EQ(theirs.elements.size(), mine.elements.size());
    for (std::size_t e = 0; e < theirs.elements.size(); ++e) {
      EXPECT_EQ(theirs.elements[e].name, mine.elements[e].name);
      EXPECT_EQ(theirs.elements[e].count, mine.elements[e].count);
      ASSERT_EQ(theirs.elements[e].properties.size(), mine.elements[e].properties.size());
      for (std::size_t p = 0; p < theirs.elements[e].properties.size(); ++p) {
        EXPECT_EQ(theirs.elements[e].properties[p].name, mine.elements[e].properties[p].name);
        EXPECT_EQ(theirs.elements[e].properties[p].type, mine.elements[e].properties[p].type);
      }
    }
  }
  // The binary file's bytes are exactly what we write (apart from the comment).
  std::string ours = serialize_ply_strands(sb, false);
  std::string_view theirs_data(b.data(), b.size());
  theirs_data.remove_prefix(theirs_data.find("end_header\n") + 11);
  std::string_view ours_data(ours);
  ours_data.remove_prefix(ours_data.find("end_header\n") + 11);
  EXPECT_TRUE(ours_data == theirs_data);
}

// A PLY with vertices and edges only, built with the generic writer.
std::string edges_only(const std::vector<Vec3f>& pts, const std::vector<std::int32_t>& a,
                       const std::vector<std::int32_t>& b, bool ascii = false) {
  PlyFile ply;
  ply.format = ascii ? PlyFormat::kAscii : PlyFormat::kBinaryLittleEndian;
  PlyElement v;
  v.name = "vertex";
  v.count = pts.size();
  for (int k = 0; k < 3; ++k) {
    std::vector<float> c;
    for (const Vec3f& p : pts) c.push_back(p[k]);
    v.properties.push_back(PlyProperty::scalar<float>(std::string(1, "xyz"[k]), c));
  }
  std::vector<float> radius(pts.size(), 0.25f);
  v.properties.push_back(PlyProperty::scalar<float>("radius", radius));
  PlyElement e;
  e.name = "edge";
  e.count = a.size();
  e.properties.push_back(PlyProperty::scalar<std::int32_t>("vertex1", a));
  e.properties.push_back(PlyProperty::scalar<std::int32_t>("vertex2", b));
  ply.elements = {v, e};
  return serialize_ply(ply);
}

TEST(PlyStrands, RebuildsStrandsFromEdges) {
  // Two strands stored out of order: 3 -> 0 -> 4 and 1 -> 2, plus a lone point 5.
  std::vector<Vec3f> pts;
  for (int i = 0; i < 6; ++i) pts.emplace_back(float(i), 0.f, 0.f);
  Strands s = parse_ply_strands(as_bytes(edges_only(pts, {0, 1, 3}, {4, 2, 0})), "edges.ply");
  ASSERT_EQ(s.num_strands(), 3u);
  // Roots in increasing vertex order: 1, 3, 5.
  EXPECT_EQ(s.offsets, (std::vector<std::uint32_t>{0, 2, 5, 6}));
  std::vector<float> xs;
  for (const Vec3f& p : s.points) xs.push_back(p.x());
  EXPECT_EQ(xs, (std::vector<float>{1, 2, 3, 0, 4, 5}));
  // Radius became a diameter.
  EXPECT_EQ(s.thickness, std::vector<float>(6, 0.5f));

  auto expect_error = [&](const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b,
                          const std::string& part) {
    for (bool ascii : {false, true}) {
      try {
        parse_ply_strands(as_bytes(edges_only(pts, a, b, ascii)), "edges.ply");
        ADD_FAILURE() << "no error for " << part;
      } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("edges.ply"), std::string::npos) << e.what();
      }
    }
  };
  expect_error({0, 0}, {1, 2}, "starts two edges");
  expect_error({0, 1}, {2, 2}, "ends two edges");
  expect_error({0, 1, 2}, {1, 2, 0}, "closed loop");
  expect_error({0, 1}, {1, 6}, "outside [0, 6)");
  expect_error({0, -1}, {1, 2}, "row 1");
  expect_error({3}, {3}, "to itself");
}

std::string strands_header(const std::string& format, std::size_t nv, std::size_t ns) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement strand " +
         std::to_string(ns) + "\nproperty ushort nsegs\nend_header\n";
}

using testing::expect_io_error;

TEST(PlyStrands, InconsistentNsegsAreRejected) {
  std::string text = strands_header("ascii", 3, 2) + "0 0 0\n1 0 0\n2 0 0\n1\n2\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "n.ply"); },
                  "n.ply:14: element 'strand' row 1: the strands so far need 5 points");
  text = strands_header("ascii", 3, 1) + "0 0 0\n1 0 0\n2 0 0\n1\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "n.ply"); }, "add up to 2 points");
  text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
         "float z\nend_header\n0 0 0\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "n.ply"); }, "cannot tell where strands begin");
  text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "n.ply"); }, "lacks one of the properties x, y, z");
  text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty "
         "float z\nelement strand 1\nproperty float nsegs\nend_header\n0 0 0\n0\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "n.ply"); }, "expected an integer type");
}

TEST(PlyStrands, NonFiniteCoordinatesNameThePoint) {
  std::string text = strands_header("ascii", 3, 1) + "0 0 0\n1 nan 0\n2 0 0\n2\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "nan.ply"); },
                  "nan.ply:11: element 'vertex' row 1: point");
  text = strands_header("ascii", 3, 1) + "0 0 0\n1 0 0\n2 0 -inf\n2\n";
  expect_io_error([&] { parse_ply_strands(as_bytes(text), "inf.ply"); }, "not finite");

  Strands s = testing::make_helix_strands(2, 4);
  s.colors.clear();
  s.thickness.clear();
  std::string bytes = serialize_ply_strands(s, false);
  // Overwrite point 5's y with a NaN: the error names its row and byte offset.
  const std::size_t data = bytes.find("end_header\n") + 11;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&bytes[data + 5 * 12 + 4], &nan, 4);
  expect_io_error([&] { parse_ply_strands(as_bytes(bytes), "nan.ply"); },
                  "nan.ply (byte " + std::to_string(data + 5 * 12) + "): element 'vertex' row 5");
}

TEST(PlyStrands, AcceptsOtherColorAndAlphaTypes) {
  std::string text =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty "
      "double z\nproperty float red\nproperty float green\nproperty float blue\nproperty uchar "
      "alpha\nelement strand 1\nproperty uint nsegs\nend_header\n"
      "0 0 0 0.25 0.5 1 255\n1 2 3 0 0 0 51\n1\n";
  Strands s = parse_ply_strands(as_bytes(text), "c.ply");
  ASSERT_EQ(s.colors.size(), 2u);
  EXPECT_EQ(s.colors[0], Vec3f(0.25f, 0.5f, 1.f));
  EXPECT_EQ(s.transparency, (std::vector<float>{1.f, 0.2f}));
  EXPECT_EQ(s.points[1], Vec3f(1, 2, 3));
  std::string bad = text;
  bad.replace(bad.find("0.25"), 4, "1.25");
  expect_io_error([&] { parse_ply_strands(as_bytes(bad), "c.ply"); }, "c.ply:14: element 'vertex' row 0: color 'red'");
  bad = text;
  bad.replace(bad.find("float red"), 9, "short red");
  bad.replace(bad.find("0.25"), 4, "1");
  expect_io_error([&] { parse_ply_strands(as_bytes(bad), "c.ply"); }, "expected uchar, ushort, float or double");
}

TEST(PlyStrands, AbsurdCountsAreRejected) {
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const std::string data = "0 0 0 0 0 0 0 0 0\n";
    std::string text = strands_header(format, 4000000000u, 1) + data;
    expect_io_error([&] { parse_ply_strands(as_bytes(text), "huge.ply"); }, "4000000000");
    text = strands_header(format, 1, 4000000000u) + data;
    expect_io_error([&] { parse_ply_strands(as_bytes(text), "huge.ply"); }, "4000000000");
  }
}

TEST(PlyStrands, MutationsAreSafe) {
  Strands s = make_fixture(3, 5);
  auto parse = [](std::span<const char> b) { parse_ply_strands(b, "mutated.ply"); };
  for (bool ascii : {false, true}) {
    std::string bytes = serialize_ply_strands(s, ascii);
    testing::expect_truncations_are_safe(as_bytes(bytes), parse);
    testing::expect_bit_flips_are_safe(as_bytes(bytes), parse, 400);
  }
  std::vector<Vec3f> pts(4, Vec3f(1, 2, 3));
  std::string edges = edges_only(pts, {0, 1}, {1, 2});
  testing::expect_truncations_are_safe(as_bytes(edges), parse);
  testing::expect_bit_flips_are_safe(as_bytes(edges), parse, 400);
}

}  // namespace
}  // namespace hairfab::io
