// Point lists without strand structure (PLY vertex element, OBJ `v` lines,
// (N, 3) .npy), read as strands of a given points-per-strand count.
#include "hairfab/io/point_list.h"

#include <gtest/gtest.h>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/npy.h"
#include "hairfab/io/obj.h"
#include "hairfab/io/ply_strands.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::expect_io_error;

// 12 points: 4 strands of 3, or 3 of 4, or 6 of 2.
std::vector<Vec3f> cloud() {
  std::vector<Vec3f> p;
  for (int i = 0; i < 12; ++i) p.emplace_back(0.5f * float(i), float(i % 3), -0.25f * float(i));
  return p;
}

// What the readers should give for the cloud cut into strands of n points.
Strands cut(std::size_t n) {
  Strands s;
  const std::vector<Vec3f> p = cloud();
  for (std::size_t at = 0; at < p.size(); at += n) s.add_strand(std::span(p).subspan(at, n));
  return s;
}

std::string obj_cloud() {
  std::string out = "# a point cloud, as trimesh exports it\n";
  for (const Vec3f& v : cloud())
    out += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  return out;
}

std::string ply_cloud(bool binary, const std::string& extra_elements = "") {
  std::string out = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                    " 1.0\nelement vertex 12\nproperty float x\nproperty float y\nproperty float z\n" +
                    extra_elements + "end_header\n";
  for (const Vec3f& v : cloud()) {
    if (binary)
      append_pod_array(out, v.data(), 3);
    else
      out += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  }
  return out;
}

// A version-1.0 .npy of shape `shape` holding `floats`.
std::string npy_cloud(const std::string& shape, std::size_t floats) {
  std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  dict.append(63 - (10 + dict.size()) % 64, ' ');
  std::string out = "\x93NUMPY\x01";
  out.push_back('\0');
  append_pod(out, static_cast<std::uint16_t>(dict.size() + 1));
  out += dict + "\n";
  const std::vector<Vec3f> p = cloud();
  for (std::size_t i = 0; i < floats; ++i) append_pod(out, p[i / 3][int(i % 3)]);
  return out;
}

TEST(PointList, OffsetsCutConsecutivePoints) {
  EXPECT_EQ(point_list_offsets(6, 2, "x"), (std::vector<std::uint32_t>{0, 2, 4, 6}));
  EXPECT_EQ(point_list_offsets(0, 5, "x"), (std::vector<std::uint32_t>{0}));
  expect_io_error([] { point_list_offsets(7, 3, "cloud.ply"); }, "cloud.ply: the file holds 7 points");
  EXPECT_THROW(point_list_offsets(6, 0, "x"), InternalError);
}

TEST(PointList, EveryFormatReadsTheCloudAsStrands) {
  for (std::size_t n : {2u, 3u, 4u}) {
    SCOPED_TRACE(n);
    const Strands expect = cut(n);
    EXPECT_TRUE(testing::strands_match(parse_obj_strands(as_span(obj_cloud()), "c.obj", n), expect, 1e-6f));
    EXPECT_TRUE(testing::strands_match(parse_ply_strands(as_span(ply_cloud(false)), "c.ply", n), expect, 1e-6f));
    EXPECT_EQ(parse_ply_strands(as_span(ply_cloud(true)), "c.ply", n), expect);
    EXPECT_EQ(parse_npy_strands(as_span(npy_cloud("(12, 3)", 36)), "c.npy", n), expect);
  }
  EXPECT_EQ(parse_npy_strands(as_span(npy_cloud("(0, 3)", 0)), "c.npy", 4).num_strands(), 0u);
}

TEST(PointList, ACountThatDoesNotDivideNamesFileAndCount) {
  expect_io_error([] { parse_obj_strands(as_span(obj_cloud()), "c.obj", 5); },
                  "c.obj: the file holds 12 points without strand structure, not a multiple of 5");
  expect_io_error([] { parse_ply_strands(as_span(ply_cloud(true)), "c.ply", 5); }, "c.ply: the file holds 12 points");
  expect_io_error([] { parse_npy_strands(as_span(npy_cloud("(12, 3)", 36)), "c.npy", 5); },
                  "c.npy: the file holds 12 points");
}

TEST(PointList, WithoutACountTheErrorStays) {
  expect_io_error([] { parse_obj_strands(as_span(obj_cloud()), "c.obj"); },
                  "no 'l' (polyline) records: no strands to read; a plain point list needs a "
                  "points-per-strand count");
  expect_io_error([] { parse_ply_strands(as_span(ply_cloud(false)), "c.ply"); },
                  "cannot tell where strands begin; a plain point list needs a points-per-strand count");
  expect_io_error([] { parse_npy_strands(as_span(npy_cloud("(12, 3)", 36)), "c.npy"); },
                  "shape (12, 3) is not (#strands, #points, 3)");
}

TEST(PointList, MeshesAreNotPointLists) {
  expect_io_error([] { parse_obj_strands(as_span(obj_cloud() + "f 1 2 3\n"), "m.obj", 3); },
                  "its 'f' records make it a mesh");
  const std::string faces = "element face 0\nproperty list uchar int vertex_indices\n";
  expect_io_error([&] { parse_ply_strands(as_span(ply_cloud(false, faces)), "m.ply", 3); },
                  "its 'face' element makes it a mesh");
}

TEST(PointList, FilesWithStrandStructureIgnoreTheCount) {
  const Strands s = testing::make_helix_strands(4, 5);
  for (StrandFormat f : {StrandFormat::kPly, StrandFormat::kObj, StrandFormat::kNpy}) {
    SCOPED_TRACE(std::string(strand_format_name(f)));
    const std::string bytes = serialize_strands(s, f);
    const Strands plain = parse_strands(as_span(bytes), f, "s");
    EXPECT_EQ(parse_strands(as_span(bytes), f, "s", {.points_per_strand = 2}), plain);
  }
}

TEST(PointList, ReadStrandsPassesTheOption) {
  testing::TempDir dir;
  write_bytes_atomically(dir / "cloud.ply", ply_cloud(true));
  write_bytes_atomically(dir / "cloud.obj", obj_cloud());
  write_bytes_atomically(dir / "cloud.npy", npy_cloud("(12, 3)", 36));
  for (const char* name : {"cloud.ply", "cloud.obj", "cloud.npy"}) {
    SCOPED_TRACE(name);
    EXPECT_THROW(read_strands(dir / name), IoError);
    EXPECT_EQ(read_strands(dir / name, std::nullopt, {.points_per_strand = 4}).num_strands(), 3u);
  }
  // One point per strand is no strand; other formats ignore the count.
  EXPECT_THROW(read_strands(dir / "cloud.ply", std::nullopt, {.points_per_strand = 1}), InvalidArgument);
  write_strands(testing::make_helix_strands(3, 4), dir / "h.data");
  EXPECT_EQ(read_strands(dir / "h.data", std::nullopt, {.points_per_strand = 5}).num_strands(), 3u);
}

TEST(PointList, MutatedPointListsAreSafe) {
  auto obj = [](std::span<const char> b) { parse_obj_strands(b, "c.obj", 3); };
  auto ply = [](std::span<const char> b) { parse_ply_strands(b, "c.ply", 3); };
  auto npy = [](std::span<const char> b) { parse_npy_strands(b, "c.npy", 3); };
  for (const std::string& text : {ply_cloud(true), ply_cloud(false)}) {
    testing::expect_truncations_are_safe(as_span(text), ply);
    testing::expect_bit_flips_are_safe(as_span(text), ply, 500);
  }
  testing::expect_truncations_are_safe(as_span(obj_cloud()), obj);
  testing::expect_bit_flips_are_safe(as_span(obj_cloud()), obj, 500);
  testing::expect_truncations_are_safe(as_span(npy_cloud("(12, 3)", 36)), npy);
  testing::expect_bit_flips_are_safe(as_span(npy_cloud("(12, 3)", 36)), npy, 500);
}

}  // namespace
}  // namespace hairfab::io
