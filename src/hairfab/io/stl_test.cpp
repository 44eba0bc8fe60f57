#include "hairfab/io/stl.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

std::span<const char> as_bytes(const std::string& s) { return testing::as_span(s); }

using testing::expect_io_error;

// Same triangles, corner by corner, bit for bit (vertex numbering may differ).
void expect_same_triangles(const TriMesh& a, const TriMesh& b) {
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (std::size_t f = 0; f < a.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(a.positions[a.faces[f][k]], b.positions[b.faces[f][k]]) << "face " << f << " corner " << k;
}

TriMesh make_box() { return testing::make_box_mesh(Vec3f(-0.1f, 1.f / 3.f, 2.f), Vec3f(5.f, 7.25f, 1e8f)); }

TEST(Stl, BinaryRoundTripMergesCorners) {
  TriMesh box = make_box();
  std::string bytes = serialize_stl(box, /*ascii=*/false);
  EXPECT_EQ(bytes.size(), 84u + 50u * 12u);
  EXPECT_NE(bytes.rfind("solid", 0), 0u);
  TriMesh back = parse_stl(as_bytes(bytes), "box.stl");
  EXPECT_EQ(back.num_vertices(), 8u);  // 36 corners welded back to 8 vertices
  expect_same_triangles(back, box);
  EXPECT_NO_THROW(back.validate());
  EXPECT_NEAR(back.signed_volume(), box.signed_volume(), 1e-6 * std::abs(box.signed_volume()));
  // Writing what we read gives the same bytes.
  EXPECT_EQ(serialize_stl(back, false), bytes);
}

TEST(Stl, AsciiRoundTripIsExact) {
  TriMesh box = make_box();
  std::string text = serialize_stl(box, /*ascii=*/true);
  EXPECT_EQ(text.rfind("solid ", 0), 0u);
  TriMesh back = parse_stl(as_bytes(text), "box.stl");
  EXPECT_EQ(back.num_vertices(), 8u);
  expect_same_triangles(back, box);
  EXPECT_EQ(serialize_stl(back, true), text);
  // Binary and ascii give the same indexed mesh.
  EXPECT_TRUE(parse_stl(as_bytes(serialize_stl(box, false)), "b.stl") == back);
}

TEST(Stl, BinaryThatStartsWithSolid) {
  std::string bytes = serialize_stl(make_box(), false);
  std::memcpy(bytes.data(), "solid exported by a CAD tool", 28);
  TriMesh m = parse_stl(as_bytes(bytes), "solid.stl");
  EXPECT_EQ(m.num_faces(), 12u);
  EXPECT_EQ(m.num_vertices(), 8u);
}

TEST(Stl, AsciiVariants) {
  std::string text =
      "  SOLID first\r\n"
      "FACET NORMAL 0 0 1\r\n OUTER LOOP\r\n  VERTEX 0 0 0\r\n  VERTEX 1 0 0\r\n  VERTEX 1 1 0\r\n"
      "  VERTEX 0 1 0\r\n ENDLOOP\r\nENDFACET\r\nENDSOLID first\r\n\n"
      "solid second\nfacet normal 0 0 0\nouter loop\nvertex -0 0 0\nvertex 1 1 0\nvertex 0 1 "
      "0\nendloop\nendfacet\nendsolid\n";
  TriMesh m = parse_stl(as_bytes(text), "v.stl");
  // The quad is fan-triangulated; -0 and +0 are the same vertex.
  EXPECT_EQ(m.faces, (std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {0, 2, 3}}));
  EXPECT_EQ(m.num_vertices(), 4u);
}

TEST(Stl, BinaryErrors) {
  std::string bytes = serialize_stl(make_box(), false);
  // Truncated: the size test fails and the error says what the header promised.
  expect_io_error([&] { parse_stl(as_bytes(bytes).first(bytes.size() - 1), "cut.stl"); },
                  "cut.stl (byte 80): binary STL: the header promises 12 triangles (684 bytes) but the file has 683");
  // Absurd counts never allocate: they simply do not match the size.
  std::string huge = bytes;
  std::uint32_t n = 4000000000u;
  std::memcpy(huge.data() + 80, &n, 4);
  expect_io_error([&] { parse_stl(as_bytes(huge), "huge.stl"); }, "promises 4000000000 triangles");
  // NaN corner: the byte offset of its triangle.
  std::string nan = bytes;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + 84 + 50 * 5 + 12 + 4, &q, 4);
  expect_io_error([&] { parse_stl(as_bytes(nan), "nan.stl"); },
                  "nan.stl (byte " + std::to_string(84 + 50 * 5) + "): triangle 5 corner 0 is not finite");
  expect_io_error([&] { parse_stl(as_bytes(std::string("abc")), "tiny.stl"); }, "tiny.stl (byte 0): not an STL file");
  // An empty binary STL is valid.
  std::string empty(84, '\0');
  EXPECT_EQ(parse_stl(as_bytes(empty), "e.stl").num_faces(), 0u);
}

TEST(Stl, AsciiErrorsNameTheLine) {
  const std::string head = "solid s\nfacet normal 0 0 1\nouter loop\n";
  expect_io_error([&] { parse_stl(as_bytes(head + "vertex 0 0 0\nvertex 1 0 0\nendloop\n"), "a.stl"); },
                  "a.stl:6: a facet needs at least 3 vertices, this one has 2");
  expect_io_error([&] { parse_stl(as_bytes(head + "vertex 0 0 0\nvertex 1 0 0\nvertex 1 1 q\n"), "a.stl"); },
                  "a.stl:6: expected a number for a vertex coordinate, got 'q'");
  expect_io_error([&] { parse_stl(as_bytes(head + "vertex 0 0 0\nvertex 1 0 0\nvertex 1 1 nan\n"), "a.stl"); },
                  "a.stl:6: vertex is not finite");
  expect_io_error([&] { parse_stl(as_bytes(head + "vertex 0 0\n"), "a.stl"); }, "a.stl:4: a 'vertex' record needs 3 numbers");
  expect_io_error([&] { parse_stl(as_bytes(std::string("solid s\nvertex 0 0 0\n")), "a.stl"); },
                  "a.stl:2: expected 'vertex' only inside 'outer loop'");
  expect_io_error([&] {
    parse_stl(as_bytes(head + "vertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n"), "a.stl");
  }, "expected 'endsolid', got end of file");
  expect_io_error([&] { parse_stl(as_bytes(std::string("solid s\nfacet normal 0 0 1\nbogus\n")), "a.stl"); },
                  "a.stl:3: expected an STL keyword");
}

TEST(Stl, MutationsAreSafe) {
  TriMesh box = make_box();
  auto parse = [](std::span<const char> b) { parse_stl(b, "m.stl"); };
  for (bool ascii : {false, true}) {
    std::string bytes = serialize_stl(box, ascii);
    testing::expect_truncations_are_safe(as_bytes(bytes), parse);
    testing::expect_bit_flips_are_safe(as_bytes(bytes), parse, 400);
  }
}

}  // namespace
}  // namespace hairfab::io
