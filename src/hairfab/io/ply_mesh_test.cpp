#include "hairfab/io/ply_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/ply.h"
#include "hairfab/io/ply_strands.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

std::span<const char> as_bytes(const std::string& s) { return testing::as_span(s); }

// The box with every attribute a PLY mesh carries; colors are multiples of
// 1/255 (stored as uchar), the rest arbitrary floats.
TriMesh make_fixture() {
  TriMesh m = testing::make_box_mesh(Vec3f(-1.f, -0.5f, 0.1f), Vec3f(0.3f, 2.f / 3.f, 1e-7f));
  m.unit = LengthUnit::kMillimeter;
  m.compute_vertex_normals();
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    m.colors.emplace_back(float(v) / 255.f, float(3 * v + 1) / 255.f, 1.f);
    m.directions.push_back(Vec3f(0.1f * float(v), 1.f, -0.3f).normalized());
    m.hair_mask.push_back(v % 2 ? 1.f : 0.f);
  }
  m.scalars.push_back({"curvature", {}});
  m.scalars.push_back({"u", {}});
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    m.scalars[0].values.push_back(std::sqrt(float(v) + 0.5f));
    m.scalars[1].values.push_back(-1e-30f * float(v));
  }
  return m;
}

using testing::expect_io_error;

TEST(PlyMesh, RoundTripsWithAllAttributes) {
  TriMesh m = make_fixture();
  for (bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    std::string bytes = serialize_ply_mesh(m, ascii);
    EXPECT_EQ(bytes.rfind(ascii ? "ply\nformat ascii 1.0\n" : "ply\nformat binary_little_endian 1.0\n", 0), 0u);
    TriMesh back = parse_ply_mesh(as_bytes(bytes), "rt.ply");
    EXPECT_EQ(back.positions, m.positions);
    EXPECT_EQ(back.faces, m.faces);
    EXPECT_EQ(back.normals, m.normals);
    EXPECT_EQ(back.colors, m.colors);
    EXPECT_EQ(back.directions, m.directions);
    EXPECT_EQ(back.hair_mask, m.hair_mask);
    EXPECT_EQ(back.scalars, m.scalars);
    EXPECT_EQ(back.unit, m.unit);
    EXPECT_TRUE(back == m);
  }
  TriMesh plain = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  EXPECT_TRUE(parse_ply_mesh(as_bytes(serialize_ply_mesh(plain, false)), "p.ply") == plain);
  TriMesh empty;
  EXPECT_TRUE(parse_ply_mesh(as_bytes(serialize_ply_mesh(empty, true)), "e.ply") == empty);
}

TEST(PlyMesh, WriterRejectsBadNamesAndMeshes) {
  TriMesh m = make_fixture();
  m.scalars[0].name = "has space";
  EXPECT_THROW(serialize_ply_mesh(m, false), InvalidData);
  m.scalars[0].name = "nx";
  EXPECT_THROW(serialize_ply_mesh(m, false), InvalidData);
  m.scalars[0].name = "u";
  EXPECT_THROW(serialize_ply_mesh(m, false), InvalidData);  // twice
  m = make_fixture();
  m.faces.push_back({0, 1, 99});
  EXPECT_THROW(serialize_ply_mesh(m, false), InvalidData);
}

TEST(PlyMesh, ReadsRealBangsHead) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_head.ply");
  std::vector<char> bytes = read_file_bytes(testing::shared_data("Bangs_head.ply"));
  TriMesh m = parse_ply_mesh(bytes, "Bangs_head.ply");
  EXPECT_EQ(m.num_vertices(), 3943u);
  EXPECT_EQ(m.num_faces(), 7694u);
  EXPECT_NO_THROW(m.validate());
  ASSERT_EQ(m.scalars.size(), 2u);  // its double properties s and t
  EXPECT_EQ(m.scalars[0].name, "s");
  EXPECT_EQ(m.scalars[1].name, "t");
  EXPECT_GT(m.area(), 0.0);
  auto [lo, hi] = m.bounds();
  EXPECT_TRUE((hi - lo).minCoeff() > 0.f);
  EXPECT_TRUE(ply_has_faces(bytes, "Bangs_head.ply"));
  // What we write reads back the same.
  EXPECT_TRUE(parse_ply_mesh(as_bytes(serialize_ply_mesh(m, false)), "again.ply") == m);
}

TEST(PlyMesh, FanTriangulatesPolygonsAndAcceptsVariants) {
  std::string text =
      "ply\nformat ascii 1.0\ncomment quad and pentagon\nelement vertex 6\nproperty float x\n"
      "property float y\nproperty float z\nproperty float tx\nproperty float ty\nproperty float tz\n"
      "property int8 label\nelement face 2\nproperty list int uint vertex_index\nend_header\n"
      "0 0 0 1 0 0 1\n1 0 0 1 0 0 2\n1 1 0 1 0 0 3\n0 1 0 1 0 0 4\n0 2 0 1 0 0 5\n2 2 0 1 0 0 6\n"
      "4 0 1 2 3\n5 3 2 5 4 0\n";
  TriMesh m = parse_ply_mesh(as_bytes(text), "quad.ply");
  EXPECT_EQ(m.faces, (std::vector<Face>{{0, 1, 2}, {0, 2, 3}, {3, 2, 5}, {3, 5, 4}, {3, 4, 0}}));
  EXPECT_EQ(m.directions, std::vector<Vec3f>(6, Vec3f(1, 0, 0)));
  ASSERT_EQ(m.scalars.size(), 1u);
  EXPECT_EQ(m.scalars[0].name, "label");
  EXPECT_EQ(m.scalars[0].values[5], 6.f);
  EXPECT_FALSE(ply_has_faces(as_bytes(std::string("ply\nformat ascii 1.0\nelement face 0\nend_header\n")), "x"));
}

TEST(PlyMesh, BadFacesNameTheRow) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  expect_io_error([&] { parse_ply_mesh(as_bytes(head + "3 0 1 2\n3 0 1 3\n"), "f.ply"); },
                  "f.ply:14: element 'face' row 1: vertex index 3 is out of range (the mesh has 3 vertices)");
  expect_io_error([&] { parse_ply_mesh(as_bytes(head + "3 0 1 2\n3 0 -1 2\n"), "f.ply"); }, "is negative");
  expect_io_error([&] { parse_ply_mesh(as_bytes(head + "2 0 1\n3 0 1 2\n"), "f.ply"); },
                  "f.ply:13: element 'face' row 0: a face needs at least 3 vertices");
  std::string no_list = head;
  no_list.replace(no_list.find("vertex_indices"), 14, "corners");
  expect_io_error([&] { parse_ply_mesh(as_bytes(no_list + "3 0 1 2\n3 0 1 2\n"), "f.ply"); },
                  "no list property 'vertex_indices'");
  std::string float_idx = head;
  float_idx.replace(float_idx.find("uchar int"), 9, "uchar float");
  expect_io_error([&] { parse_ply_mesh(as_bytes(float_idx + "3 0 1 2\n3 0 1 2\n"), "f.ply"); },
                  "expected an integer type");

  // Binary: the error names the byte offset of the face row.
  TriMesh box = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  std::string bytes = serialize_ply_mesh(box, false);
  const std::size_t data = bytes.find("end_header\n") + 11;
  const std::size_t face3 = data + 8 * 12 + 3 * 13;
  std::int32_t bad = 8;
  std::memcpy(&bytes[face3 + 1 + 4], &bad, 4);
  expect_io_error([&] { parse_ply_mesh(as_bytes(bytes), "box.ply"); },
                  "box.ply (byte " + std::to_string(face3) + "): element 'face' row 3: vertex index 8");
}

TEST(PlyMesh, NonFinitePositionsAndListCountsPastTheEnd) {
  std::string text =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty "
      "double z\nend_header\n0 0 0\n1 1e300 inf\n";
  expect_io_error([&] { parse_ply_mesh(as_bytes(text), "n.ply"); }, "n.ply:9: element 'vertex' row 1: position");
  text.replace(text.find("1 1e300 inf"), 11, "1 1e300 0");  // beyond float: inf after conversion
  expect_io_error([&] { parse_ply_mesh(as_bytes(text), "n.ply"); }, "not finite");

  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  bytes.append(12, '\0');
  const std::size_t at = bytes.size();
  bytes += '\xff';
  bytes.append(12, '\0');
  expect_io_error([&] { parse_ply_mesh(as_bytes(bytes), "end.ply"); },
                  "end.ply (byte " + std::to_string(at) + "): element 'face' row 0: list 'vertex_indices' of 255 items");
}

TEST(PlyMesh, AbsurdCountsAreRejected) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    std::string text = std::string("ply\nformat ") + format +
                       " 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty "
                       "float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
                       std::string(30, ' ') + "\n";
    expect_io_error([&] { parse_ply_mesh(as_bytes(text), "huge.ply"); }, "4000000000");
    text = std::string("ply\nformat ") + format +
           " 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n" +
           std::string(30, ' ') + "\n";
    expect_io_error([&] { parse_ply_mesh(as_bytes(text), "huge.ply"); }, "4000000000");
    // The header alone is fine: ply_has_faces reads only the header.
    EXPECT_TRUE(ply_has_faces(as_bytes(text), "huge.ply"));
  }
}

TEST(PlyMesh, HasFaces) {
  TriMesh box = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  EXPECT_TRUE(ply_has_faces(as_bytes(serialize_ply_mesh(box, false)), "box.ply"));
  EXPECT_TRUE(ply_has_faces(as_bytes(serialize_ply_mesh(box, true)), "box.ply"));
  std::string strands = serialize_ply_strands(testing::make_helix_strands(2, 3), false);
  EXPECT_FALSE(ply_has_faces(as_bytes(strands), "strands.ply"));
  EXPECT_THROW(ply_has_faces(as_bytes(std::string("solid box\n")), "x.ply"), IoError);
}

TEST(PlyMesh, MutationsAreSafe) {
  TriMesh m = make_fixture();
  auto parse = [](std::span<const char> b) { parse_ply_mesh(b, "mutated.ply"); };
  for (bool ascii : {false, true}) {
    std::string bytes = serialize_ply_mesh(m, ascii);
    testing::expect_truncations_are_safe(as_bytes(bytes), parse, ascii ? 3 : 1);
    testing::expect_bit_flips_are_safe(as_bytes(bytes), parse, 400);
  }
}

}  // namespace
}  // namespace hairfab::io
