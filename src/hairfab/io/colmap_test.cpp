#include "hairfab/io/colmap.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

// 8 cameras on a ring around the origin, alternating the three models.
Scene make_ring_scene() {
  Scene scene;
  for (int i = 0; i < 8; ++i) {
    double a = 2 * M_PI * i / 8;
    Eigen::Vector3d eye(3 * std::cos(a), 0.4 * std::sin(3 * a), 3 * std::sin(a));
    View v;
    v.camera = Camera::look_at(eye, {0.1, 0.2, -0.1}, {0, 1, 0}, 35 + i, 640 + 16 * i, 480);
    switch (i % 3) {
      case 0:
        v.camera.model = CameraModel::kPinhole;
        v.camera.fy *= 1.01;
        break;
      case 1:
        v.camera.model = CameraModel::kSimplePinhole;
        break;
      case 2:
        v.camera.model = CameraModel::kSimpleRadial;
        v.camera.k1 = -0.03 * i;
        break;
    }
    v.camera.cx += 0.25 * i;
    v.image_name = "img_" + std::to_string(i) + ".png";
    scene.views.push_back(v);
  }
  return scene;
}

using testing::as_span;

TEST(ColmapText, RingRoundTripKeepsPosesAndProjections) {
  Scene scene = make_ring_scene();
  testing::TempDir dir;
  write_colmap_text(scene, dir / "sparse");
  EXPECT_TRUE(std::filesystem::exists(dir / "sparse/points3D.txt"));
  Scene back = read_colmap_text(dir / "sparse");
  ASSERT_EQ(back.views.size(), scene.views.size());
  const Eigen::Vector3d x(0.3, -0.2, 0.15);
  for (std::size_t i = 0; i < scene.views.size(); ++i) {
    const Camera &a = scene.views[i].camera, &b = back.views[i].camera;
    EXPECT_EQ(back.views[i].image_name, scene.views[i].image_name);
    EXPECT_EQ(b.model, a.model);
    EXPECT_EQ(b.width, a.width);
    EXPECT_EQ(b.height, a.height);
    EXPECT_EQ(b.fx, a.fx);  // shortest round-trip text: exact
    EXPECT_EQ(b.fy, a.fy);
    EXPECT_EQ(b.cx, a.cx);
    EXPECT_EQ(b.cy, a.cy);
    EXPECT_EQ(b.k1, a.k1);
    EXPECT_LT((b.rotation - a.rotation).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((b.translation - a.translation).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((b.center() - a.center()).norm(), 1e-9);
    auto pa = a.project(x), pb = b.project(x);
    ASSERT_TRUE(pa && pb);
    EXPECT_LT((*pa - *pb).norm(), 1e-9);
  }
}

constexpr const char* kCameras =
    "# Camera list with one line of data per camera:\n"
    "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
    "# Number of cameras: 2\n"
    "\n"
    "7 SIMPLE_RADIAL 3072 2304 2559.81 1536 1152 -0.0204997\r\n"
    "  2 PINHOLE 640 480 500 510 320 240\n";

constexpr const char* kImages =
    "# Image list with two lines of data per image:\n"
    "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
    "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
    "# Number of images: 3, mean observations per image: 1\n"
    "1 0.851773 0.0165051 0.503764 -0.142941 -0.737434 1.02973 3.74354 7 P1180141.JPG\n"
    "2362.39 248.498 58396 1784.7 268.254 59027 1784.7 268.254 -1\n"
    "2 1 0 0 0 0 0 2 2 sub/dir/b.png\n"
    "\n"
    "\n"
    "# a comment between images\n"
    "5 0 0 0 2 1 2 3 2 name with spaces.png\n";  // no POINTS2D line at end of file

TEST(ColmapText, ParsesHandWrittenModel) {
  Scene s = parse_colmap_text(as_span(kCameras), as_span(kImages));
  ASSERT_EQ(s.views.size(), 3u);
  const Camera& c0 = s.views[0].camera;
  EXPECT_EQ(s.views[0].image_name, "P1180141.JPG");
  EXPECT_EQ(c0.model, CameraModel::kSimpleRadial);
  EXPECT_EQ(c0.width, 3072);
  EXPECT_EQ(c0.height, 2304);
  EXPECT_EQ(c0.fx, 2559.81);
  EXPECT_EQ(c0.fy, 2559.81);
  EXPECT_EQ(c0.cx, 1536);
  EXPECT_EQ(c0.k1, -0.0204997);
  Eigen::Quaterniond q(0.851773, 0.0165051, 0.503764, -0.142941);
  EXPECT_LT((c0.rotation - q.normalized().toRotationMatrix()).norm(), 1e-12);
  EXPECT_EQ(c0.translation, Eigen::Vector3d(-0.737434, 1.02973, 3.74354));
  // The empty POINTS2D line of image 2 is consumed, not mistaken for a gap.
  EXPECT_EQ(s.views[1].image_name, "sub/dir/b.png");
  EXPECT_EQ(s.views[1].camera.model, CameraModel::kPinhole);
  EXPECT_EQ(s.views[1].camera.fy, 510);
  EXPECT_TRUE(s.views[1].camera.rotation.isIdentity(0));
  EXPECT_EQ(s.views[2].image_name, "name with spaces.png");
  // A non-unit quaternion is normalised: (0 0 0 2) is 180 degrees about z.
  EXPECT_LT(
      (s.views[2].camera.rotation - Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()).norm(),
      1e-12);
}

void expect_io_error(const std::string& cameras, const std::string& images,
                     const std::string& needle, std::uint64_t line) {
  try {
    parse_colmap_text(as_span(cameras), as_span(images));
    ADD_FAILURE() << "no error; expected '" << needle << "'";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
  }
}

TEST(ColmapText, ErrorsNameFileAndLine) {
  const std::string cam = "1 PINHOLE 640 480 500 500 320 240\n";
  const std::string img = "1 1 0 0 0 0 0 0 1 a.png\n\n";
  expect_io_error("# c\n1 FULL_OPENCV 640 480 500 500 320 240 0 0 0 0 0 0 0 0\n", img,
                  "camera model FULL_OPENCV is not supported", 2);
  expect_io_error("1 OPENCV 640 480 500 500 320 240 0 0 0\n", img, "expects 8 parameters", 1);
  expect_io_error("1 RADIAL 640 480 500 320 240 0 inf\n", img, "k2 is not finite", 1);
  expect_io_error("1 FANCY 640 480 1 2 3\n", img, "unknown camera model 'FANCY'", 1);
  expect_io_error("1 PINHOLE 640 480 500 320 240\n", img, "expects 4 parameters", 1);
  expect_io_error("1 SIMPLE_PINHOLE 640 480 500 320 240 1\n", img, "expects 3 parameters", 1);
  expect_io_error("1 PINHOLE 640 480 5x0 500 320 240\n", img, "fx", 1);
  expect_io_error("1 PINHOLE 640 480 nan 500 320 240\n", img, "not finite", 1);
  expect_io_error("1 PINHOLE 0 480 500 500 320 240\n", img, "outside 1..65536", 1);
  expect_io_error("1 PINHOLE 640 480 -500 500 320 240\n", img, "focal", 1);
  expect_io_error(cam + cam, img, "duplicate CAMERA_ID 1", 2);
  expect_io_error(cam, "1 1 0 0 0 0 0 0 9 a.png\n\n", "CAMERA_ID 9 is not in", 1);
  expect_io_error(cam, img + img, "duplicate IMAGE_ID 1", 3);
  expect_io_error(cam, "1 0 0 0 0 0 0 0 1 a.png\n\n", "quaternion", 1);
  expect_io_error(cam, "1 1 0 0 0 0 0 1 a.png\n\n", "got 9 fields", 1);
  expect_io_error(cam, "1 1 0 0 0 0 0 0 1 a.png\n1 2\n", "triples", 2);
  expect_io_error(cam, "-3 1 0 0 0 0 0 0 1 a.png\n\n", "IMAGE_ID", 1);
}

TEST(ColmapText, MissingFilesAreIoErrors) {
  testing::TempDir dir;
  EXPECT_THROW(read_colmap_text(dir.path()), IoError);
  write_bytes_atomically(dir / "cameras.txt", kCameras);
  try {
    read_colmap_text(dir.path());
    ADD_FAILURE() << "images.txt is missing";
  } catch (const IoError& e) {
    EXPECT_NE(e.path().find("images.txt"), std::string::npos);
  }
}

TEST(ColmapText, WriterRejectsWhatColmapCannotRead) {
  testing::TempDir dir;
  Scene s = make_ring_scene();
  s.views[2].image_name = "has space.png";
  EXPECT_THROW(write_colmap_text(s, dir.path()), InvalidArgument);
  s = make_ring_scene();
  s.views[1].camera.fy += 1;  // SIMPLE_PINHOLE with two focal lengths
  EXPECT_THROW(write_colmap_text(s, dir.path()), InvalidArgument);
  s = make_ring_scene();
  s.views[0].camera.width = 0;
  EXPECT_THROW(write_colmap_text(s, dir.path()), InvalidArgument);
}

TEST(ColmapText, EmptySceneRoundTrips) {
  testing::TempDir dir;
  write_colmap_text(Scene{}, dir.path());
  EXPECT_TRUE(read_colmap_text(dir.path()).views.empty());
}

TEST(ColmapText, TruncationsGiveOnlyHairfabErrors) {
  const std::string cameras = kCameras, images = kImages;
  // Every prefix of each file with the other intact, in memory...
  testing::expect_truncations_are_safe(
      as_span(cameras), [&](std::span<const char> b) { parse_colmap_text(b, as_span(images)); });
  testing::expect_truncations_are_safe(
      as_span(images), [&](std::span<const char> b) { parse_colmap_text(as_span(cameras), b); });
  // ...and every 4th prefix through real files in a folder.
  testing::TempDir dir;
  write_bytes_atomically(dir / "images.txt", images);
  auto truncate_file = [&](const char* name) {
    return [&dir, name](std::span<const char> b) {
      write_bytes_atomically(dir / name, std::string_view(b.data(), b.size()));
      read_colmap_text(dir.path());
    };
  };
  testing::expect_truncations_are_safe(as_span(cameras), truncate_file("cameras.txt"), 4);
  write_bytes_atomically(dir / "cameras.txt", cameras);
  testing::expect_truncations_are_safe(as_span(images), truncate_file("images.txt"), 4);
}

TEST(ColmapText, BitFlipsGiveOnlyHairfabErrors) {
  const std::string cameras = kCameras, images = kImages;
  testing::expect_bit_flips_are_safe(
      as_span(cameras), [&](std::span<const char> b) { parse_colmap_text(b, as_span(images)); });
  testing::expect_bit_flips_are_safe(
      as_span(images), [&](std::span<const char> b) { parse_colmap_text(as_span(cameras), b); });
}

}  // namespace
}  // namespace hairfab::io
