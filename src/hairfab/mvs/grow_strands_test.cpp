#include "hairfab/mvs/grow_strands.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <tbb/global_control.h>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using hairfab::testing::make_icosphere;

constexpr float kPi = static_cast<float>(M_PI);

HairPoint hair_point(const Vec3f& p, const Vec3f& n, const Vec3f& d, float confidence = 0.8f) {
  HairPoint h;
  h.position = p;
  h.normal = n.normalized();
  h.direction = d.normalized();
  h.confidence = confidence;
  return h;
}

// A hair "sheet" around a head sphere of radius 10: the upper hemisphere of
// radius R with directions along the meridians (down, away from the crown),
// continued by a cylinder of radius R down to y = -bottom with directions -y.
// Spacing ~`spacing`, jittered, direction signs random (the field is
// undirected).
std::vector<HairPoint> hanging_sheet(float R, float bottom, float spacing, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::bernoulli_distribution flip(0.5);
  std::vector<HairPoint> pts;
  const auto sign = [&] { return flip(rng) ? -1.f : 1.f; };
  // Cap: elevation e in (0, pi/2], rings of constant spacing.
  const int rings = static_cast<int>(std::ceil(0.5f * kPi * R / spacing));
  for (int j = 0; j < rings; ++j) {
    const float e = (static_cast<float>(j) + 0.5f + u(rng)) / static_cast<float>(rings) * 0.5f * kPi;
    const int around = std::max(3, static_cast<int>(std::ceil(2.f * kPi * R * std::cos(e) / spacing)));
    for (int a = 0; a < around; ++a) {
      const float phi = (static_cast<float>(a) + 0.5f + u(rng)) / static_cast<float>(around) * 2.f * kPi;
      const Vec3f n(std::cos(e) * std::cos(phi), std::sin(e), std::cos(e) * std::sin(phi));
      const Vec3f down(std::sin(e) * std::cos(phi), -std::cos(e), std::sin(e) * std::sin(phi));
      pts.push_back(hair_point(R * n, n, sign() * down));
    }
  }
  const int around = static_cast<int>(std::ceil(2.f * kPi * R / spacing));
  const int rows = static_cast<int>(std::ceil(bottom / spacing));
  for (int j = 0; j < rows; ++j)
    for (int a = 0; a < around; ++a) {
      const float y = -(static_cast<float>(j) + 0.5f + u(rng)) * spacing;
      const float phi = (static_cast<float>(a) + 0.5f + u(rng)) / static_cast<float>(around) * 2.f * kPi;
      const Vec3f n(std::cos(phi), 0.f, std::sin(phi));
      pts.push_back(hair_point(Vec3f(R * n.x(), y, R * n.z()), n, sign() * Vec3f(0, -1, 0)));
    }
  return pts;
}

// Points on a cylinder of radius R about the z axis, z in [z0, z1], angle
// theta (from +y towards +x) in [t0, t1], directions along the circles.
std::vector<HairPoint> circular_sheet(float R, float z0, float z1, float t0, float t1, float spacing) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::bernoulli_distribution flip(0.5);
  std::vector<HairPoint> pts;
  const int na = static_cast<int>(std::ceil((t1 - t0) * R / spacing));
  const int nz = static_cast<int>(std::ceil((z1 - z0) / spacing));
  for (int j = 0; j < nz; ++j)
    for (int a = 0; a < na; ++a) {
      const float z = z0 + (static_cast<float>(j) + 0.5f + u(rng)) * (z1 - z0) / static_cast<float>(nz);
      const float t = t0 + (static_cast<float>(a) + 0.5f + u(rng)) * (t1 - t0) / static_cast<float>(na);
      const Vec3f n(std::sin(t), std::cos(t), 0.f);
      const Vec3f tangent(std::cos(t), -std::sin(t), 0.f);
      pts.push_back(hair_point(Vec3f(R * n.x(), R * n.y(), z), n, (flip(rng) ? -1.f : 1.f) * tangent));
    }
  return pts;
}

TriMesh head_sphere() {
  TriMesh head = make_icosphere(10.f, 4);
  head.unit = LengthUnit::kCentimeter;
  return head;
}

// Distance from p to the hanging sheet of radius R (cap over y > 0, cylinder below).
float radius_of(const Vec3f& p) {
  return p.y() > 0.f ? p.norm() : std::hypot(p.x(), p.z());
}

TEST(GrowStrands, HangingSheetStrandsGoDownAndStayInTheHair) {
  const float R = 11.f, bottom = 20.f;
  const std::vector<HairPoint> pts = hanging_sheet(R, bottom, 0.25f);
  GrowStrandsOptions opt;
  opt.max_strands = 120;
  GrowStrandsReport report;
  const Strands s = grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt, &report);
  EXPECT_EQ(report.seeds, 120u);
  EXPECT_EQ(report.grown, s.num_strands());
  EXPECT_GE(report.grown, 110u);
  EXPECT_EQ(report.grown + report.dropped_short, report.seeds);
  // Head size 20: margin 0.08, stop 0.8, step 0.15.
  double length_sum = 0;
  for (std::size_t k = 0; k < s.num_strands(); ++k) {
    const auto strand = s.strand(k);
    const Vec3f root = strand.front(), tip = strand.back();
    // Roots on the scalp (y > 1 by MeshHead's heuristic), on the head.
    EXPECT_NEAR(root.norm(), 10.f, 0.05f);
    EXPECT_GT(root.y(), 0.5f);
    // The tip is where the sheet ends.
    EXPECT_NEAR(tip.y(), -bottom, 1.2f) << "strand " << k;
    // Between head and sheet, never above the sheet.
    double length = 0;
    for (std::size_t i = 0; i < strand.size(); ++i) {
      const float r = radius_of(strand[i]);
      EXPECT_GE(strand[i].norm(), i == 0 ? 9.95f : 10.05f) << "strand " << k << " point " << i;
      EXPECT_LE(r, R + 0.1f) << "strand " << k << " point " << i;
      if (i > 0) length += (strand[i] - strand[i - 1]).norm();
      // Past the root, strictly downhill.
      if (i > 6) {
        EXPECT_LT(strand[i].y(), strand[i - 1].y() + 1e-3f) << "strand " << k << " point " << i;
      }
    }
    // Length: the meridian arc from the root's elevation plus the cylinder
    // (the root's rise of ~1 cm is within the tolerance).
    const float e = std::asin(std::clamp(root.y() / 10.f, -1.f, 1.f));
    const float expected = 10.5f * e + bottom;
    EXPECT_NEAR(length, expected, 0.08 * expected + 1.0) << "strand " << k;
    length_sum += length;
  }
  EXPECT_NEAR(report.mean_length, length_sum / double(s.num_strands()), 1e-3);
}

TEST(GrowStrands, FollowsACurvedField) {
  // Circles about z in the frontal plane, from the top (theta = -30 deg)
  // round the +x side down to theta = 150 deg; the head's scalp is at y > 1.
  const float R = 11.f;
  const float t0 = -30.f * kPi / 180.f, t1 = 150.f * kPi / 180.f;
  const std::vector<HairPoint> pts = circular_sheet(R, -4.f, 2.f, t0, t1, 0.15f);
  GrowStrandsOptions opt;
  opt.max_strands = 60;
  GrowStrandsReport report;
  const Strands s = grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt, &report);
  ASSERT_GE(s.num_strands(), 50u);
  float max_angle = 0, max_drift = 0;
  for (std::size_t k = 0; k < s.num_strands(); ++k) {
    const auto strand = s.strand(k);
    // Past the root's rise, every segment is tangent to its circle.
    for (std::size_t i = 6; i < strand.size(); ++i) {
      const Vec3f seg = (strand[i] - strand[i - 1]).normalized();
      const Vec3f mid = 0.5f * (strand[i] + strand[i - 1]);
      const Vec3f tangent = Vec3f(mid.y(), -mid.x(), 0.f).normalized();
      const float r = std::hypot(mid.x(), mid.y());
      const float angle = std::acos(std::min(1.f, std::abs(seg.dot(tangent)))) * 180.f / kPi;
      EXPECT_LT(angle, 20.f) << "strand " << k << " point " << i;
      // Without the climb towards the sheet (the pull, radial), the strand
      // is along its circle: no drift in z, no shortcut.
      const Vec3f radial = Vec3f(mid.x(), mid.y(), 0.f).normalized();
      const Vec3f along = (seg - seg.dot(radial) * radial).normalized();
      const float drift = std::acos(std::min(1.f, std::abs(along.dot(tangent)))) * 180.f / kPi;
      EXPECT_LT(drift, 8.f) << "strand " << k << " point " << i;
      // Once on the sheet, the climb is over too.
      if (r > R - 0.2f) {
        EXPECT_LT(angle, 6.f) << "strand " << k << " point " << i;
      }
      max_angle = std::max(max_angle, angle);
      max_drift = std::max(max_drift, drift);
      EXPECT_LE(r, R + 0.1f);
      EXPECT_GE(mid.norm(), 10.05f);
    }
    // Grown the way down: the tip is near the sheet's lower end.
    const Vec3f tip = strand.back();
    const float t_tip = std::atan2(tip.x(), tip.y());
    EXPECT_NEAR(t_tip * 180.f / kPi, 150.f, 6.f) << "strand " << k;
    EXPECT_NEAR(tip.z(), strand.front().z(), 1.0f);
  }
  std::printf("max angle to the circles %.1f deg, %.1f deg without the radial climb\n", max_angle, max_drift);
}

TEST(GrowStrands, CombedBackHairGrowsOverTheTop) {
  // Hair combed back: on the upper hemisphere of radius 11 the directions
  // are -z - 0.3 y projected onto the sphere (up and back at the front
  // hairline, back over the crown, down at the back), continued by a
  // cylinder behind the head (z < 0) down to y = -15. At the front the field
  // is tangent to the head, so its sign is the growth's choice: forward it
  // runs down to the forehead and out of the hair, backward over the top
  // and down the back (lower, and longer).
  const float R = 11.f, spacing = 0.25f;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::bernoulli_distribution flip(0.5);
  std::vector<HairPoint> pts;
  const int rings = static_cast<int>(std::ceil(0.5f * kPi * R / spacing));
  for (int j = 0; j < rings; ++j) {
    const float e = (static_cast<float>(j) + 0.5f + u(rng)) / static_cast<float>(rings) * 0.5f * kPi;
    const int around = std::max(3, static_cast<int>(std::ceil(2.f * kPi * R * std::cos(e) / spacing)));
    for (int a = 0; a < around; ++a) {
      const float phi = (static_cast<float>(a) + 0.5f + u(rng)) / static_cast<float>(around) * 2.f * kPi;
      const Vec3f n(std::cos(e) * std::cos(phi), std::sin(e), std::cos(e) * std::sin(phi));
      const Vec3f v(0.f, -0.3f, -1.f);
      pts.push_back(hair_point(R * n, n, (flip(rng) ? -1.f : 1.f) * (v - v.dot(n) * n)));
    }
  }
  const int around = static_cast<int>(std::ceil(kPi * R / spacing));
  for (int j = 0; j < static_cast<int>(15.f / spacing); ++j)
    for (int a = 0; a < around; ++a) {
      const float phi = kPi + (static_cast<float>(a) + 0.5f + u(rng)) / static_cast<float>(around) * kPi;
      const Vec3f n(std::cos(phi), 0.f, std::sin(phi));
      const float y = -(static_cast<float>(j) + 0.5f + u(rng)) * spacing;
      pts.push_back(hair_point(Vec3f(R * n.x(), y, R * n.z()), n, (flip(rng) ? -1.f : 1.f) * Vec3f(0, -1, 0)));
    }
  GrowStrandsOptions opt;
  opt.max_strands = 150;
  const Strands s = grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt);
  int front = 0;
  for (std::size_t k = 0; k < s.num_strands(); ++k) {
    const auto strand = s.strand(k);
    if (strand.front().z() < 3.f) continue;
    ++front;
    EXPECT_LT(strand.back().z(), 0.f) << "strand " << k;
    EXPECT_LT(strand.back().y(), -12.f) << "strand " << k;
  }
  EXPECT_GE(front, 5);
}

TEST(GrowStrands, NoHairNearTheHeadIsInvalidData) {
  // A sheet 30 cm below the head.
  std::vector<HairPoint> pts = hanging_sheet(11.f, 5.f, 0.5f);
  for (HairPoint& p : pts) p.position.y() -= 40.f;
  EXPECT_THROW(grow_strands(pts, head_sphere(), LengthUnit::kCentimeter), InvalidData);
}

TEST(GrowStrands, BadInputThrows) {
  const TriMesh head = head_sphere();
  EXPECT_THROW(grow_strands({}, head, LengthUnit::kCentimeter), InvalidData);
  std::vector<HairPoint> pts = hanging_sheet(11.f, 2.f, 0.5f);
  const auto bad = [&](auto change) {
    GrowStrandsOptions o;
    change(o);
    EXPECT_THROW(grow_strands(pts, head, LengthUnit::kCentimeter, o), InvalidArgument);
  };
  bad([](GrowStrandsOptions& o) { o.step = 0; });
  bad([](GrowStrandsOptions& o) { o.step = std::numeric_limits<double>::quiet_NaN(); });
  bad([](GrowStrandsOptions& o) { o.max_strands = 0; });
  bad([](GrowStrandsOptions& o) { o.search_radius = -1; });
  bad([](GrowStrandsOptions& o) { o.max_turn_deg = 0; });
  bad([](GrowStrandsOptions& o) { o.min_points = 1; });
  bad([](GrowStrandsOptions& o) { o.step = 1e-7; });  // 3e7 steps per strand
  bad([](GrowStrandsOptions& o) { o.scalp.scalp_min_height = 2; });
  EXPECT_THROW(grow_strands(pts, TriMesh{}, LengthUnit::kCentimeter), InvalidData);
  pts[7].position.x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(grow_strands(pts, head, LengthUnit::kCentimeter), InvalidData);
}

TEST(GrowStrands, DeterministicValidAndInTheUnit) {
  std::vector<HairPoint> pts = hanging_sheet(11.f, 6.f, 0.3f);
  // Points that carry no direction are tolerated.
  pts[3].direction = Vec3f::Zero();
  pts[9].direction.x() = std::numeric_limits<float>::infinity();
  GrowStrandsOptions opt;
  opt.max_strands = 40;
  const Strands a = grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt);
  const Strands b = grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt);
  EXPECT_TRUE(a == b);
  {
    // And on one thread.
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_TRUE(grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt) == a);
  }
  EXPECT_GT(a.num_strands(), 30u);
  EXPECT_EQ(a.unit, LengthUnit::kCentimeter);
  EXPECT_NO_THROW(a.validate({.allow_empty_strands = false, .allow_single_point = false}));
  for (std::size_t k = 0; k < a.num_strands(); ++k) EXPECT_GE(a.strand_size(k), 5u);

  // The same capture in mm with the head in cm: the strands scale by 10.
  std::vector<HairPoint> mm = pts;
  for (HairPoint& p : mm) p.position *= 10.f;
  const Strands c = grow_strands(mm, head_sphere(), LengthUnit::kMillimeter, opt);
  EXPECT_EQ(c.unit, LengthUnit::kMillimeter);
  ASSERT_EQ(c.num_strands(), a.num_strands());
  EXPECT_NEAR(c.strand(0).front().norm(), 10.f * a.strand(0).front().norm(), 1e-2);
  EXPECT_NEAR(c.strand(0).back().y(), 10.f * a.strand(0).back().y(), 0.5);
}

// Timing on ~100k points and 5000 strands (run with
// --gtest_also_run_disabled_tests).
TEST(GrowStrands, DISABLED_Timing100k) {
  const std::vector<HairPoint> pts = hanging_sheet(11.f, 30.f, 0.16f);
  GrowStrandsOptions opt;
  opt.max_strands = 5000;
  GrowStrandsReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const Strands s = grow_strands(pts, head_sphere(), LengthUnit::kCentimeter, opt, &report);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu points, %zu seeds (%zu two-way), %zu strands, %zu points out, mean length %.2f: %.2f s\n",
              pts.size(), report.seeds, report.two_way, report.grown, s.num_points(), report.mean_length,
              seconds);
}

}  // namespace
}  // namespace hairfab
