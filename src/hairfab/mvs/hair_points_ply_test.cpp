#include "hairfab/mvs/hair_points_ply.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "hairfab/io/ply.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

std::vector<HairPoint> random_points(std::size_t n) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<HairPoint> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].position = {u(rng) * 100, u(rng), u(rng) * 1e-3f};
    out[i].normal = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
    out[i].direction = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
    out[i].confidence = 0.5f * (u(rng) + 1);
    out[i].view = int(i % 37);
  }
  return out;
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

TEST(HairPointsPly, RoundTripIsExact) {
  const testing::TempDir dir;
  const auto points = random_points(257);
  write_hair_points(points, LengthUnit::kCentimeter, dir / "points.ply");
  const auto back = read_hair_points(dir / "points.ply");
  ASSERT_EQ(back.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(back[i].position, points[i].position) << i;
    EXPECT_EQ(back[i].normal, points[i].normal) << i;
    EXPECT_EQ(back[i].direction, points[i].direction) << i;
    EXPECT_EQ(back[i].confidence, points[i].confidence) << i;
    EXPECT_EQ(back[i].view, points[i].view) << i;
  }
  // A point cloud with normals to other tools: the unit and the standard names.
  const std::string bytes = file_bytes(dir / "points.ply");
  const io::PlyFile ply = io::parse_ply(testing::as_span(bytes), "points.ply");
  const io::PlyElement* v = ply.find("vertex");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->count, points.size());
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "dx", "dy", "dz", "confidence", "view"})
    EXPECT_NE(v->find(name), nullptr) << name;
  EXPECT_NE(bytes.find(io::ply_unit_comment(LengthUnit::kCentimeter)), std::string::npos);
  // No points: an empty, valid file.
  write_hair_points({}, LengthUnit::kUnknown, dir / "empty.ply");
  EXPECT_TRUE(read_hair_points(dir / "empty.ply").empty());
}

TEST(HairPointsPly, TruncatedFileIsIoError) {
  const testing::TempDir dir;
  write_hair_points(random_points(20), LengthUnit::kMillimeter, dir / "points.ply");
  const std::string bytes = file_bytes(dir / "points.ply");
  for (std::size_t keep : {bytes.size() - 1, bytes.size() - 44, bytes.size() / 2, std::size_t(10), std::size_t(0)}) {
    write_bytes(dir / "cut.ply", bytes.substr(0, keep));
    EXPECT_THROW(read_hair_points(dir / "cut.ply"), IoError) << "kept " << keep << " of " << bytes.size();
  }
  EXPECT_THROW(read_hair_points(dir / "missing.ply"), IoError);
}

TEST(HairPointsPly, MissingPropertiesAreNamed) {
  const testing::TempDir dir;
  // A plain point cloud with normals but no strand directions.
  io::PlyFile ply;
  io::PlyElement vertex;
  vertex.name = "vertex";
  vertex.count = 3;
  for (const char* name : {"x", "y", "z", "nx", "ny", "nz", "confidence"})
    vertex.properties.push_back(io::PlyProperty::generate<float>(name, 3, [](std::size_t i) { return float(i); }));
  vertex.properties.push_back(io::PlyProperty::generate<std::int32_t>("view", 3, [](std::size_t) { return 0; }));
  ply.elements.push_back(vertex);
  write_bytes(dir / "plain.ply", io::serialize_ply(ply));
  testing::expect_io_error([&] { read_hair_points(dir / "plain.ply"); }, "'dx'");

  // No vertex element at all.
  io::PlyFile faces;
  io::PlyElement f;
  f.name = "face";
  f.count = 1;
  f.properties.push_back(io::PlyProperty::generate<float>("x", 1, [](std::size_t) { return 0.f; }));
  faces.elements.push_back(f);
  write_bytes(dir / "faces.ply", io::serialize_ply(faces));
  testing::expect_io_error([&] { read_hair_points(dir / "faces.ply"); }, "vertex");
}

}  // namespace
}  // namespace hairfab
