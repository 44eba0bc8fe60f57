#include "hairfab/mvs/depth_fusion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hairfab/render/synthetic_capture.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

double line_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
}

// A complex orientation image (c cos 2 theta, c sin 2 theta, 1) of constant angle.
Image constant_field(int w, int h, double theta, double c = 1) {
  Image f(w, h, 3, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      f.at(x, y, 0) = float(c * std::cos(2 * theta));
      f.at(x, y, 1) = float(c * std::sin(2 * theta));
      f.at(x, y, 2) = 1;
    }
  return f;
}

Camera camera_towards(const Eigen::Vector3d& target, const Eigen::Vector3d& offset) {
  return Camera::look_at(target + offset, target, Eigen::Vector3d::UnitY(), 30, 64, 48);
}

TEST(DepthFusion, DirectionFromTwoToFourViewsOfAKnownLine) {
  const Eigen::Vector3d x0(0.1, 0.2, 0.05), t = Eigen::Vector3d(0.3, 1, 0.2).normalized();
  const std::vector<Eigen::Vector3d> offsets = {
      {0, 0, 5}, {2.5, 0, 4.3}, {0, -2.5, 4.3}, {-2, 1.5, 4.3}};
  std::vector<FusionView> views;
  for (const auto& o : offsets) {
    FusionView v;
    v.camera = camera_towards(x0, o);
    const auto angle = projected_orientation(v.camera, x0, t);
    ASSERT_TRUE(angle.has_value());
    v.orientation = constant_field(64, 48, *angle);
    views.push_back(v);
  }
  for (std::size_t n = 2; n <= views.size(); ++n) {
    const std::vector<FusionView> some(views.begin(), views.begin() + std::ptrdiff_t(n));
    double confidence = -1;
    const Eigen::Vector3d d = direction_from_views(x0, some, 0.2, &confidence);
    EXPECT_NEAR(d.norm(), 1, 1e-9);
    EXPECT_LT(line_angle_deg(d, t), 1.0) << n << " views";
    EXPECT_GT(confidence, 0.05) << n << " views";
    EXPECT_LE(confidence, 1.0);
  }
  // Two views: the planes through each centre and the line meet at an angle
  // a, and the eigenvalues of n1 n1^T + n2 n2^T are 0, 1 - cos a, 1 + cos a:
  // confidence tan^2(a / 2).
  {
    const Eigen::Vector3d n0 = (views[0].camera.center() - x0).cross(t).normalized(),
                          n1 = (views[1].camera.center() - x0).cross(t).normalized();
    const double a = std::acos(std::min(1.0, std::abs(n0.dot(n1))));
    double c2 = -1;
    direction_from_views(x0, {views[0], views[1]}, 0.2, &c2);
    EXPECT_NEAR(c2, std::pow(std::tan(a / 2), 2), 2e-3);
  }
  // One view: any line in its plane fits.
  double confidence = -1;
  direction_from_views(x0, {views[0]}, 0.2, &confidence);
  EXPECT_EQ(confidence, 0);
  // A view below the confidence threshold does not vote: again one view.
  auto weak = views;
  weak.resize(2);
  weak[1].orientation = constant_field(64, 48, *projected_orientation(weak[1].camera, x0, t), 0.1);
  direction_from_views(x0, weak, 0.2, &confidence);
  EXPECT_EQ(confidence, 0);
  // Nor does a view where the orientation is not valid.
  weak[1].orientation = constant_field(64, 48, 0.3);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) weak[1].orientation.at(x, y, 2) = 0;
  direction_from_views(x0, weak, 0.2, &confidence);
  EXPECT_EQ(confidence, 0);
}

// Two cameras above a tilted plane through the origin, each with the exact
// depth of a patch of the plane and the exact projected orientation of a
// constant line direction lying in it.
struct PlaneViews {
  Eigen::Vector3d normal = Eigen::Vector3d(0.2, 0.3, 1).normalized();
  Eigen::Vector3d line;
  std::vector<FusionView> views;
  std::vector<std::size_t> patch_pixels;  // per view
};

PlaneViews make_plane_views() {
  PlaneViews p;
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitY().cross(p.normal).normalized(), e2 = p.normal.cross(e1);
  p.line = (std::cos(0.7) * e1 + std::sin(0.7) * e2).normalized();
  const int w = 80, h = 60;
  // Two references 15 deg apart, and a third view 40 deg off without a
  // depth map: its orientations vote on the directions (two planes 15 deg
  // apart pin a line only to tan^2(7.5 deg) = 0.017 < min_direction_confidence).
  for (const Eigen::Vector3d& eye :
       {Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(1.3, 0.3, 4.8), Eigen::Vector3d(-2.3, 2.3, 3.8)}) {
    const bool reference = p.views.size() < 2;
    FusionView v;
    v.camera = Camera::look_at(eye, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 30, w, h);
    v.depth = Image(w, h, 1, 0.f);
    v.orientation = Image(w, h, 3, 0.f);
    std::size_t count = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d o = v.camera.center(), d = v.camera.ray_direction(Eigen::Vector2d(x + 0.5, y + 0.5));
        const Eigen::Vector3d X = o - (o.dot(p.normal) / d.dot(p.normal)) * d;
        const auto angle = projected_orientation(v.camera, X, p.line);
        if (angle) {
          v.orientation.at(x, y, 0) = float(std::cos(2 * *angle));
          v.orientation.at(x, y, 1) = float(std::sin(2 * *angle));
          v.orientation.at(x, y, 2) = 1;
        }
        if (reference && std::abs(X.dot(e1)) < 0.6 && std::abs(X.dot(e2)) < 0.5) {
          v.depth.at(x, y) = float(v.camera.world_to_camera(X).z());
          ++count;
        }
      }
    if (!reference) v.depth = Image();
    p.patch_pixels.push_back(count);
    p.views.push_back(v);
  }
  return p;
}

TEST(DepthFusion, ExactPlaneDepthsFuseIntoPointsOnThePlane) {
  const PlaneViews p = make_plane_views();
  ASSERT_GT(p.patch_pixels[0], 500u);
  ASSERT_GT(p.patch_pixels[1], 500u);
  FusionStats stats;
  const auto points = fuse_depth_maps(p.views, {}, &stats);
  EXPECT_EQ(stats.candidates, p.patch_pixels[0] + p.patch_pixels[1]);
  EXPECT_EQ(stats.conflicting, 0u);
  EXPECT_EQ(stats.ambiguous, 0u);
  EXPECT_EQ(stats.kept, stats.candidates);
  ASSERT_EQ(points.size(), stats.kept);
  // Only the patch's rim may fall between the other view's patch pixels.
  EXPECT_LT(stats.unverified, stats.candidates / 10);
  double worst_offset = 0, worst_normal = 0, worst_direction = 0;
  std::size_t from[2] = {0, 0};
  for (const HairPoint& q : points) {
    ASSERT_TRUE(q.view == 0 || q.view == 1);
    ++from[q.view];
    const Eigen::Vector3d x = q.position.cast<double>();
    worst_offset = std::max(worst_offset, std::abs(x.dot(p.normal)));
    // Facing the camera it came from, which is on the normal's side.
    EXPECT_GT(q.normal.cast<double>().dot(p.normal), 0);
    // Central differences of the depth map inside the patch; its rim falls
    // back to the viewing ray.
    const FusionView& v = p.views[q.view];
    const Eigen::Vector2d px = *v.camera.project(x);
    const int ix = int(px.x()), iy = int(px.y());
    const bool interior = ix > 0 && iy > 0 && ix + 1 < v.depth.width && iy + 1 < v.depth.height &&
                          v.depth.at(ix - 1, iy) > 0 && v.depth.at(ix + 1, iy) > 0 && v.depth.at(ix, iy - 1) > 0 &&
                          v.depth.at(ix, iy + 1) > 0;
    if (interior)
      worst_normal = std::max(worst_normal, line_angle_deg(q.normal.cast<double>(), p.normal));
    else
      EXPECT_LT(line_angle_deg(q.normal.cast<double>(), v.camera.center() - x), 1e-3);
    worst_direction = std::max(worst_direction, line_angle_deg(q.direction.cast<double>(), p.line));
    EXPECT_GT(q.confidence, 0.05);
  }
  EXPECT_EQ(from[0], p.patch_pixels[0]);
  EXPECT_EQ(from[1], p.patch_pixels[1]);
  EXPECT_LT(worst_offset, 1e-4);
  EXPECT_LT(worst_normal, 0.5);
  EXPECT_LT(worst_direction, 2.0);
  // Reference order, row-major.
  for (std::size_t i = 1; i < points.size(); ++i) EXPECT_LE(points[i - 1].view, points[i].view);
}

TEST(DepthFusion, DepthsInFrontOfTheOtherSurfaceConflictAndAreDropped) {
  PlaneViews p = make_plane_views();
  // View 1 claims a square 15 % nearer than the plane: free space that view
  // 0 sees through.
  std::size_t corrupted = 0;
  for (int y = 22; y < 34; ++y)
    for (int x = 34; x < 46; ++x)
      if (p.views[1].depth.at(x, y) > 0) {
        p.views[1].depth.at(x, y) *= 0.85f;
        ++corrupted;
      }
  ASSERT_GT(corrupted, 100u);
  FusionStats stats;
  const auto points = fuse_depth_maps(p.views, {}, &stats);
  EXPECT_EQ(stats.candidates, p.patch_pixels[0] + p.patch_pixels[1]);
  EXPECT_GE(stats.conflicting, corrupted);
  EXPECT_EQ(stats.kept + stats.conflicting + stats.ambiguous, stats.candidates);
  std::size_t from1 = 0;
  for (const HairPoint& q : points) {
    // Nothing off the plane survives.
    EXPECT_LT(std::abs(q.position.cast<double>().dot(p.normal)), 1e-4);
    from1 += q.view == 1;
  }
  EXPECT_EQ(from1, p.patch_pixels[1] - corrupted);
  // View 0 loses at most the points that the false surface hides from view 1.
  EXPECT_GE(points.size() - from1, p.patch_pixels[0] - 2 * corrupted);
}

TEST(DepthFusion, BadOptionsThrow) {
  const PlaneViews p = make_plane_views();
  FusionOptions o;
  o.depth_tolerance = 0;
  EXPECT_THROW(fuse_depth_maps(p.views, o), InvalidArgument);
  o = {};
  o.min_agreeing = -1;
  EXPECT_THROW(fuse_depth_maps(p.views, o), InvalidArgument);
  // No depth maps: nothing to fuse.
  auto no_depth = p.views;
  for (auto& v : no_depth) v.depth = Image();
  FusionStats stats;
  EXPECT_TRUE(fuse_depth_maps(no_depth, {}, &stats).empty());
  EXPECT_EQ(stats.candidates, 0u);
}

}  // namespace
}  // namespace hairfab
