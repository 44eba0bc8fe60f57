#include "hairfab/core/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr CameraModel kAllModels[] = {CameraModel::kSimplePinhole, CameraModel::kPinhole,
                                      CameraModel::kSimpleRadial, CameraModel::kRadial,
                                      CameraModel::kOpenCV};

// A 640x480 camera of `model` with distortion of the strength real lenses
// have (barrel, a few pixels of tangential shift at the corners), invertible
// over the whole image.
Camera distorted_camera(CameraModel model) {
  Camera c = Camera::look_at({0.3, 0.2, 2.0}, {0, 0, 0}, {0, 1, 0}, 50, 640, 480);
  c.model = model;
  c.cx += 3.5;
  c.cy -= 2.25;
  c.k1 = -0.12;
  c.k2 = 0.03;
  c.p1 = 0.002;
  c.p2 = -0.001;
  if (!camera_model_has_one_focal(model)) c.fy *= 1.02;
  return c;
}

TEST(Camera, ProjectUnprojectRoundTrip) {
  for (CameraModel model : {CameraModel::kPinhole, CameraModel::kSimpleRadial}) {
    Camera c = Camera::look_at({0.3, 0.2, 2.0}, {0, 0, 0}, {0, 1, 0}, 40, 640, 480);
    c.model = model;
    c.k1 = model == CameraModel::kSimpleRadial ? -0.05 : 0;
    c.validate();
    Eigen::Vector3d x(0.1, -0.05, 0.2);
    auto px = c.project(x);
    ASSERT_TRUE(px.has_value());
    double depth = c.world_to_camera(x).z();
    EXPECT_LT((c.unproject(*px, depth) - x).norm(), 1e-6);
  }
}

// Every pixel centre on an 8-pixel grid (borders and corners included) goes
// to a ray and back to the same pixel.
TEST(Camera, EveryModelRoundTripsOverTheImage) {
  for (CameraModel model : kAllModels) {
    const Camera c = distorted_camera(model);
    c.validate();
    EXPECT_EQ(c.is_distorted(),
              model != CameraModel::kPinhole && model != CameraModel::kSimplePinhole);
    double worst = 0;
    for (int y = 0; y <= c.height; y += 8)
      for (int x = 0; x <= c.width; x += 8) {
        const Eigen::Vector2d px(std::min(x + 0.5, c.width - 0.5),
                                 std::min(y + 0.5, c.height - 0.5));
        bool converged = false;
        c.undistort({(px.x() - c.cx) / c.fx, (px.y() - c.cy) / c.fy}, &converged);
        EXPECT_TRUE(converged) << camera_model_name(model) << " at " << px.transpose();
        for (double depth : {0.5, 3.0}) {
          const auto back = c.project(c.unproject(px, depth));
          ASSERT_TRUE(back);
          worst = std::max(worst, (*back - px).norm());
        }
        const auto along_ray = c.project(c.center() + 2.0 * c.ray_direction(px));
        ASSERT_TRUE(along_ray);
        worst = std::max(worst, (*along_ray - px).norm());
      }
    EXPECT_LT(worst, 1e-6) << camera_model_name(model);
  }
}

// COLMAP's Distortion() formulas, evaluated by hand at (u, v) = (0.3, -0.2)
// with k1 = -0.1, k2 = 0.05, p1 = 0.01, p2 = -0.02:
//   r2 = 0.13, radial = k1 r2 + k2 r2^2 = -0.013 + 0.000845 = -0.012155
//   SIMPLE_RADIAL (k1 only): (0.3, -0.2) * 0.987            = (0.2961, -0.1974)
//   RADIAL: (0.3, -0.2) * 0.987845                           = (0.2963535, -0.197569)
//   OPENCV: u_d = 0.3 - 0.0036465 + 2 p1 uv (-0.0012) + p2 (r2 + 2 u^2) (-0.0062)
//               = 0.2889535
//           v_d = -0.2 + 0.002431 + 2 p2 uv (0.0024) + p1 (r2 + 2 v^2) (0.0021)
//               = -0.193069
TEST(Camera, DistortionMatchesColmapFormulasByHand) {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.fx = 500;
  c.fy = 520;
  c.cx = 320;
  c.cy = 240;
  c.k1 = -0.1;
  c.k2 = 0.05;
  c.p1 = 0.01;
  c.p2 = -0.02;
  const Eigen::Vector2d n(0.3, -0.2);
  struct Case {
    CameraModel model;
    Eigen::Vector2d expected;
  };
  for (const Case& k : {Case{CameraModel::kPinhole, {0.3, -0.2}},
                        Case{CameraModel::kSimpleRadial, {0.2961, -0.1974}},
                        Case{CameraModel::kRadial, {0.2963535, -0.197569}},
                        Case{CameraModel::kOpenCV, {0.2889535, -0.193069}}}) {
    c.model = k.model;
    EXPECT_LT((c.distort(n) - k.expected).norm(), 1e-15) << camera_model_name(k.model);
    EXPECT_LT((c.undistort(k.expected) - n).norm(), 1e-12) << camera_model_name(k.model);
  }
  // project() puts the distorted point through fx fy cx cy: the world point
  // (0.6, -0.4, 2) in an identity pose is (u, v) = (0.3, -0.2).
  c.model = CameraModel::kOpenCV;
  const auto px = c.project({0.6, -0.4, 2.0});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 500 * 0.2889535 + 320, 1e-12);
  EXPECT_NEAR(px->y(), 520 * -0.193069 + 240, 1e-12);
}

TEST(Camera, ModelsIgnoreCoefficientsTheyLack) {
  Camera a = distorted_camera(CameraModel::kSimpleRadial), b = a;
  b.k2 = 5;
  b.p1 = b.p2 = 0.5;
  const Eigen::Vector3d x(0.2, -0.1, 0.3);
  EXPECT_EQ(*a.project(x), *b.project(x));
  b.k1 = 0;
  EXPECT_FALSE(b.is_distorted());  // k2, p1, p2 mean nothing to SIMPLE_RADIAL
  Camera p = distorted_camera(CameraModel::kPinhole);
  EXPECT_EQ(p.undistort({0.4, 0.3}), Eigen::Vector2d(0.4, 0.3));
}

// Beyond the fold of a strong barrel distortion no point maps to the pixel:
// undistort says so and still returns a finite point, the nearest it found.
TEST(Camera, UndistortBeyondTheFoldReportsNoConvergence) {
  Camera c = distorted_camera(CameraModel::kSimpleRadial);
  c.k1 = -0.5;  // r (1 - 0.5 r^2) peaks at r^2 = 2/3, r_d = 0.544
  bool converged = true;
  const Eigen::Vector2d n = c.undistort({0.8, 0.0}, &converged);
  EXPECT_FALSE(converged);
  EXPECT_TRUE(n.allFinite());
  EXPECT_LT(c.distort(n).x(), 0.545);
  EXPECT_TRUE(c.ray_direction({c.width - 0.5, c.cy}).allFinite());
}

TEST(Camera, ParamsFollowColmapOrder) {
  for (CameraModel model : kAllModels) {
    const Camera c = distorted_camera(model);
    const std::vector<double> p = c.params();
    ASSERT_EQ(p.size(), camera_model_num_params(model));
    EXPECT_EQ(parse_camera_model(camera_model_name(model)), model);
    Camera d;
    d.model = model;
    d.set_params(p);
    EXPECT_EQ(d.params(), p) << camera_model_name(model);
    EXPECT_EQ(d.fx, c.fx);
    EXPECT_EQ(d.fy, camera_model_has_one_focal(model) ? c.fx : c.fy);
    EXPECT_EQ(d.cx, c.cx);
    EXPECT_THROW(d.set_params(std::vector<double>(p.size() + 1, 1.0)), InvalidArgument);
  }
  Camera r;
  r.model = CameraModel::kRadial;
  r.set_params(std::vector<double>{500, 320, 240, -0.1, 0.02});
  EXPECT_EQ(r.k2, 0.02);
  EXPECT_EQ(r.fy, 500);
  EXPECT_EQ(camera_model_params(CameraModel::kOpenCV), "fx fy cx cy k1 k2 p1 p2");
  EXPECT_FALSE(parse_camera_model("FULL_OPENCV"));
}

TEST(Camera, LookAtPutsTargetAtPrincipalPointAndUpIsUp) {
  Camera c = Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30, 100, 80);
  auto center = c.project({0, 0, 0});
  ASSERT_TRUE(center);
  EXPECT_NEAR(center->x(), 50, 1e-9);
  EXPECT_NEAR(center->y(), 40, 1e-9);
  auto above = c.project({0, 1, 0});
  ASSERT_TRUE(above);
  EXPECT_LT(above->y(), 40);  // image y points down
  EXPECT_LT((c.center() - Eigen::Vector3d(0, 0, 5)).norm(), 1e-12);
  EXPECT_FALSE(c.project({0, 0, 6}).has_value());  // behind the camera
}

TEST(Camera, ValidateRejectsBadFields) {
  Camera c = Camera::look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30, 100, 80);
  Camera bad = c;
  bad.width = 0;
  EXPECT_THROW(bad.validate(), InvalidArgument);
  bad = c;
  bad.fx = std::nan("");
  EXPECT_THROW(bad.validate(), InvalidArgument);
  bad = c;
  bad.rotation(0, 0) = 2;
  EXPECT_THROW(bad.validate(), InvalidArgument);
  for (double Camera::*field : {&Camera::k1, &Camera::k2, &Camera::p1, &Camera::p2}) {
    bad = c;
    bad.*field = std::numeric_limits<double>::infinity();
    EXPECT_THROW(bad.validate(), InvalidArgument);
  }
}

}  // namespace
}  // namespace hairfab

namespace hairfab {
namespace {

TEST(Camera, ResizedProjectsToTheScaledPixel) {
  Camera c = Camera::look_at({0.3, 0.2, 5}, {0, 0, 0}, {0, 1, 0}, 40, 640, 480);
  c.model = CameraModel::kOpenCV;
  c.k1 = -0.1, c.p2 = 0.002;
  const Camera half = c.resized(320, 160);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 160);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.4, -0.3, 0.2), Eigen::Vector3d(-1, 0.5, -0.5)}) {
    const Eigen::Vector2d p = *c.project(x), q = *half.project(x);
    EXPECT_NEAR(q.x(), p.x() * 0.5, 1e-9);
    EXPECT_NEAR(q.y(), p.y() / 3.0, 1e-9);
  }
  EXPECT_EQ(half.center(), c.center());
}

}  // namespace
}  // namespace hairfab
