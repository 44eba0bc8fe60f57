#include "hairfab/mvs/visual_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hairfab/render/capture_rig.h"
#include "hairfab/testing/hair_capture.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

struct SphereCapture {
  Eigen::Vector3d centre{0.3, 1.2, -0.4};
  double radius = 0.5;
  Scene scene;
  std::vector<Image> masks;
};

// A rig around a sphere and each view's exact disk mask: a pixel is hair
// when the ray through its centre meets the sphere.
SphereCapture make_sphere_capture(CaptureRig rig, int width = 96, int height = 64) {
  SphereCapture s;
  CaptureRigOptions o;
  o.width = width, o.height = height;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(s.radius);
  s.scene = make_capture_rig(rig, s.centre - r, s.centre + r, o);
  for (const auto& view : s.scene.views) {
    const Camera& c = view.camera;
    Image m(c.width, c.height, 1, 0.f);
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        const Eigen::Vector3d d = c.ray_direction(Eigen::Vector2d(x + 0.5, y + 0.5));
        const Eigen::Vector3d oc = s.centre - c.center();
        const double along = oc.dot(d);
        if (along > 0 && (oc - along * d).norm() <= s.radius) m.at(x, y) = 1.f;
      }
    s.masks.push_back(m);
  }
  return s;
}

// The hull of exact silhouettes contains the sphere and, carved from many
// directions, little more: every kept voxel lies within the sphere grown by
// the voxel's half diagonal plus the footprint the carving test adds (one
// projected voxel, conservative), i.e. about two voxels.
TEST(VisualHull, SphereSilhouettesFromADome) {
  const SphereCapture s = make_sphere_capture(CaptureRig::kDome40);
  VisualHullOptions o;
  o.resolution = 48;
  o.max_outside_fraction = 0;  // a true visual hull
  const VisualHull hull = carve_visual_hull(s.scene, s.masks, o);
  ASSERT_FALSE(hull.centres.empty());
  EXPECT_GT(hull.voxel, 0);
  double max_distance = 0;
  for (const auto& p : hull.centres) max_distance = std::max(max_distance, (p - s.centre).norm());
  std::printf("dome40 sphere hull: %zu voxels of %.4f, farthest %.2f voxels beyond the radius, centre off by %.2f voxels\n",
              hull.centres.size(), hull.voxel, (max_distance - s.radius) / hull.voxel,
              (hull.centre() - s.centre).norm() / hull.voxel);
  EXPECT_LE(max_distance, s.radius + 2 * hull.voxel) << "voxel " << hull.voxel;
  // Every voxel whose whole cube is inside the sphere is kept.
  std::size_t inner = 0;
  const int n = o.resolution;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Eigen::Vector3d p = hull.lo + hull.voxel * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
        inner += (p - s.centre).norm() + 0.87 * hull.voxel <= s.radius;
      }
  EXPECT_GE(hull.centres.size(), inner);
  std::size_t kept_inner = 0;
  for (const auto& p : hull.centres) kept_inner += (p - s.centre).norm() + 0.87 * hull.voxel <= s.radius;
  EXPECT_EQ(kept_inner, inner);
  // The sphere's volume in voxels, give or take the shell of two voxels.
  const double volume = 4.0 / 3 * M_PI * std::pow(s.radius, 3) / std::pow(hull.voxel, 3);
  EXPECT_GT(double(hull.centres.size()), 0.9 * volume);
  EXPECT_LT(double(hull.centres.size()), 1.8 * volume);
  EXPECT_LT((hull.centre() - s.centre).norm(), hull.voxel);
}

TEST(VisualHull, DefaultOptionsOnATPoseRigAndItsDepthRanges) {
  const SphereCapture s = make_sphere_capture(CaptureRig::kTPose32);
  VisualHullOptions o;
  o.resolution = 48;
  const VisualHull hull = carve_visual_hull(s.scene, s.masks, o);
  ASSERT_FALSE(hull.centres.empty());
  // The rig sees the sphere from the ring and the upper hemisphere: the hull
  // is centred on it to a voxel or two.
  EXPECT_LT((hull.centre() - s.centre).norm(), 2 * hull.voxel);
  for (std::size_t v = 0; v < s.scene.views.size(); v += 3) {
    const Camera& c = s.scene.views[v].camera;
    const auto [near, far] = hull_depth_range(hull, c, s.masks[v], o);
    // The sphere spans camera z [zc - R, zc + R] (the camera looks at its centre).
    const double zc = c.world_to_camera(s.centre).z();
    const double true_near = zc - s.radius, true_far = zc + s.radius;
    const double pad = o.padding * (far - near) / (1 + 2 * o.padding);
    if (v == 0)
      std::printf("tpose32 view 0: range [%.3f, %.3f] for the sphere's [%.3f, %.3f], voxel %.3f, pad %.3f; centre off %.2f voxels\n",
                  near, far, true_near, true_far, hull.voxel, pad, (hull.centre() - s.centre).norm() / hull.voxel);
    EXPECT_LE(near, true_near) << "view " << v;
    EXPECT_GE(far, true_far) << "view " << v;
    EXPECT_GE(near, true_near - 3 * hull.voxel - pad) << "view " << v;
    EXPECT_LE(far, true_far + 3 * hull.voxel + pad) << "view " << v;
    EXPECT_GT(near, 0);
  }
  // A mask that selects nothing gives no range.
  const Image empty(s.masks[0].width, s.masks[0].height, 1, 0.f);
  const auto none = hull_depth_range(hull, s.scene.views[0].camera, empty, o);
  EXPECT_EQ(none.first, 0);
  EXPECT_EQ(none.second, 0);
}

// Hair masks are not silhouettes (the head hides the back hair from the
// front views): the default carving keeps the hair, so each view's range
// brackets the truth depths of its hair pixels.
TEST(VisualHull, HairCaptureRangesBracketTheTruthDepths) {
  const auto cap = testing::make_hair_capture(CaptureRig::kTPose32, 96, 64, HairStyle::kWavy, 1500);
  std::vector<Image> masks;
  for (const auto& v : cap.views) masks.push_back(v.mask);
  VisualHullOptions o;
  o.resolution = 48;
  const VisualHull hull = carve_visual_hull(cap.scene, masks, o);
  std::size_t bracketed = 0, hair = 0;
  double worst_slack = 0;
  for (std::size_t v = 0; v < cap.views.size(); ++v) {
    const auto [near, far] = hull_depth_range(hull, cap.scene.views[v].camera, masks[v], o);
    ASSERT_GT(near, 0);
    ASSERT_GT(far, near);
    double lo = 1e30, hi = 0;
    for (std::size_t i = 0; i < cap.views[v].depth.data.size(); ++i) {
      const float z = cap.views[v].depth.data[i];
      if (z <= 0 || masks[v].data[i] < 0.5f) continue;
      ++hair;
      bracketed += z >= near && z <= far;
      lo = std::min<double>(lo, z), hi = std::max<double>(hi, z);
    }
    worst_slack = std::max(worst_slack, (far - near) / (hi - lo));
  }
  std::printf("tpose32 hair: %.2f %% of hair pixels inside their view's hull range, range / truth range <= %.2f\n",
              100.0 * double(bracketed) / double(hair), worst_slack);
  EXPECT_GE(double(bracketed), 0.995 * double(hair));
  // And not much wider than the hair: a sweep over it keeps its resolution.
  EXPECT_LT(worst_slack, 2.5);  // 4.2 when out-of-frame voxels were not carved
}

TEST(VisualHull, EmptyMasksAreInvalidData) {
  SphereCapture s = make_sphere_capture(CaptureRig::kRing8);
  for (auto& m : s.masks) std::fill(m.data.begin(), m.data.end(), 0.f);
  VisualHullOptions o;
  o.resolution = 16;
  EXPECT_THROW(carve_visual_hull(s.scene, s.masks, o), InvalidData);
}

TEST(VisualHull, MismatchedMasksAndBadOptionsAreInvalidArgument) {
  const SphereCapture s = make_sphere_capture(CaptureRig::kRing8);
  VisualHullOptions o;
  o.resolution = 16;
  auto fewer = s.masks;
  fewer.pop_back();
  EXPECT_THROW(carve_visual_hull(s.scene, fewer, o), InvalidArgument);
  auto resized = s.masks;
  resized[3] = Image(s.masks[3].width / 2, s.masks[3].height, 1, 1.f);
  EXPECT_THROW(carve_visual_hull(s.scene, resized, o), InvalidArgument);
  auto empty = s.masks;
  empty[2] = Image();
  EXPECT_THROW(carve_visual_hull(s.scene, empty, o), InvalidArgument);
  auto rgb = s.masks;
  rgb[1] = Image(s.masks[1].width, s.masks[1].height, 3, 1.f);
  EXPECT_THROW(carve_visual_hull(s.scene, rgb, o), InvalidArgument);
  o.resolution = 4;  // below the minimum
  EXPECT_THROW(carve_visual_hull(s.scene, s.masks, o), InvalidArgument);
  o.resolution = 16;
  o.max_outside_fraction = 1;
  EXPECT_THROW(carve_visual_hull(s.scene, s.masks, o), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
