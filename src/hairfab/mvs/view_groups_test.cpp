#include "hairfab/mvs/view_groups.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hairfab/render/capture_rig.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr double kPi = std::numbers::pi;

Scene rig_scene(CaptureRig rig) {
  CaptureRigOptions o;
  o.width = 96, o.height = 64;
  return make_capture_rig(rig, Eigen::Vector3d(-0.1, -0.15, -0.1), Eigen::Vector3d(0.1, 0.15, 0.1), o);
}

Scene cameras_scene(const std::vector<Camera>& cameras) {
  Scene s;
  for (const auto& c : cameras) s.views.push_back({c, "v.png", ""});
  return s;
}

// Distance of two undirected image-line angles, radians in [0, pi/2].
double line_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

TEST(ViewGroups, TPose32GivesEightUsableTClustersCentredOnTheT) {
  const Scene scene = rig_scene(CaptureRig::kTPose32);
  const auto groups = group_views(scene, Eigen::Vector3d::Zero());
  ASSERT_EQ(groups.size(), 8u);
  for (int g = 0; g < 8; ++g) {
    const ViewGroup& group = groups[g];
    EXPECT_EQ(group.reference, 4 * g);
    EXPECT_TRUE(group.rig_cluster) << "group " << g;
    auto neighbours = group.neighbours;
    std::sort(neighbours.begin(), neighbours.end());
    EXPECT_EQ(neighbours, (std::vector<int>{4 * g + 1, 4 * g + 2, 4 * g + 3})) << "group " << g;
    // Left / right give horizontal epipolar lines, bottom vertical ones.
    EXPECT_NEAR(group.epipolar_span_deg, 90, 2) << "group " << g;
    EXPECT_TRUE(group.usable) << "group " << g;
    for (int n : group.neighbours)
      EXPECT_NEAR(baseline_angle_deg(scene.views[4 * g].camera, scene.views[n].camera, Eigen::Vector3d::Zero()), 10,
                  0.5);
  }
}

TEST(ViewGroups, Ring8HasNoNeighbourWithinTheDefaultBaselines) {
  const Scene scene = rig_scene(CaptureRig::kRing8);
  const auto groups = group_views(scene, Eigen::Vector3d::Zero());
  ASSERT_EQ(groups.size(), 8u);
  for (int v = 0; v < 8; ++v) {
    EXPECT_EQ(groups[v].reference, v);
    EXPECT_FALSE(groups[v].rig_cluster);
    EXPECT_TRUE(groups[v].neighbours.empty()) << "view " << v;
    EXPECT_FALSE(groups[v].usable);
  }
}

TEST(ViewGroups, Ring8WithWiderBaselinesPairsEachViewWithTheOneAboveOrBelow) {
  const Scene scene = rig_scene(CaptureRig::kRing8);
  ViewGroupOptions o;
  o.max_baseline_deg = 50;  // the two rings are 45 deg apart, views in a ring 90 (60 up high)
  const auto groups = group_views(scene, Eigen::Vector3d::Zero(), o);
  ASSERT_EQ(groups.size(), 8u);
  for (int v = 0; v < 8; ++v) {
    EXPECT_EQ(groups[v].reference, v);
    EXPECT_FALSE(groups[v].rig_cluster);
    EXPECT_EQ(groups[v].neighbours, std::vector<int>{(v + 4) % 8}) << "view " << v;
    // A single neighbour spans no epipolar angle: unusable.
    EXPECT_NEAR(groups[v].epipolar_span_deg, 0, 1e-9);
    EXPECT_FALSE(groups[v].usable);
  }
}

TEST(ViewGroups, Dome40ReferencesTakeNeighboursWithinTheBaselineRange) {
  const Scene scene = rig_scene(CaptureRig::kDome40);
  const ViewGroupOptions o;
  const auto groups = group_views(scene, Eigen::Vector3d::Zero(), o);
  ASSERT_EQ(groups.size(), 40u);
  int with_neighbours = 0, usable = 0;
  for (int v = 0; v < 40; ++v) {
    const ViewGroup& g = groups[v];
    EXPECT_EQ(g.reference, v);
    EXPECT_FALSE(g.rig_cluster);
    EXPECT_LE(int(g.neighbours.size()), o.max_neighbours);
    with_neighbours += !g.neighbours.empty();
    usable += g.usable;
    for (int n : g.neighbours) {
      EXPECT_NE(n, v);
      const double a = baseline_angle_deg(scene.views[v].camera, scene.views[n].camera, Eigen::Vector3d::Zero());
      EXPECT_GE(a, o.min_baseline_deg);
      EXPECT_LE(a, o.max_baseline_deg);
    }
    EXPECT_GE(g.epipolar_span_deg, 0);
    EXPECT_LE(g.epipolar_span_deg, 90 + 1e-9);
    EXPECT_EQ(g.usable, !g.neighbours.empty() && g.epipolar_span_deg >= o.min_epipolar_span_deg - 1e-9);
  }
  // A Fibonacci dome of 40 views is about 20 deg between neighbours.
  EXPECT_GE(with_neighbours, 36);
  EXPECT_GE(usable, 10);
}

TEST(ViewGroups, EpipolarDirectionOfSidewaysAndDownwardsBaselines) {
  const Eigen::Vector3d target(0.2, -0.1, 0.3);
  const Camera ref = Camera::look_at(target + Eigen::Vector3d(0, 0, 5), target, Eigen::Vector3d::UnitY(), 30, 96, 64);
  const Camera side = Camera::look_at(target + Eigen::Vector3d(0.8, 0, 5), target, Eigen::Vector3d::UnitY(), 30, 96, 64);
  const Camera down = Camera::look_at(target + Eigen::Vector3d(0, -0.8, 5), target, Eigen::Vector3d::UnitY(), 30, 96, 64);
  const double h = epipolar_direction(ref, side, target), v = epipolar_direction(ref, down, target);
  EXPECT_GE(h, 0);
  EXPECT_LT(h, kPi);
  EXPECT_LT(line_distance(h, 0), 1e-3) << h;
  EXPECT_NEAR(v, kPi / 2, 1e-3);
  // A diagonal baseline (right and up): the line at 45 deg, counter-clockwise on screen.
  const Camera diag = Camera::look_at(target + Eigen::Vector3d(0.5, 0.5, 5), target, Eigen::Vector3d::UnitY(), 30, 96, 64);
  EXPECT_NEAR(epipolar_direction(ref, diag, target), kPi / 4, 2e-3);
}

TEST(ViewGroups, BaselineAngleOfAConstructedPair) {
  const Eigen::Vector3d centre(1, 2, 3);
  const double a = 37 * kPi / 180;
  const Eigen::Vector3d e0 = centre + 4 * Eigen::Vector3d(0, 0, 1),
                        e1 = centre + 7 * Eigen::Vector3d(std::sin(a), 0, std::cos(a));
  const Camera c0 = Camera::look_at(e0, centre, Eigen::Vector3d::UnitY(), 30, 96, 64);
  const Camera c1 = Camera::look_at(e1, centre, Eigen::Vector3d::UnitY(), 30, 96, 64);
  EXPECT_NEAR(baseline_angle_deg(c0, c1, centre), 37, 1e-9);
  EXPECT_NEAR(baseline_angle_deg(c1, c0, centre), 37, 1e-9);
  EXPECT_NEAR(baseline_angle_deg(c0, c0, centre), 0, 1e-6);
}

TEST(ViewGroups, BadOptionsAndTooFewViewsThrow) {
  const Scene scene = rig_scene(CaptureRig::kRing8);
  ViewGroupOptions o;
  o.min_baseline_deg = 30;  // above max_baseline_deg = 25
  EXPECT_THROW(group_views(scene, Eigen::Vector3d::Zero(), o), InvalidArgument);
  o = {};
  o.max_neighbours = 0;
  EXPECT_THROW(group_views(scene, Eigen::Vector3d::Zero(), o), InvalidArgument);
  o = {};
  o.max_baseline_deg = 0;
  EXPECT_THROW(group_views(scene, Eigen::Vector3d::Zero(), o), InvalidArgument);
  o = {};
  o.min_epipolar_span_deg = 91;
  EXPECT_THROW(group_views(scene, Eigen::Vector3d::Zero(), o), InvalidArgument);
  o = {};
  o.min_baseline_deg = std::nan("");
  EXPECT_THROW(group_views(scene, Eigen::Vector3d::Zero(), o), InvalidArgument);

  Scene one;
  one.views.push_back(scene.views[0]);
  EXPECT_THROW(group_views(one, Eigen::Vector3d::Zero()), InvalidArgument);
  EXPECT_THROW(group_views(Scene{}, Eigen::Vector3d::Zero()), InvalidArgument);
  // Two views are enough.
  Scene two = cameras_scene({scene.views[0].camera, scene.views[4].camera});
  EXPECT_EQ(group_views(two, Eigen::Vector3d::Zero()).size(), 2u);
}

}  // namespace
}  // namespace hairfab
