#include "hairfab/io/threemf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hairfab/core/image.h"
#include "hairfab/core/mesh_topology.h"
#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

TriMesh colored_box() {
  // Coordinates with few decimals: lib3mf prints 6, so they survive exactly.
  TriMesh m = testing::make_box_mesh(Vec3f(-1.5f, -0.25f, 0.f), Vec3f(2.f, 3.125f, 1.75f));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    m.colors.emplace_back(u(rng), u(rng), u(rng));
  m.colors[0] = Vec3f(0, 0, 0);
  m.colors[1] = Vec3f(1, 1, 1);
  m.unit = LengthUnit::kCentimeter;
  return m;
}

TEST(ThreeMf, ColoredBoxRoundTrip) {
  TriMesh box = colored_box();
  testing::TempDir dir;
  write_3mf(box, dir / "box.3mf");
  TriMesh back = read_3mf(dir / "box.3mf");
  EXPECT_EQ(back.unit, LengthUnit::kCentimeter);
  EXPECT_EQ(back.positions, box.positions);
  EXPECT_EQ(back.faces, box.faces);
  ASSERT_EQ(back.colors.size(), box.colors.size());
  for (std::size_t v = 0; v < box.colors.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      // Compared where the file stores them: 8-bit sRGB, half a step each way.
      float a = linear_to_srgb(box.colors[v][k]), b = linear_to_srgb(back.colors[v][k]);
      EXPECT_NEAR(a, b, 0.5f / 255.f + 1e-5f) << "vertex " << v << " channel " << k;
    }
  EXPECT_TRUE(MeshTopology(back).is_closed_2_manifold());
  EXPECT_NEAR(back.signed_volume(), box.signed_volume(), 1e-5);
}

TEST(ThreeMf, QuantizedSrgbColorsComeBackExactly) {
  TriMesh box = colored_box();
  for (std::size_t v = 0; v < box.colors.size(); ++v)
    for (int k = 0; k < 3; ++k)
      box.colors[v][k] = srgb_to_linear(static_cast<float>((v * 37 + k * 91) % 256) / 255.f);
  testing::TempDir dir;
  write_3mf(box, dir / "q.3mf");
  TriMesh back = read_3mf(dir / "q.3mf");
  ASSERT_EQ(back.colors.size(), box.colors.size());
  for (std::size_t v = 0; v < box.colors.size(); ++v)
    EXPECT_LT((back.colors[v] - box.colors[v]).cwiseAbs().maxCoeff(), 1e-6f) << v;
}

TEST(ThreeMf, UnitsMapBothWays) {
  testing::TempDir dir;
  for (LengthUnit unit : {LengthUnit::kMillimeter, LengthUnit::kCentimeter, LengthUnit::kMeter,
                          LengthUnit::kInch, LengthUnit::kUnknown}) {
    TriMesh box = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 2, 3));
    box.unit = unit;
    write_3mf(box, dir / "u.3mf");
    TriMesh back = read_3mf(dir / "u.3mf");
    EXPECT_EQ(back.unit, unit == LengthUnit::kUnknown ? LengthUnit::kMillimeter : unit);
    EXPECT_EQ(back.positions, box.positions);
    EXPECT_TRUE(back.colors.empty());
  }
}

TEST(ThreeMf, ArbitraryCoordinatesWithinPrintPrecision) {
  TriMesh box = testing::make_box_mesh(Vec3f(-0.123456789f, 0.000987654f, 12.3456789f),
                                       Vec3f(0.3333333f, 1.7777777f, 99.999999f));
  testing::TempDir dir;
  write_3mf(box, dir / "p.3mf");
  TriMesh back = read_3mf(dir / "p.3mf");
  ASSERT_EQ(back.positions.size(), box.positions.size());
  for (std::size_t v = 0; v < box.positions.size(); ++v)
    EXPECT_LT((back.positions[v] - box.positions[v]).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(ThreeMf, EmptyMeshWritesAnEmptyModel) {
  testing::TempDir dir;
  TriMesh empty;
  write_3mf(empty, dir / "e.3mf");
  TriMesh back = read_3mf(dir / "e.3mf");
  EXPECT_EQ(back.num_vertices(), 0u);
  EXPECT_EQ(back.num_faces(), 0u);
}

TEST(ThreeMf, WriterRejectsInvalidMeshes) {
  testing::TempDir dir;
  TriMesh box = colored_box();
  box.faces[4] = {1, 1, 5};
  EXPECT_THROW(write_3mf(box, dir / "d.3mf"), InvalidData);
  EXPECT_FALSE(std::filesystem::exists(dir / "d.3mf"));
  box = colored_box();
  box.positions[2].x() = std::nanf("");
  EXPECT_THROW(write_3mf(box, dir / "n.3mf"), InvalidData);
  box = colored_box();
  EXPECT_THROW(write_3mf(box, dir / "no/such/folder/b.3mf"), IoError);
}

void expect_io_error_with_path(const std::filesystem::path& path) {
  try {
    read_3mf(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path.string());
    EXPECT_FALSE(e.reason().empty());
  }
}

TEST(ThreeMf, BadFilesAreIoErrors) {
  testing::TempDir dir;
  expect_io_error_with_path(dir / "missing.3mf");
  write_bytes_atomically(dir / "garbage.3mf", "PK\x03\x04 this is not really a zip archive");
  expect_io_error_with_path(dir / "garbage.3mf");
  write_bytes_atomically(dir / "empty.3mf", "");
  expect_io_error_with_path(dir / "empty.3mf");
  // A valid ZIP that is not a 3MF package: take a real 3MF and truncate it.
  write_3mf(colored_box(), dir / "box.3mf");
  std::vector<char> bytes = read_file_bytes(dir / "box.3mf");
  write_bytes_atomically(dir / "half.3mf", std::string_view(bytes.data(), bytes.size() / 2));
  expect_io_error_with_path(dir / "half.3mf");
}

// A ZIP archive with stored (uncompressed) entries: enough to hand-write 3MF
// packages that exercise reader paths hairfab's writer never produces.
std::uint32_t crc32(std::string_view data) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string stored_zip(const std::vector<std::pair<std::string, std::string>>& entries) {
  std::string out, central;
  for (const auto& [name, data] : entries) {
    const auto offset = static_cast<std::uint32_t>(out.size());
    const std::uint32_t crc = crc32(data), size = static_cast<std::uint32_t>(data.size());
    const auto name_len = static_cast<std::uint16_t>(name.size());
    append_pod<std::uint32_t>(out, 0x04034b50);
    for (std::uint16_t v : {20, 0, 0, 0, 0x21}) append_pod<std::uint16_t>(out, v);  // 1980-01-01
    for (std::uint32_t v : {crc, size, size}) append_pod(out, v);
    append_pod(out, name_len);
    append_pod<std::uint16_t>(out, 0);
    out += name + data;
    append_pod<std::uint32_t>(central, 0x02014b50);
    for (std::uint16_t v : {20, 20, 0, 0, 0, 0x21}) append_pod<std::uint16_t>(central, v);
    for (std::uint32_t v : {crc, size, size}) append_pod(central, v);
    append_pod(central, name_len);
    for (std::uint16_t v : {0, 0, 0, 0}) append_pod<std::uint16_t>(central, v);
    append_pod<std::uint32_t>(central, 0);  // external attributes
    append_pod(central, offset);
    central += name;
  }
  const auto cd_offset = static_cast<std::uint32_t>(out.size());
  out += central;
  append_pod<std::uint32_t>(out, 0x06054b50);
  const auto n = static_cast<std::uint16_t>(entries.size());
  for (std::uint16_t v : {std::uint16_t(0), std::uint16_t(0), n, n}) append_pod(out, v);
  append_pod(out, static_cast<std::uint32_t>(central.size()));
  append_pod(out, cd_offset);
  append_pod<std::uint16_t>(out, 0);
  return out;
}

std::string package_3mf(const std::string& model_xml) {
  return stored_zip(
      {{"[Content_Types].xml",
        R"(<?xml version="1.0" encoding="utf-8"?>)"
        R"(<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">)"
        R"(<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>)"
        R"(<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>)"
        R"(</Types>)"},
       {"_rels/.rels",
        R"(<?xml version="1.0" encoding="utf-8"?>)"
        R"(<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">)"
        R"(<Relationship Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel" Target="/3D/3dmodel.model" Id="rel0"/>)"
        R"(</Relationships>)"},
       {"3D/3dmodel.model", model_xml}});
}

std::string model_xml(const std::string& unit, const std::string& resources,
                      const std::string& build) {
  return R"(<?xml version="1.0" encoding="utf-8"?>)"
         R"(<model unit=")" +
         unit +
         R"(" xml:lang="en-US" )"
         R"(xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02" )"
         R"(xmlns:m="http://schemas.microsoft.com/3dmanufacturing/material/2015/02">)"
         "<resources>" +
         resources + "</resources><build>" + build + "</build></model>";
}

// Two separate triangles (vertices 0-2 and 3-5) and an unused vertex 6.
const char* kTwoTriangles =
    R"(<mesh><vertices>)"
    R"(<vertex x="0" y="0" z="0"/><vertex x="10" y="0" z="0"/><vertex x="0" y="10" z="0"/>)"
    R"(<vertex x="0" y="0" z="5"/><vertex x="10" y="0" z="5"/><vertex x="0" y="10" z="5"/>)"
    R"(<vertex x="7" y="7" z="7"/>)"
    R"(</vertices><triangles>)"
    R"(<triangle v1="0" v2="1" v3="2"/><triangle v1="3" v2="4" v3="5" pid="1" p1="1"/>)"
    R"(</triangles></mesh>)";

TriMesh read_package(const testing::TempDir& dir, const std::string& bytes) {
  write_bytes_atomically(dir / "hand.3mf", bytes);
  return read_3mf(dir / "hand.3mf");
}

TEST(ThreeMf, HandWrittenPackageWithMaterialsComponentsAndTransforms) {
  testing::TempDir dir;
  const std::string resources =
      R"(<basematerials id="1"><base name="red" displaycolor="#FF0000"/>)"
      R"(<base name="blue" displaycolor="#0000FFFF"/></basematerials>)"
      R"(<object id="2" type="model" pid="1" pindex="0">)" +
      std::string(kTwoTriangles) +
      R"(</object><object id="3" type="model"><components>)"
      R"(<component objectid="2" transform="1 0 0 0 1 0 0 0 1 1000 0 0"/>)"
      R"(</components></object>)";
  // The item scales by 2 and lifts by 500: x' = 2 (x + 1000 e_x) + 500 e_z, in micrometres.
  TriMesh m = read_package(
      dir, package_3mf(model_xml("micron",  // the 3MF spelling
                                 resources,
                                 R"(<item objectid="3" transform="2 0 0 0 2 0 0 0 2 0 0 500"/>)")));
  EXPECT_EQ(m.unit, LengthUnit::kMillimeter);  // micrometres are converted
  ASSERT_EQ(m.num_vertices(), 7u);
  ASSERT_EQ(m.num_faces(), 2u);
  EXPECT_EQ(m.faces[1], (Face{3, 4, 5}));
  const Vec3f expected_v4 =
      (2.f * (Vec3f(10, 0, 5) + Vec3f(1000, 0, 0)) + Vec3f(0, 0, 500)) * 1e-3f;
  EXPECT_LT((m.positions[4] - expected_v4).norm(), 1e-6f);
  ASSERT_EQ(m.colors.size(), 7u);
  for (int v : {0, 1, 2, 6}) EXPECT_EQ(m.colors[v], Vec3f(1, 0, 0)) << v;  // object default: red
  for (int v : {3, 4, 5}) EXPECT_EQ(m.colors[v], Vec3f(0, 0, 1)) << v;     // explicit: blue
}

TEST(ThreeMf, ColorGroupWithOneColorPerTriangle) {
  testing::TempDir dir;
  const std::string resources =
      R"(<m:colorgroup id="1"><m:color color="#808080"/><m:color color="#00FF00FF"/></m:colorgroup>)"
      R"(<object id="2" type="model" pid="1" pindex="0">)" +
      std::string(kTwoTriangles) + "</object>";
  TriMesh m =
      read_package(dir, package_3mf(model_xml("inch", resources, R"(<item objectid="2"/>)")));
  EXPECT_EQ(m.unit, LengthUnit::kInch);
  ASSERT_EQ(m.colors.size(), 7u);
  const float gray = srgb_to_linear(128.f / 255.f);
  for (int v : {0, 1, 2, 6}) EXPECT_NEAR(m.colors[v].x(), gray, 1e-6f) << v;
  for (int v : {3, 4, 5}) EXPECT_EQ(m.colors[v], Vec3f(0, 1, 0)) << v;
}

TEST(ThreeMf, ModelWithoutBuildItemsGivesItsMeshes) {
  testing::TempDir dir;
  const std::string object =
      R"(<object id="1" type="model">)" +
      std::string(kTwoTriangles)
          .replace(std::string(kTwoTriangles).find(R"( pid="1" p1="1")"), 15, "") +
      "</object>";
  TriMesh m = read_package(dir, package_3mf(model_xml("meter", object, "")));
  EXPECT_EQ(m.unit, LengthUnit::kMeter);
  EXPECT_EQ(m.num_faces(), 2u);
  EXPECT_TRUE(m.colors.empty());
}

TEST(ThreeMf, MalformedModelsAreIoErrors) {
  testing::TempDir dir;
  auto object = [](const std::string& mesh) {
    return R"(<object id="1" type="model"><mesh><vertices>)" + mesh +
           "</triangles></mesh></object>";
  };
  const std::string tri = R"(<vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/>)";
  const std::vector<std::string> bad = {
      // index out of range
      object(
          tri +
          R"(<vertex x="0" y="1" z="0"/></vertices><triangles><triangle v1="0" v2="1" v3="9"/>)"),
      // non-finite coordinate
      object(
          tri +
          R"(<vertex x="nan" y="1" z="0"/></vertices><triangles><triangle v1="0" v2="1" v3="2"/>)"),
      object(
          tri +
          R"(<vertex x="1e999" y="1" z="0"/></vertices><triangles><triangle v1="0" v2="1" v3="2"/>)"),
      // a component that refers to itself
      R"(<object id="1" type="model"><components><component objectid="1"/></components></object>)",
      // not XML at all
      "<<<",
  };
  for (const std::string& resources : bad) {
    write_bytes_atomically(dir / "bad.3mf",
                     package_3mf(model_xml("millimeter", resources, R"(<item objectid="1"/>)")));
    expect_io_error_with_path(dir / "bad.3mf");
  }
}

TEST(ThreeMf, InstancingBombIsRejectedBeforeExpanding) {
  // Object 1 is one triangle; each further level instances the previous one
  // 3 times: 3^14 copies would be ~1.9e7 vertices + triangles, over the
  // budget of a small file. (Kept modest: lib3mf's own reading time grows
  // with the number of instances.)
  std::string resources =
      R"(<object id="1" type="model"><mesh><vertices><vertex x="0" y="0" z="0"/>)"
      R"(<vertex x="1" y="0" z="0"/><vertex x="0" y="1" z="0"/></vertices>)"
      R"(<triangles><triangle v1="0" v2="1" v3="2"/></triangles></mesh></object>)";
  for (int level = 2; level <= 15; ++level) {
    resources += "<object id=\"" + std::to_string(level) + "\" type=\"model\"><components>";
    for (int k = 0; k < 3; ++k)
      resources += "<component objectid=\"" + std::to_string(level - 1) + "\"/>";
    resources += "</components></object>";
  }
  testing::TempDir dir;
  write_bytes_atomically(dir / "bomb.3mf",
                   package_3mf(model_xml("millimeter", resources, R"(<item objectid="15"/>)")));
  expect_io_error_with_path(dir / "bomb.3mf");
  // One level of instancing is fine and really instances.
  write_bytes_atomically(dir / "ok.3mf",
                   package_3mf(model_xml("millimeter", resources, R"(<item objectid="2"/>)")));
  TriMesh m = read_3mf(dir / "ok.3mf");
  EXPECT_EQ(m.num_vertices(), 9u);
  EXPECT_EQ(m.num_faces(), 3u);
}

TEST(ThreeMf, TruncationsAndBitFlipsGiveOnlyHairfabErrors) {
  testing::TempDir dir;
  write_3mf(colored_box(), dir / "box.3mf");
  std::vector<char> bytes = read_file_bytes(dir / "box.3mf");
  const auto path = dir / "m.3mf";
  auto parse = [&](std::span<const char> b) {
    write_bytes_atomically(path, std::string_view(b.data(), b.size()));
    TriMesh m = read_3mf(path);
    m.validate();  // whatever comes back is a consistent mesh
  };
  testing::expect_truncations_are_safe(bytes, parse, /*step=*/bytes.size() / 40 + 1);
  testing::expect_bit_flips_are_safe(bytes, parse, /*trials=*/60, /*flips_per_trial=*/2);
}

}  // namespace
}  // namespace hairfab::io
