#include "hairfab/core/undistort.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A checkerboard on the normalised image plane, squares of 0.06 (about 15
// pixels at the focal length below), values 0.1 and 0.9.
float checker(const Eigen::Vector2d& n) {
  const long i = long(std::floor(n.x() / 0.06)), j = long(std::floor(n.y() / 0.06));
  return (i + j) % 2 == 0 ? 0.9f : 0.1f;
}

// What `camera` photographs of the checkerboard: each pixel the mean of 4x4
// samples, each sample's ray found by inverting the camera's distortion.
Image render_checkerboard(const Camera& camera) {
  Image out(camera.width, camera.height, 1);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      double sum = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const Eigen::Vector2d px(x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
          sum += checker(camera.undistort(
              {(px.x() - camera.cx) / camera.fx, (px.y() - camera.cy) / camera.fy}));
        }
      out.at(x, y) = float(sum / 16);
    }
  return out;
}

Camera lens(CameraModel model) {
  Camera c = Camera::look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 50, 320, 240);
  c.model = model;
  c.cx += 2.5;
  c.cy -= 1.5;
  c.k1 = -0.12;
  c.k2 = 0.03;
  c.p1 = 0.002;
  c.p2 = -0.001;
  if (model == CameraModel::kOpenCV) c.fy *= 1.02;
  return c;
}

// Mean |a - b| over the pixels where `keep` holds.
double mean_abs_error(const Image& a, const Image& b, const std::function<bool(int, int)>& keep) {
  double sum = 0;
  long n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (keep(x, y)) {
        sum += std::abs(a.at(x, y) - b.at(x, y));
        ++n;
      }
  return n ? sum / double(n) : 1.0;
}

// The checkerboard photographed through the lens and undistorted matches the
// pinhole photograph of it: mean abs error 0.0194-0.0196 on values 0.1..0.9
// (measured; bilinear resampling blurs the square edges, the squares' insides
// match), where the distorted photograph itself is off by 0.166-0.180 (the
// negative control).
TEST(Undistort, CheckerboardMatchesThePinholeRendering) {
  for (CameraModel model :
       {CameraModel::kSimpleRadial, CameraModel::kRadial, CameraModel::kOpenCV}) {
    const Camera camera = lens(model);
    const Camera pinhole = pinhole_camera(camera);
    EXPECT_EQ(pinhole.model, CameraModel::kPinhole);
    EXPECT_FALSE(pinhole.is_distorted());
    EXPECT_EQ(pinhole.fx, camera.fx);
    EXPECT_EQ(pinhole.fy, camera.fy);
    EXPECT_EQ(pinhole.cx, camera.cx);
    EXPECT_EQ(pinhole.width, camera.width);
    const Image distorted = render_checkerboard(camera);
    const Image expected = render_checkerboard(pinhole);
    View view;
    view.camera = camera;
    view.image_name = "a.png";
    const UndistortedView u = undistort_view(view, distorted);
    EXPECT_EQ(u.view.image_name, "a.png");
    EXPECT_EQ(u.view.camera.model, CameraModel::kPinhole);
    EXPECT_EQ(u.view.camera.rotation, camera.rotation);
    // Compare where the source lies inside the input, a pixel from its edge.
    auto inside = [&](int x, int y) {
      const Eigen::Vector2d d = camera.distort(
          {(x + 0.5 - pinhole.cx) / pinhole.fx, (y + 0.5 - pinhole.cy) / pinhole.fy});
      const double sx = camera.fx * d.x() + camera.cx, sy = camera.fy * d.y() + camera.cy;
      return sx > 1 && sx < camera.width - 1 && sy > 1 && sy < camera.height - 1;
    };
    const double error = mean_abs_error(u.image, expected, inside);
    const double control = mean_abs_error(distorted, expected, inside);
    EXPECT_LT(error, 0.025) << camera_model_name(model);
    EXPECT_GT(control, 0.12) << camera_model_name(model);
  }
}

TEST(Undistort, PinholeIsUnchangedAndPixelsMapBack) {
  const Camera camera = lens(CameraModel::kPinhole);
  Image image(camera.width, camera.height, 3);
  for (std::size_t i = 0; i < image.data.size(); ++i) image.data[i] = float(i % 17) / 17.f;
  EXPECT_EQ(undistort_image(camera, image).data, image.data);
  // A pixel of the distorted image and undistort_pixel's answer see one ray.
  const Camera opencv = lens(CameraModel::kOpenCV);
  const Eigen::Vector2d px(301.25, 17.5);
  const Eigen::Vector2d q = undistort_pixel(opencv, px);
  EXPECT_LT((opencv.ray_direction(px) - pinhole_camera(opencv).ray_direction(q)).norm(), 1e-12);
}

TEST(Undistort, BarrelCropsPincushionFills) {
  Camera camera = lens(CameraModel::kSimpleRadial);
  const Image ones(camera.width, camera.height, 2, 1.f);
  const Image barrel = undistort_image(camera, ones, -1.f);
  EXPECT_EQ(barrel.at(0, 0, 1), 1.f);  // barrel: every output pixel has a source
  camera.k1 = 0.2;
  const Image pincushion = undistort_image(camera, ones, -1.f);
  EXPECT_EQ(pincushion.at(0, 0, 0), -1.f);  // the corner sees past the input
  EXPECT_EQ(pincushion.at(camera.width / 2, camera.height / 2, 1), 1.f);
}

TEST(Undistort, RejectsMismatchedImages) {
  const Camera camera = lens(CameraModel::kRadial);
  EXPECT_THROW(undistort_image(camera, Image(camera.width + 1, camera.height, 1)), InvalidArgument);
  Image bad(camera.width, camera.height, 1);
  bad.data.pop_back();
  EXPECT_THROW(undistort_image(camera, bad), InvalidArgument);
  Camera invalid = camera;
  invalid.fx = 0;
  EXPECT_THROW(undistort_image(invalid, Image(camera.width, camera.height, 1)), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
