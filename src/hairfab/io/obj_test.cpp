#include "hairfab/io/obj.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

std::span<const char> as_bytes(const std::string& s) { return testing::as_span(s); }

using testing::expect_io_error;

// Helix strands without the attributes OBJ cannot hold.
Strands make_strands(std::size_t n = 5, std::size_t points = 8) {
  Strands s = testing::make_helix_strands(n, points, 11, /*vary_counts=*/true);
  s.thickness.clear();
  return s;
}

TEST(ObjStrands, RoundTripIsExact) {
  Strands s = make_strands();
  std::string text = serialize_obj_strands(s);
  EXPECT_FALSE(obj_has_faces(as_bytes(text)));
  Strands back = parse_obj_strands(as_bytes(text), "rt.obj");
  EXPECT_TRUE(back == s);  // points and (float) colors bit for bit, unit from the comment
  s.colors.clear();
  s.unit = LengthUnit::kUnknown;
  EXPECT_TRUE(parse_obj_strands(as_bytes(serialize_obj_strands(s)), "rt.obj") == s);
  Strands empty;
  EXPECT_TRUE(parse_obj_strands(as_bytes(serialize_obj_strands(empty)), "e.obj") == empty);
}

TEST(ObjStrands, WriterRejectsSinglePointStrands) {
  Strands s;
  std::vector<Vec3f> one = {Vec3f(0, 0, 0)};
  s.add_strand(one);
  EXPECT_THROW(serialize_obj_strands(s), InvalidData);
}

TEST(ObjStrands, ReadsPolylineVariants) {
  std::string text =
      "# comment\no hair\nv 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nvt 0 0\n"
      "l 1 2\nl 2 3\nl 3/1 4/1\n"   // one segment per record: merged into one strand
      "v 10 0 0\nv 11 0 0\nv 12 0 0\n"
      "l -3 -2 -1\n"                // relative indices: 5 6 7
      "l 1 5\n";                    // a new strand (does not continue at 7)
  Strands s = parse_obj_strands(as_bytes(text), "l.obj");
  ASSERT_EQ(s.num_strands(), 3u);
  EXPECT_EQ(s.offsets, (std::vector<std::uint32_t>{0, 4, 7, 9}));
  EXPECT_EQ(s.points[3], Vec3f(3, 0, 0));
  EXPECT_EQ(s.points[4], Vec3f(10, 0, 0));
  EXPECT_EQ(s.points[8], Vec3f(10, 0, 0));
  EXPECT_TRUE(s.colors.empty());
}

TEST(ObjStrands, ErrorsNameTheLine) {
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 0\nv 1 1 1\nl 1\n")), "s.obj"); },
                  "s.obj:3: an 'l' record needs at least 2 vertices");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 0\nl 1 2\nv 1 1 1\n")), "s.obj"); },
                  "s.obj:2: vertex index 2 is out of range (1 defined before this line)");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 0\nv 1 1 1\nl 0 1\n")), "s.obj"); },
                  "s.obj:3: vertex index 0");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 0\nv 1 1 1\nl 1 -3\n")), "s.obj"); },
                  "index -3 is out of range");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 0\nv 1 nan 1\nl 1 2\n")), "s.obj"); },
                  "s.obj:2: vertex 2 is not finite");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 0\nv 1 1 1\n")), "s.obj"); },
                  "no 'l' (polyline) records");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0\nl 1 1\n")), "s.obj"); },
                  "s.obj:1: a 'v' record needs x y z");
  expect_io_error([] { parse_obj_strands(as_bytes(std::string("v 0 0 x\n")), "s.obj"); },
                  "expected a number for a vertex coordinate, got 'x'");
}

TEST(ObjStrands, MutationsAreSafe) {
  std::string text = serialize_obj_strands(make_strands(3, 4));
  auto parse = [](std::span<const char> b) { parse_obj_strands(b, "m.obj"); };
  testing::expect_truncations_are_safe(as_bytes(text), parse);
  testing::expect_bit_flips_are_safe(as_bytes(text), parse, 400);
}

TriMesh make_mesh() {
  TriMesh m = testing::make_box_mesh(Vec3f(-1.f, 0.1f, 0.2f), Vec3f(1.f / 3.f, 2.f, 7.5f));
  m.compute_vertex_normals();
  for (std::size_t v = 0; v < m.num_vertices(); ++v) m.colors.emplace_back(0.1f * float(v), 0.5f, 1.f / 7.f);
  m.unit = LengthUnit::kMeter;
  return m;
}

TEST(ObjMesh, RoundTripIsExact) {
  TriMesh m = make_mesh();
  std::string text = serialize_obj_mesh(m);
  EXPECT_TRUE(obj_has_faces(as_bytes(text)));
  EXPECT_TRUE(parse_obj_mesh(as_bytes(text), "rt.obj") == m);
  TriMesh plain = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  EXPECT_TRUE(parse_obj_mesh(as_bytes(serialize_obj_mesh(plain)), "rt.obj") == plain);
}

TEST(ObjMesh, ReadsFaceVariants) {
  std::string text =
      "mtllib x.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\n"
      "vt 0 0\nvt 1 0\nvn 0 0 1\ng quad\nusemtl m\ns off\n"
      "f 1/1/1 2/2/1 3/1/1 4/2/1\n"   // quad: fan-triangulated
      "f -4//-1 -2//1 -1//1\n"        // relative indices
      "l 1 2\n";                      // ignored by the mesh reader
  TriMesh m = parse_obj_mesh(as_bytes(text), "f.obj");
  EXPECT_EQ(m.faces, (std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {0, 2, 3}}));
  EXPECT_EQ(m.colors.size(), 4u);
  EXPECT_EQ(m.colors[1], Vec3f(0, 1, 0));
  EXPECT_EQ(m.normals, std::vector<Vec3f>(4, Vec3f(0, 0, 1)));
  // Mixed corners (some without normals): no normals; partial colors: dropped.
  TriMesh n = parse_obj_mesh(as_bytes(std::string("v 0 0 0 1 1 1\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2 3\n")), "n.obj");
  EXPECT_TRUE(n.normals.empty());
  EXPECT_TRUE(n.colors.empty());
  EXPECT_EQ(n.faces.size(), 1u);
}

TEST(ObjMesh, ErrorsNameTheLine) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "f 1 2 4\n"), "m.obj"); },
                  "m.obj:4: vertex index 4 is out of range");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "f 1 2\n"), "m.obj"); },
                  "m.obj:4: a face needs at least 3 vertices");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "vt 0 0\nf 1/2 2/1 3/1\n"), "m.obj"); },
                  "m.obj:5: texture coordinate index 2 is out of range");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "f 1//1 2//1 3//1\n"), "m.obj"); },
                  "normal index 1 is out of range");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "f 1/ 2 3\n"), "m.obj"); }, "malformed corner '1/'");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "f 1/1/1/1 2 3\n"), "m.obj"); }, "m.obj:4:");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "v 1 inf 0\n"), "m.obj"); }, "m.obj:4: vertex 4 is not finite");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "vn 1 0\n"), "m.obj"); }, "m.obj:4: a 'vn' record needs 3 numbers");
  expect_io_error([&] { parse_obj_mesh(as_bytes(v + "f a b c\n"), "m.obj"); }, "expected a vertex index, got 'a'");
}

TEST(ObjMesh, ReadsRealHeads) {
  struct Case {
    const char* name;
    std::size_t vertices, faces;
  };
  const Case cases[] = {{"sintel_head.obj", 3046, 5952}, {"wig_head.obj", 964, 128 + 2 * 896}};
  for (const Case& c : cases) HAIRFAB_REQUIRE_SHARED_DATA(c.name);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<char> bytes = read_file_bytes(testing::shared_data(c.name));
    EXPECT_TRUE(obj_has_faces(bytes));
    TriMesh m = parse_obj_mesh(bytes, c.name);
    EXPECT_EQ(m.num_vertices(), c.vertices);
    EXPECT_EQ(m.num_faces(), c.faces);
    EXPECT_NO_THROW(m.validate());  // every index in range
    EXPECT_EQ(m.normals.size(), c.vertices);  // every corner names a normal
    EXPECT_GT(m.area(), 0.0);
    // Our own text reads back identically.
    EXPECT_TRUE(parse_obj_mesh(as_bytes(serialize_obj_mesh(m)), "again.obj") == m);
    // As strands: a mesh file has no polylines.
    EXPECT_THROW(parse_obj_strands(bytes, c.name), IoError);
  }
}

TEST(ObjMesh, MutationsAreSafe) {
  std::string text = serialize_obj_mesh(make_mesh());
  auto parse = [](std::span<const char> b) { parse_obj_mesh(b, "m.obj"); };
  testing::expect_truncations_are_safe(as_bytes(text), parse, 2);
  testing::expect_bit_flips_are_safe(as_bytes(text), parse, 400);
}

TEST(ObjMesh, HasFacesLooksAtRecordsOnly) {
  EXPECT_TRUE(obj_has_faces(as_bytes(std::string("v 0 0 0\n  f 1 1 1\n"))));
  EXPECT_FALSE(obj_has_faces(as_bytes(std::string("# f 1 2 3\nvf 1\nv 0 0 0\nl 1 1\n"))));
  EXPECT_FALSE(obj_has_faces(as_bytes(std::string(""))));
  EXPECT_TRUE(obj_has_faces(as_bytes(std::string("f\t1 2 3"))));
}

}  // namespace
}  // namespace hairfab::io
