#include "hairfab/mvs/partial_depth.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hairfab/mvs/depth_labels.h"
#include "hairfab/render/synthetic_capture.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

TEST(PartialDepth, OrientationEdgeWeights) {
  Image o(3, 2, 3, 0.f);
  const float re[2][3] = {{1, 1, 0}, {1, -1, 0.6f}}, im[2][3] = {{0, 0, 1}, {0, 0, 0.8f}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) o.at(x, y, 0) = re[y][x], o.at(x, y, 1) = im[y][x], o.at(x, y, 2) = 1;
  const double s = 0.5;
  auto expected = [&](int x0, int y0, int x1, int y1) {
    const double a = re[y0][x0] - re[y1][x1], b = im[y0][x0] - im[y1][x1];
    return std::exp(-(a * a + b * b) / (2 * s * s));
  };
  std::vector<float> right, down;
  orientation_edge_weights(o, s, right, down);
  ASSERT_EQ(right.size(), 6u);
  ASSERT_EQ(down.size(), 6u);
  EXPECT_FLOAT_EQ(right[0], 1.f);  // equal orientations
  EXPECT_NEAR(right[1], expected(1, 0, 2, 0), 1e-6);  // |dO|^2 = 2
  EXPECT_NEAR(right[1], std::exp(-4.0), 1e-6);
  EXPECT_NEAR(right[3], std::exp(-4 / (2 * s * s)), 1e-6);  // O = 1 against O = -1 (perpendicular lines)
  EXPECT_NEAR(right[4], expected(1, 1, 2, 1), 1e-6);
  EXPECT_EQ(right[2], 0.f);  // the image border
  EXPECT_EQ(right[5], 0.f);
  EXPECT_FLOAT_EQ(down[0], 1.f);
  EXPECT_NEAR(down[1], std::exp(-4 / (2 * s * s)), 1e-6);
  EXPECT_NEAR(down[2], expected(2, 0, 2, 1), 1e-6);
  for (int x = 0; x < 3; ++x) EXPECT_EQ(down[3 + x], 0.f);
  // A wider sigma_o forgives more.
  std::vector<float> r2, d2;
  orientation_edge_weights(o, 2.0, r2, d2);
  EXPECT_GT(r2[1], right[1]);
  EXPECT_NEAR(r2[1], std::exp(-2 / 8.0), 1e-6);
}

// A plane tilted 30 deg about y through the target, seen by a T of four
// cameras 10 deg apart (tpose32's group: centre, left, right, bottom) at
// distance 60, carrying a 3D line field whose direction varies over the
// plane (a constant one would leave the depth ambiguous along the
// epipolar lines). Each view's orientation image is that field projected
// exactly.
struct PlaneT {
  std::vector<Camera> cameras;
  std::vector<ViewPyramid> pyramids;
  Image truth;  // the reference's camera z of the plane, 0 off the patch
  double z0 = 60;
};

PlaneT make_plane_t(int levels) {
  PlaneT s;
  const Eigen::Vector3d target = Eigen::Vector3d::Zero();
  const int w = 128, h = 96;
  const double tilt = 30 * M_PI / 180;
  const Eigen::Vector3d n(std::sin(tilt), 0, std::cos(tilt));
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitY().cross(n).normalized(), e2 = n.cross(e1);
  auto phi = [](double u, double v) { return 1.3 * std::sin(0.9 * u + 0.4 * v) + 0.8 * std::cos(1.7 * v - 0.6 * u); };
  for (int k = 0; k < 4; ++k) {
    const double yaw = (k == 1 ? -10 : k == 2 ? 10 : 0) * M_PI / 180, pitch = (k == 3 ? -10 : 0) * M_PI / 180;
    const Eigen::Vector3d eye(s.z0 * std::sin(yaw) * std::cos(pitch), s.z0 * std::sin(pitch),
                              s.z0 * std::cos(yaw) * std::cos(pitch));
    const Camera c = Camera::look_at(eye, target, Eigen::Vector3d::UnitY(), 30, w, h);
    s.cameras.push_back(c);
    Image field(w, h, 3, 0.f), mask(w, h, 1, 0.f), depth(w, h, 1, 0.f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d o = c.center(), d = c.ray_direction(Eigen::Vector2d(x + 0.5, y + 0.5));
        const Eigen::Vector3d X = o + (-(o - target).dot(n) / d.dot(n)) * d;
        const double u = (X - target).dot(e1), v = (X - target).dot(e2);
        if (std::abs(u) > 12 || std::abs(v) > 9) continue;
        const double a = phi(u, v);
        const auto angle = projected_orientation(c, X, std::cos(a) * e1 + std::sin(a) * e2);
        if (!angle) continue;
        field.at(x, y, 0) = *angle, field.at(x, y, 1) = 1, field.at(x, y, 2) = 1;
        mask.at(x, y) = 1;
        depth.at(x, y) = float(c.world_to_camera(X).z());
      }
    if (k == 0) s.truth = depth;
    ViewPyramid p;
    const Image complex = complex_orientation(field);
    for (int l = 0; l < levels; ++l) {
      const int lw = (w + (1 << l) - 1) >> l, lh = (h + (1 << l) - 1) >> l;
      p.levels.push_back({c.resized(lw, lh), l == 0 ? complex : resize_area(complex, lw, lh)});
      Image m = l == 0 ? mask : resize_area(mask, lw, lh);
      for (float& value : m.data) value = value > 0.5f ? 1.f : 0.f;
      p.masks.push_back(m);
    }
    s.pyramids.push_back(std::move(p));
  }
  return s;
}

struct DepthErrors {
  double median = 0, within_step = 0;  // median |error|; share within one label step
  std::size_t count = 0;
};

DepthErrors depth_errors(const PartialDepth& d, const Image& truth, double step) {
  std::vector<double> e;
  std::size_t missing = 0;
  for (std::size_t i = 0; i < truth.data.size(); ++i) {
    if (truth.data[i] <= 0) continue;
    EXPECT_TRUE(std::isfinite(d.depth.data[i]));
    if (d.depth.data[i] <= 0) {
      ++missing;
      continue;
    }
    e.push_back(std::abs(double(d.depth.data[i]) - truth.data[i]));
  }
  EXPECT_EQ(missing, 0u);
  DepthErrors out;
  out.count = e.size();
  if (e.empty()) return out;
  std::size_t within = 0;
  for (double v : e) within += v <= step;
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(e.size() / 2), e.end());
  out.median = e[e.size() / 2];
  out.within_step = double(within) / double(e.size());
  return out;
}

TEST(PartialDepth, RecoversAnOrientedPlaneAndRefinementHelps) {
  const PlaneT s = make_plane_t(2);
  const double near = s.z0 - 12, far = s.z0 + 12;
  PartialDepthOptions o;
  o.labels = 48;
  const auto depths = inverse_depth_labels(near, far, o.labels);
  const double step = depths[o.labels / 2 + 1] - depths[o.labels / 2];
  const std::vector<const ViewPyramid*> nb = {&s.pyramids[1], &s.pyramids[2], &s.pyramids[3]};

  const PartialDepth refined = partial_depth(s.pyramids[0], nb, near, far, o);
  o.refinement.enabled = false;
  const PartialDepth plain = partial_depth(s.pyramids[0], nb, near, far, o);
  const DepthErrors er = depth_errors(refined, s.truth, step), ep = depth_errors(plain, s.truth, step);
  std::printf("oriented plane: median |error| %.3f refined, %.3f without (label step %.3f); within a step %.1f %% / %.1f %%\n",
              er.median, ep.median, step, 100 * er.within_step, 100 * ep.within_step);
  ASSERT_GT(er.count, 2000u);
  EXPECT_LT(er.median, step);
  EXPECT_LT(ep.median, step);
  EXPECT_GT(er.within_step, 0.8);
  EXPECT_LT(er.median, ep.median);
  EXPECT_EQ(refined.near, near);
  EXPECT_EQ(refined.far, far);
  EXPECT_TRUE(std::isfinite(refined.energy));
  // Off the mask: no depth, no cost.
  for (std::size_t i = 0; i < s.truth.data.size(); ++i)
    if (s.pyramids[0].masks[0].data[i] < 0.5f) {
      EXPECT_EQ(refined.depth.data[i], 0.f);
      EXPECT_EQ(refined.cost.data[i], 0.f);
    }
  // Without refinement every depth is a label's.
  std::size_t on_labels = 0, n = 0;
  for (float z : plain.depth.data) {
    if (z <= 0) continue;
    ++n;
    const double l = depth_to_label(z, near, far, o.labels);
    on_labels += std::abs(l - std::round(l)) < 1e-3;
  }
  EXPECT_EQ(on_labels, n);

  // With no surface weight the blend keeps each pixel's own parabola
  // optimum: the same as no blending rounds, and never NaN.
  o.refinement.enabled = true;
  o.refinement.surface_weight = 0;
  const PartialDepth own = partial_depth(s.pyramids[0], nb, near, far, o);
  o.refinement.iterations = 0;
  const PartialDepth none = partial_depth(s.pyramids[0], nb, near, far, o);
  for (std::size_t i = 0; i < own.depth.data.size(); ++i) {
    ASSERT_TRUE(std::isfinite(own.depth.data[i])) << i;
    EXPECT_FLOAT_EQ(own.depth.data[i], none.depth.data[i]) << i;
  }
}

TEST(PartialDepth, BadInputsThrow) {
  const PlaneT s = make_plane_t(1);
  const std::vector<const ViewPyramid*> nb = {&s.pyramids[1]};
  PartialDepthOptions o;
  o.labels = 8;
  EXPECT_THROW(partial_depth(s.pyramids[0], {}, 50, 70, o), InvalidArgument);
  EXPECT_THROW(partial_depth(s.pyramids[0], {nullptr}, 50, 70, o), InvalidArgument);
  EXPECT_THROW(partial_depth(s.pyramids[0], nb, 70, 50, o), InvalidArgument);
  EXPECT_THROW(partial_depth(s.pyramids[0], nb, 0, 50, o), InvalidArgument);
  EXPECT_THROW(partial_depth(ViewPyramid{}, nb, 50, 70, o), InvalidArgument);
  ViewPyramid no_masks = s.pyramids[0];
  no_masks.masks.clear();
  EXPECT_THROW(partial_depth(no_masks, nb, 50, 70, o), InvalidArgument);
  ViewPyramid small_mask = s.pyramids[0];
  small_mask.masks[0] = Image(10, 10, 1, 1.f);
  EXPECT_THROW(partial_depth(small_mask, nb, 50, 70, o), InvalidArgument);
  const PlaneT two = make_plane_t(2);
  EXPECT_THROW(partial_depth(two.pyramids[0], nb, 50, 70, o), InvalidArgument);  // neighbour has 1 level
  o.labels = 1;
  EXPECT_THROW(partial_depth(s.pyramids[0], nb, 50, 70, o), InvalidArgument);
  o.labels = 8;
  o.smoothness.sigma_o = 0;
  EXPECT_THROW(partial_depth(s.pyramids[0], nb, 50, 70, o), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
