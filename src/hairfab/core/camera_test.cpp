#include "hairfab/core/camera.h"

#include <gtest/gtest.h>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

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
}

}  // namespace
}  // namespace hairfab
