#include "hairfab/io/colmap_binary.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/colmap.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

using testing::as_span;
using testing::put;

// Six views on a ring, every camera model (OPENCV twice), each camera's
// coefficients only those its model has (the others do not survive a
// file); 15 points seen by 0 to 6 views, the pixels their projections.
Scene make_scene_with_points() {
  const CameraModel models[] = {CameraModel::kSimplePinhole, CameraModel::kPinhole,
                                CameraModel::kSimpleRadial,  CameraModel::kRadial,
                                CameraModel::kOpenCV,        CameraModel::kOpenCV};
  Scene scene;
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6;
    const Eigen::Vector3d eye(2.5 * std::cos(a), 0.3 * std::sin(2 * a), 2.5 * std::sin(a));
    View v;
    v.camera = Camera::look_at(eye, {0, 0.1, 0}, {0, 1, 0}, 40 + 2 * i, 320 + 8 * i, 240);
    Camera& c = v.camera;
    c.model = models[i];
    if (!camera_model_has_one_focal(c.model)) c.fy *= 1.01 + 0.001 * i;
    c.cx += 0.375 * i;
    c.k1 = -0.05 - 0.01 * i;
    c.k2 = 0.01 * i;
    c.p1 = 1e-3 * i;
    c.p2 = -5e-4 * i;
    c.set_params(c.params());  // zero what the model lacks
    v.image_name = "sub dir/img_" + std::to_string(i) + ".png";
    scene.views.push_back(v);
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int j = 0; j < 15; ++j) {
    ScenePoint p;
    p.xyz = Eigen::Vector3d(u(rng), u(rng), u(rng));
    p.rgb = {std::uint8_t(17 * j), std::uint8_t(255 - 3 * j), std::uint8_t(j % 2 ? 255 : 0)};
    p.error = j == 3 ? -1.0 : 0.1 + 0.05 * j;  // COLMAP's -1: not computed
    for (std::uint32_t k = 0; k < 6; ++k)
      if (j == 14 || (j != 0 && (j + k) % 3 != 0)) {
        const auto px = scene.views[k].camera.project(p.xyz);
        p.track.push_back({k, px ? *px : Eigen::Vector2d(1.25, 2.5)});
      }
    scene.points.push_back(p);
  }
  return scene;
}

// Images need names without spaces for the text format.
Scene text_safe(Scene scene) {
  for (View& v : scene.views)
    for (char& ch : v.image_name)
      if (ch == ' ') ch = '_';
  return scene;
}

// Field by field; every number exact except the rotation (and, where COLMAP
// itself parsed text, `rel` relative slack on the other doubles).
void expect_same_scene(const Scene& a, const Scene& b, double rotation_tol, double rel = 0) {
  auto near = [rel](double x, double y) { return x == y || std::abs(x - y) <= rel * std::abs(x); };
  ASSERT_EQ(a.views.size(), b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) {
    const Camera &ca = a.views[i].camera, &cb = b.views[i].camera;
    SCOPED_TRACE("view " + std::to_string(i));
    EXPECT_EQ(a.views[i].image_name, b.views[i].image_name);
    EXPECT_EQ(a.views[i].mask_name, b.views[i].mask_name);
    EXPECT_EQ(ca.model, cb.model);
    EXPECT_EQ(ca.width, cb.width);
    EXPECT_EQ(ca.height, cb.height);
    const double pa[] = {ca.fx, ca.fy, ca.cx, ca.cy, ca.k1, ca.k2, ca.p1, ca.p2};
    const double pb[] = {cb.fx, cb.fy, cb.cx, cb.cy, cb.k1, cb.k2, cb.p1, cb.p2};
    for (int k = 0; k < 8; ++k)
      EXPECT_TRUE(near(pa[k], pb[k])) << k << ": " << pa[k] << " vs " << pb[k];
    EXPECT_LE((ca.rotation - cb.rotation).cwiseAbs().maxCoeff(), rotation_tol);
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(near(ca.translation[k], cb.translation[k]));
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t j = 0; j < a.points.size(); ++j) {
    const ScenePoint &pa = a.points[j], &pb = b.points[j];
    SCOPED_TRACE("point " + std::to_string(j));
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(near(pa.xyz[k], pb.xyz[k]));
    EXPECT_EQ(pa.rgb, pb.rgb);
    EXPECT_TRUE(near(pa.error, pb.error));
    ASSERT_EQ(pa.track.size(), pb.track.size());
    for (std::size_t k = 0; k < pa.track.size(); ++k) {
      EXPECT_EQ(pa.track[k].view, pb.track[k].view);
      EXPECT_TRUE(near(pa.track[k].pixel.x(), pb.track[k].pixel.x()));
      EXPECT_TRUE(near(pa.track[k].pixel.y(), pb.track[k].pixel.y()));
    }
  }
}

std::string file_bytes(const std::filesystem::path& path) {
  const std::vector<char> b = read_file_bytes(path);
  return {b.begin(), b.end()};
}

struct BinaryModel {
  std::string cameras, images, points;
};

BinaryModel binary_of(const Scene& scene) {
  testing::TempDir dir;
  write_colmap_binary(scene, dir.path());
  return {file_bytes(dir / "cameras.bin"), file_bytes(dir / "images.bin"),
          file_bytes(dir / "points3D.bin")};
}

Scene parse(const BinaryModel& m) {
  return parse_colmap_binary(as_span(m.cameras), as_span(m.images), as_span(m.points));
}

// A one-camera model written byte by byte from COLMAP's layout (not by
// write_colmap_binary): an OPENCV camera, one image with two 2D points of
// which the second (with_unobserved) or only one sees point 1.
//   cameras.bin  0 count | 8 camera_id | 12 model_id | 16 width | 24 height | 32 params
//   images.bin   0 count | 8 image_id | 12 qw qx qy qz | 44 tx ty tz | 68 camera_id |
//                72 "a b.png\0" | 80 num_points2D | 88 (x y point3D_id)...
//   points3D.bin 0 count | 8 point3D_id | 16 xyz | 40 rgb | 43 error | 51 track_length |
//                59 (image_id point2D_idx)...
BinaryModel handmade(bool with_unobserved) {
  BinaryModel m;
  append_pod<std::uint64_t>(m.cameras, 1);
  append_pod<std::uint32_t>(m.cameras, 1);
  append_pod<std::int32_t>(m.cameras, 4);  // OPENCV
  append_pod<std::uint64_t>(m.cameras, 640);
  append_pod<std::uint64_t>(m.cameras, 480);
  for (double p : {500.0, 510.0, 320.5, 240.25, -0.1, 0.02, 0.001, -0.002})
    append_pod<double>(m.cameras, p);

  append_pod<std::uint64_t>(m.images, 1);
  append_pod<std::uint32_t>(m.images, 1);
  for (double x : {0.5, 0.5, 0.5, 0.5, 1.0, 2.0, 3.0}) append_pod<double>(m.images, x);
  append_pod<std::uint32_t>(m.images, 1);
  m.images.append("a b.png", 8);  // with its NUL
  append_pod<std::uint64_t>(m.images, with_unobserved ? 2 : 1);
  if (with_unobserved) {
    append_pod<double>(m.images, 10.5);
    append_pod<double>(m.images, 20.25);
    append_pod<std::uint64_t>(m.images, std::numeric_limits<std::uint64_t>::max());  // none
  }
  append_pod<double>(m.images, 30.5);
  append_pod<double>(m.images, 40.75);
  append_pod<std::uint64_t>(m.images, 1);

  append_pod<std::uint64_t>(m.points, 1);
  append_pod<std::uint64_t>(m.points, 1);
  for (double x : {0.1, 0.2, 0.3}) append_pod<double>(m.points, x);
  for (std::uint8_t c : {255, 128, 0}) append_pod<std::uint8_t>(m.points, c);
  append_pod<double>(m.points, 0.5);
  append_pod<std::uint64_t>(m.points, 1);
  append_pod<std::uint32_t>(m.points, 1);
  append_pod<std::uint32_t>(m.points, with_unobserved ? 1 : 0);
  return m;
}

TEST(ColmapBinary, ReadsColmapsLayoutAndWritesItBack) {
  const Scene s = parse(handmade(true));
  ASSERT_EQ(s.views.size(), 1u);
  const Camera& c = s.views[0].camera;
  EXPECT_EQ(s.views[0].image_name, "a b.png");
  EXPECT_EQ(c.model, CameraModel::kOpenCV);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.params(), (std::vector<double>{500, 510, 320.5, 240.25, -0.1, 0.02, 0.001, -0.002}));
  const Eigen::Matrix3d r = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5).toRotationMatrix();
  EXPECT_EQ(c.rotation, r);
  EXPECT_EQ(c.translation, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(s.points.size(), 1u);
  const ScenePoint& p = s.points[0];
  EXPECT_EQ(p.xyz, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(p.rgb, (std::array<std::uint8_t, 3>{255, 128, 0}));
  EXPECT_EQ(p.error, 0.5);
  ASSERT_EQ(p.track.size(), 1u);
  EXPECT_EQ(p.track[0].view, 0u);
  EXPECT_EQ(p.track[0].pixel, Eigen::Vector2d(30.5, 40.75));  // point2D_idx 1, not 0
  // The writer lays out the same bytes, less the 2D point no track uses.
  const BinaryModel written = binary_of(s), expected = handmade(false);
  EXPECT_EQ(written.cameras, expected.cameras);
  EXPECT_EQ(written.images, expected.images);
  EXPECT_EQ(written.points, expected.points);
  // Without points3D.bin: the same views, no points.
  const BinaryModel m = handmade(true);
  const Scene no_points = parse_colmap_binary(as_span(m.cameras), as_span(m.images));
  EXPECT_EQ(no_points.views.size(), 1u);
  EXPECT_TRUE(no_points.points.empty());
}

TEST(ColmapBinary, WriteThenReadGivesTheScene) {
  const Scene scene = make_scene_with_points();
  testing::TempDir dir;
  write_colmap_binary(scene, dir / "sparse");
  expect_same_scene(read_colmap_binary(dir / "sparse"), scene, 1e-15);
  expect_same_scene(read_colmap_model(dir / "sparse"), scene, 1e-15);
  write_colmap_binary(Scene{}, dir / "empty");
  const Scene empty = read_colmap_binary(dir / "empty");
  EXPECT_TRUE(empty.views.empty() && empty.points.empty());
}

// Text and binary of one scene read to the same Scene, bit for bit: both
// writers store the same doubles (text in shortest round-trip form); the
// text reader's points3D.txt gives the scene's points.
TEST(ColmapBinary, TextAndBinaryReadTheSame) {
  const Scene scene = text_safe(make_scene_with_points());
  testing::TempDir dir;
  write_colmap_text(scene, dir / "txt");
  write_colmap_binary(scene, dir / "bin");
  const Scene text = read_colmap_text(dir / "txt"), binary = read_colmap_binary(dir / "bin");
  expect_same_scene(text, binary, 0);
  expect_same_scene(text, scene, 1e-15);
  EXPECT_EQ(text.points.size(), 15u);
  EXPECT_EQ(text.points[14].track.size(), 6u);
  expect_same_scene(read_colmap_model(dir / "txt"), binary, 0);
  // Reading back and writing again gives the same bytes, but for the last
  // bits of some quaternions (rotation -> quaternion -> rotation is not exact).
  const BinaryModel once = binary_of(binary), twice = binary_of(parse(once));
  EXPECT_EQ(once.cameras, twice.cameras);
  EXPECT_EQ(once.images.size(), twice.images.size());
  EXPECT_EQ(once.points, twice.points);
  expect_same_scene(parse(twice), binary, 1e-15);
}

constexpr const char* kCameras = "3 PINHOLE 640 480 500 510 320 240\n";
constexpr const char* kImages =
    "7 1 0 0 0 0 0 1 3 b.png\n"
    "1.5 2.5 -1 3.5 4.5 12\n"
    "2 1 0 0 0 0 0 2 3 a.png\n"
    "5.5 6.5 12\n";
constexpr const char* kPoints =
    "# 3D point list\n"
    "12 0.1 0.2 0.3 255 0 7 0.75 7 1 2 0\n"
    "4 1 2 3 1 2 3 -1\n";

TEST(ColmapText, ReadsPoints3DInIdOrder) {
  const std::string cameras = kCameras, images = kImages, points = kPoints;
  const Scene s = parse_colmap_text(as_span(cameras), as_span(images), as_span(points));
  ASSERT_EQ(s.views.size(), 2u);
  EXPECT_EQ(s.views[0].image_name, "a.png");  // IMAGE_ID 2 before 7
  EXPECT_EQ(s.views[1].image_name, "b.png");
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.points[0].xyz, Eigen::Vector3d(1, 2, 3));  // POINT3D_ID 4 before 12
  EXPECT_EQ(s.points[0].error, -1);
  EXPECT_TRUE(s.points[0].track.empty());
  const ScenePoint& p = s.points[1];
  EXPECT_EQ(p.rgb, (std::array<std::uint8_t, 3>{255, 0, 7}));
  EXPECT_EQ(p.error, 0.75);
  ASSERT_EQ(p.track.size(), 2u);
  EXPECT_EQ(p.track[0].view, 1u);
  EXPECT_EQ(p.track[0].pixel, Eigen::Vector2d(3.5, 4.5));
  EXPECT_EQ(p.track[1].view, 0u);
  EXPECT_EQ(p.track[1].pixel, Eigen::Vector2d(5.5, 6.5));
  // The same model from a folder; points3D.txt is optional.
  testing::TempDir dir;
  write_bytes_atomically(dir / "cameras.txt", cameras);
  write_bytes_atomically(dir / "images.txt", images);
  EXPECT_TRUE(read_colmap_text(dir.path()).points.empty());
  write_bytes_atomically(dir / "points3D.txt", points);
  EXPECT_EQ(read_colmap_model(dir.path()).points.size(), 2u);
}

TEST(ColmapText, Points3DErrorsNameFileAndLine) {
  const std::string cameras = kCameras, images = kImages;
  auto expect = [&](const std::string& points, const std::string& needle, std::uint64_t line) {
    try {
      parse_colmap_text(as_span(cameras), as_span(images), as_span(points));
      ADD_FAILURE() << "no error; expected '" << needle << "'";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("points3D.txt"), std::string::npos) << e.what();
      EXPECT_EQ(e.where().line, line) << e.what();
    }
  };
  expect("1 0 0 0 1 2 3 0.5 9 0\n", "IMAGE_ID 9, which is not in images.txt", 1);
  expect("1 0 0 0 1 2 3 0.5 7 2\n", "POINT2D_IDX 2 of IMAGE_ID 7, which has 2", 1);
  expect("1 0 0 0 1 2 256 0.5\n", "B 256 is outside 0..255", 1);
  expect("1 0 0 0 1 2 3 0.5 7\n", "got 9 fields", 1);
  expect("1 0 0 0 1 2 3\n", "got 7 fields", 1);
  expect("1 0 0 0 1 2 3 0.5\n#\n1 0 0 0 1 2 3 0.5\n", "duplicate POINT3D_ID 1", 3);
  expect("1 0 nan 0 1 2 3 0.5\n", "Y is not finite", 1);
  expect("-2 0 0 0 1 2 3 0.5\n", "negative", 1);
}

// What a parse that succeeds returns is a usable Scene.
void expect_valid(const Scene& s) {
  for (const View& v : s.views) EXPECT_NO_THROW(v.camera.validate());
  for (const ScenePoint& p : s.points) {
    EXPECT_TRUE(p.xyz.allFinite());
    for (const PointObservation& o : p.track) {
      EXPECT_LT(o.view, s.views.size());
      EXPECT_TRUE(o.pixel.allFinite());
    }
  }
}

// The text reader's points3D.txt faces the same mutations as its other files.
TEST(ColmapText, Points3DTruncationsAndBitFlipsGiveOnlyHairfabErrors) {
  const Scene scene = text_safe(make_scene_with_points());
  testing::TempDir dir;
  write_colmap_text(scene, dir.path());
  const std::string cameras = file_bytes(dir / "cameras.txt"),
                    images = file_bytes(dir / "images.txt"),
                    points = file_bytes(dir / "points3D.txt");
  auto parse_points = [&](std::span<const char> b) {
    expect_valid(parse_colmap_text(as_span(cameras), as_span(images), b));
  };
  testing::expect_truncations_are_safe(as_span(points), parse_points);
  testing::expect_bit_flips_are_safe(as_span(points), parse_points, 1000);
  // images.txt now carries the POINTS2D the tracks name.
  testing::expect_bit_flips_are_safe(
      as_span(images),
      [&](std::span<const char> b) {
        expect_valid(parse_colmap_text(as_span(cameras), b, as_span(points)));
      },
      1000);
}

// parse(m) must throw an IoError naming `source`, an offset and `needle`.
void expect_model_error(const BinaryModel& m, const std::string& source,
                        const std::string& needle) {
  try {
    parse(m);
    ADD_FAILURE() << "no error; expected '" << needle << "'";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(source), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_TRUE(e.where().byte_offset.has_value()) << what;
  }
}

TEST(ColmapBinary, UnsupportedAndBadFieldsNameFileAndField) {
  const BinaryModel good = handmade(true);
  auto with = [&](auto mutate) {
    BinaryModel m = good;
    mutate(m);
    return m;
  };
  expect_model_error(with([](BinaryModel& m) { put<std::int32_t>(m.cameras, 12, 6); }),
                     "cameras.bin", "camera model FULL_OPENCV is not supported");
  expect_model_error(with([](BinaryModel& m) { put<std::int32_t>(m.cameras, 12, 5); }),
                     "cameras.bin", "OPENCV_FISHEYE is not supported");
  expect_model_error(with([](BinaryModel& m) { put<std::int32_t>(m.cameras, 12, 99); }),
                     "cameras.bin", "unknown camera model_id 99");
  expect_model_error(with([](BinaryModel& m) { put<std::int32_t>(m.cameras, 12, -1); }),
                     "cameras.bin", "unknown camera model_id -1");
  expect_model_error(with([](BinaryModel& m) { put<std::uint64_t>(m.cameras, 16, 0); }),
                     "cameras.bin", "outside 1..65536");
  expect_model_error(with([](BinaryModel& m) { put<double>(m.cameras, 32 + 5 * 8, NAN); }),
                     "cameras.bin", "parameter k2 is not finite");
  expect_model_error(with([](BinaryModel& m) { put<double>(m.cameras, 32, -500.0); }),
                     "cameras.bin", "invalid camera");
  expect_model_error(with([](BinaryModel& m) { m.cameras.push_back('\0'); }), "cameras.bin",
                     "1 byte after the last of the 1 cameras");
  expect_model_error(with([](BinaryModel& m) { put<std::uint32_t>(m.images, 68, 2); }),
                     "images.bin", "camera_id 2 is not in cameras.bin");
  expect_model_error(with([](BinaryModel& m) {
                       for (int k = 0; k < 4; ++k) put<double>(m.images, 12 + 8 * k, 0.0);
                     }),
                     "images.bin", "quaternion");
  expect_model_error(with([](BinaryModel& m) { put<double>(m.images, 44, INFINITY); }),
                     "images.bin", "image 1 tx is not finite");
  expect_model_error(with([](BinaryModel& m) { put<std::uint32_t>(m.points, 59, 9); }),
                     "points3D.bin", "track names image_id 9, which is not in images.bin");
  expect_model_error(with([](BinaryModel& m) { put<std::uint32_t>(m.points, 63, 2); }),
                     "points3D.bin", "point2D_idx 2 of image 1, which has 2 points2D");
  expect_model_error(with([](BinaryModel& m) { put<double>(m.points, 43, NAN); }), "points3D.bin",
                     "point 1 error is not finite");
  // Duplicate ids: the same record twice, the count raised to 2.
  expect_model_error(with([](BinaryModel& m) {
                       m.cameras += m.cameras.substr(8);
                       put<std::uint64_t>(m.cameras, 0, 2);
                     }),
                     "cameras.bin", "duplicate camera_id 1");
  expect_model_error(with([](BinaryModel& m) {
                       m.points += m.points.substr(8);
                       put<std::uint64_t>(m.points, 0, 2);
                     }),
                     "points3D.bin", "duplicate point3D_id 1");
}

// A count the file cannot hold is refused before anything is allocated or
// looped over, naming the file and the field.
TEST(ColmapBinary, AbsurdCountsAreRefusedBeforeAllocating) {
  const BinaryModel good = handmade(true);
  auto with = [&](auto mutate) {
    BinaryModel m = good;
    mutate(m);
    return m;
  };
  const std::uint64_t huge[] = {std::uint64_t(1) << 62, std::uint64_t(1) << 60,
                                std::numeric_limits<std::uint64_t>::max()};
  for (std::uint64_t n : huge) {
    SCOPED_TRACE(n);
    expect_model_error(with([n](BinaryModel& m) { put<std::uint64_t>(m.cameras, 0, n); }),
                       "cameras.bin", "num_cameras: count " + std::to_string(n));
    expect_model_error(with([n](BinaryModel& m) { put<std::uint64_t>(m.images, 0, n); }),
                       "images.bin", "num_images: count " + std::to_string(n));
    expect_model_error(with([n](BinaryModel& m) { put<std::uint64_t>(m.images, 80, n); }),
                       "images.bin", "image 1 num_points2D: count " + std::to_string(n));
    expect_model_error(with([n](BinaryModel& m) { put<std::uint64_t>(m.points, 0, n); }),
                       "points3D.bin", "num_points3D: count " + std::to_string(n));
    expect_model_error(with([n](BinaryModel& m) { put<std::uint64_t>(m.points, 51, n); }),
                       "points3D.bin", "point 1 track_length: count " + std::to_string(n));
  }
  // A name whose NUL is not in the file (long enough that the count is not
  // what gives it away).
  expect_model_error(with([](BinaryModel& m) {
                       m.images.resize(72);
                       m.images.append(200, 'x');
                     }),
                     "images.bin", "image 1: name has no terminating NUL in the 200 bytes left");
}

// Every prefix of each file, the others whole, is an IoError: the counts
// announce more than a prefix holds. Checked for every byte offset.
TEST(ColmapBinary, EveryTruncationIsAnIoError) {
  for (const BinaryModel& model : {handmade(true), binary_of(make_scene_with_points())}) {
    for (std::string BinaryModel::*file :
         {&BinaryModel::cameras, &BinaryModel::images, &BinaryModel::points}) {
      const std::size_t size = (model.*file).size();
      for (std::size_t n = 0; n < size; ++n) {
        BinaryModel m = model;
        (m.*file).resize(n);
        try {
          parse(m);
          ADD_FAILURE() << "a prefix of " << n << " of " << size << " bytes parsed";
          return;
        } catch (const IoError&) {
        } catch (const std::exception& e) {
          ADD_FAILURE() << "prefix of " << n << " bytes threw a non-IoError: " << e.what();
          return;
        }
      }
    }
  }
  // Through real files too, every 7th prefix of images.bin.
  testing::TempDir dir;
  write_colmap_binary(make_scene_with_points(), dir.path());
  const std::string images = file_bytes(dir / "images.bin");
  for (std::size_t n = 0; n < images.size(); n += 7) {
    write_bytes_atomically(dir / "images.bin", std::string_view(images.data(), n));
    EXPECT_THROW(read_colmap_binary(dir.path()), IoError) << n;
    EXPECT_THROW(read_colmap_model(dir.path()), IoError) << n;
  }
}

// Random bit flips give an IoError or a valid Scene; nothing else, no hang
// (a flipped count is refused against the file's size before any loop).
TEST(ColmapBinary, BitFlipsGiveIoErrorsOrValidScenes) {
  const BinaryModel model = binary_of(make_scene_with_points());
  for (std::string BinaryModel::*file :
       {&BinaryModel::cameras, &BinaryModel::images, &BinaryModel::points}) {
    for (int flips : {1, 4}) {
      testing::expect_bit_flips_are_safe(
          as_span(model.*file),
          [&](std::span<const char> b) {
            BinaryModel m = model;
            (m.*file).assign(b.data(), b.size());
            try {
              expect_valid(parse(m));
            } catch (const hairfab::Error& e) {
              if (!dynamic_cast<const IoError*>(&e))
                ADD_FAILURE() << "not an IoError: " << e.what();
              throw;
            }
          },
          1000, flips, 11 + flips);
    }
  }
}

TEST(ColmapBinary, WriterRejectsWhatColmapCannotHold) {
  testing::TempDir dir;
  Scene s = make_scene_with_points();
  s.views[1].image_name = std::string("nul\0name.png", 12);
  EXPECT_THROW(write_colmap_binary(s, dir.path()), InvalidArgument);
  s = make_scene_with_points();
  s.points[2].track.push_back({6, {1, 1}});  // no view 6
  EXPECT_THROW(write_colmap_binary(s, dir.path()), InvalidArgument);
  EXPECT_THROW(write_colmap_text(text_safe(s), dir.path()), InvalidArgument);
  s = make_scene_with_points();
  s.points[0].xyz.x() = NAN;
  EXPECT_THROW(write_colmap_binary(s, dir.path()), InvalidArgument);
  s = make_scene_with_points();
  s.views[3].camera.fy += 1;  // RADIAL has one focal length
  EXPECT_THROW(write_colmap_binary(s, dir.path()), InvalidArgument);
  // Spaces are fine in binary names (the text writer refuses them).
  s = make_scene_with_points();
  EXPECT_NO_THROW(write_colmap_binary(s, dir / "spaces"));
  EXPECT_THROW(write_colmap_text(s, dir / "spaces_txt"), InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(dir / "cameras.bin"));  // nothing half-written
}

TEST(ColmapModel, PicksTheFormatOrNamesTheFolder) {
  testing::TempDir dir;
  try {
    read_colmap_model(dir.path());
    ADD_FAILURE() << "empty folder read";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), dir.path().string());
    EXPECT_NE(std::string(e.what()).find("cameras.bin and images.bin"), std::string::npos);
  }
  EXPECT_THROW(read_colmap_model(dir / "missing"), IoError);
  // COLMAP's sparse/0: the error points there.
  const Scene scene = text_safe(make_scene_with_points());
  write_colmap_binary(scene, dir / "0");
  try {
    read_colmap_model(dir.path());
    ADD_FAILURE() << "folder without a model read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("sparse/0"), std::string::npos) << e.what();
  }
  // Both formats in one folder: binary wins (COLMAP's own choice).
  Scene other = scene;
  other.views.resize(2);
  other.points.clear();
  write_colmap_text(other, dir / "0");
  EXPECT_EQ(read_colmap_model(dir / "0").views.size(), scene.views.size());
  std::filesystem::remove(dir / "0" / "images.bin");
  EXPECT_EQ(read_colmap_model(dir / "0").views.size(), 2u);
}

// The colmap executable on PATH, or empty.
std::filesystem::path find_colmap() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const std::filesystem::path exe = std::filesystem::path(d.empty() ? "." : d) / "colmap";
    if (::access(exe.c_str(), X_OK) == 0) return exe;
  }
  return {};
}

void run_model_converter(const std::filesystem::path& colmap, const std::filesystem::path& in,
                         const std::filesystem::path& out, const char* type) {
  std::filesystem::create_directories(out);
  const std::filesystem::path log = out.parent_path() / (out.filename().string() + ".log");
  const std::string command = "'" + colmap.string() + "' model_converter --input_path '" +
                              in.string() + "' --output_path '" + out.string() +
                              "' --output_type " + type + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream text(log);
  std::stringstream output;
  output << text.rdbuf();
  ASSERT_EQ(rc, 0) << command << "\n" << output.str();
}

// COLMAP itself converts our text model to binary and our binary model to
// text, and we read back the scene (COLMAP 3.8 reorders images and points:
// its hash maps; the id order undoes that). COLMAP parses text with stold,
// so the doubles it read from text may differ from ours in the last bit.
TEST(ColmapBinary, ColmapModelConverterAgrees) {
  const std::filesystem::path colmap = find_colmap();
  if (colmap.empty()) GTEST_SKIP() << "colmap is not on PATH (apt install colmap)";
  const Scene scene = text_safe(make_scene_with_points());
  testing::TempDir dir;
  write_colmap_text(scene, dir / "ours_txt");
  run_model_converter(colmap, dir / "ours_txt", dir / "colmap_bin", "BIN");
  expect_same_scene(read_colmap_binary(dir / "colmap_bin"), scene, 1e-15, 1e-15);
  write_colmap_binary(scene, dir / "ours_bin");
  run_model_converter(colmap, dir / "ours_bin", dir / "colmap_txt", "TXT");
  expect_same_scene(read_colmap_text(dir / "colmap_txt"), scene, 1e-15, 1e-15);
  expect_same_scene(read_colmap_model(dir / "colmap_txt"), read_colmap_model(dir / "colmap_bin"),
                    1e-15, 1e-15);
}

}  // namespace
}  // namespace hairfab::io
