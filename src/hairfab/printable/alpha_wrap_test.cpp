#include "hairfab/printable/alpha_wrap.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A small short-haired style: a few hundred strands, 16 points each (cm).
const Strands& small_hairstyle() {
  static const Strands s = testing::generated_hairstyle(HairStyle::kShort, 300);
  return s;
}

// Millimetres per strand unit for a print `height_mm` tall (y extent).
double mm_per_unit(const Strands& s, double height_mm) {
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  for (const Vec3f& p : s.points) {
    lo = std::min(lo, p.y());
    hi = std::max(hi, p.y());
  }
  return height_mm / double(hi - lo);
}

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Options coarse enough for a fast test (the wrap's size grows like
// 1 / alpha^2); the properties checked do not depend on the scale.
WrapOptions test_options() {
  WrapOptions o;
  o.alpha_mm = 4.0;
  o.offset_mm = 0.8;
  return o;
}

TEST(AlphaWrapTest, WrapIsPrintableAndEnclosesEveryStrandAtTheOffset) {
  const Strands& s = small_hairstyle();
  const double scale = mm_per_unit(s, 100.0);
  const WrapOptions opt = test_options();
  const TriMesh wrap = alpha_wrap_strands(s, scale, opt);
  EXPECT_EQ(wrap.unit, s.unit);

  const PrintabilityReport r = check_printability(wrap);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.edge_manifold);
  EXPECT_TRUE(r.vertex_manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_TRUE(r.positive_volume);
  EXPECT_TRUE(r.no_self_intersections) << r.self_intersecting_pairs << " pairs";
  EXPECT_GT(wrap.signed_volume(), 0.0);

  // Every strand point is strictly inside (facets are chords of the offset
  // surface, so a point may lie closer than the offset below one).
  const MeshDistance dist(wrap, {.require_closed = true});
  for (const Vec3f& p : s.points) ASSERT_LT(dist.signed_distance(p), 0.f) << p.transpose();
  // Every wrap vertex lies on the offset surface: at `offset` from the
  // nearest strand segment (CGAL's Steiner points, to 1 % of the offset).
  const double offset = *opt.offset_mm / scale;
  for (std::size_t v = 0; v < wrap.num_vertices(); ++v) {
    const Eigen::Vector3d x = wrap.positions[v].cast<double>();
    double best = std::numeric_limits<double>::max();
    for (std::size_t k = 0; k < s.num_strands(); ++k) {
      const auto pts = s.strand(k);
      for (std::size_t i = 1; i < pts.size(); ++i)
        best = std::min(best, point_segment_distance(x, pts[i - 1].cast<double>(),
                                                     pts[i].cast<double>()));
    }
    ASSERT_NEAR(best, offset, 0.02 * offset) << "vertex " << v;
  }
}

// The parallel wrap (blocks = 2: left and right halves wrapped on two
// threads and united) is a printable solid that encloses every strand, and
// it is the one-piece wrap to within the wrap's own tolerance: the same
// volume to 2 %, its vertices on average within half the offset of the
// whole's surface and all within alpha (which gaps a wrap bridges near the
// cut depends on the strands across it, up to alpha).
TEST(AlphaWrapTest, TwoHalvesUniteIntoTheWrapOfTheWhole) {
  static const Strands s = testing::generated_hairstyle(HairStyle::kShort, 3000);  // 45k segments
  const double scale = mm_per_unit(s, 100.0);
  WrapOptions one = test_options(), two = test_options();
  one.blocks = 1;
  two.blocks = 2;
  const TriMesh whole = alpha_wrap_strands(s, scale, one);
  const TriMesh halves = alpha_wrap_strands(s, scale, two);
  ASSERT_NE(halves.num_vertices(), whole.num_vertices());  // the halves were wrapped
  const PrintabilityReport r = check_printability(halves);
  EXPECT_TRUE(r.closed && r.edge_manifold && r.vertex_manifold && r.oriented && r.positive_volume);
  EXPECT_TRUE(r.no_self_intersections) << r.self_intersecting_pairs << " pairs";
  EXPECT_EQ(r.shells, 1u);
  const MeshDistance to_halves(halves, {.require_closed = true});
  for (const Vec3f& p : s.points) ASSERT_LT(to_halves.signed_distance(p), 0.f) << p.transpose();
  EXPECT_NEAR(halves.signed_volume() / whole.signed_volume(), 1.0, 0.02);
  const double offset = *two.offset_mm / scale, alpha = two.alpha_mm / scale;
  const MeshDistance to_whole(whole);
  double worst = 0, sum = 0;
  for (const Vec3f& v : halves.positions) {
    const double d = to_whole.closest(v).distance;
    worst = std::max(worst, d), sum += d;
  }
  EXPECT_LT(sum / double(halves.num_vertices()), 0.5 * offset);  // measured: 0.36
  EXPECT_LT(worst, alpha);
}

TEST(AlphaWrapTest, SmallerAlphaGivesMoreDetail) {
  const Strands& s = small_hairstyle();
  const double scale = mm_per_unit(s, 100.0);
  WrapOptions coarse = test_options();
  coarse.alpha_mm = 8.0;
  const TriMesh a = alpha_wrap_strands(s, scale, coarse);
  const TriMesh b = alpha_wrap_strands(s, scale, test_options());
  EXPECT_LT(a.num_faces(), b.num_faces());
  // A coarser wrap fills more of the gaps between strands.
  EXPECT_GT(a.signed_volume(), b.signed_volume());
}

TEST(AlphaWrapTest, SinglePointAndTinyStrandsAreWrapped) {
  Strands s;
  s.unit = LengthUnit::kMillimeter;
  // Not coplanar: with all input in one plane, CGAL's Steiner points can
  // be coplanar with it and a facet may touch a point strand.
  const std::vector<Vec3f> line = {Vec3f(0, 0, 0), Vec3f(10, 1, 2), Vec3f(10, 10, -3)};
  const std::vector<Vec3f> point = {Vec3f(30, 1, 4)};
  const std::vector<Vec3f> repeated = {Vec3f(2, 30, -5), Vec3f(2, 30, -5)};
  s.add_strand(line);
  s.add_strand(point);
  s.add_strand(repeated);
  WrapOptions opt;
  opt.alpha_mm = 2.0;
  opt.offset_mm = 1.0;
  const TriMesh wrap = alpha_wrap_strands(s, 1.0, opt);
  const PrintabilityReport r = check_printability(wrap);
  EXPECT_TRUE(r.printable()) << (r.problems.empty() ? "" : r.problems.front());
  EXPECT_EQ(r.shells, 3u);  // the three strands are far apart
  const MeshDistance dist(wrap, {.require_closed = true});
  for (const Vec3f& p : s.points) EXPECT_LT(dist.signed_distance(p), 0.f) << p.transpose();
  // The lone point becomes a small closed polyhedron with its vertices at
  // the offset around it.
  for (const Vec3f& v : wrap.positions) {
    if ((v - point[0]).norm() < 5.f) {
      EXPECT_NEAR((v - point[0]).norm(), 1.f, 0.02f);
    }
  }
}

TEST(AlphaWrapTest, ScaleIsInMillimetresAtPrintSize) {
  // The same strands in cm and in mm with the matching scale give the same
  // wrap up to the unit.
  Strands cm = testing::make_helix_strands(6, 12, 3);
  Strands mm = cm;
  mm.unit = LengthUnit::kMillimeter;
  for (Vec3f& p : mm.points) p *= 10.f;
  WrapOptions opt;
  opt.alpha_mm = 3.0;
  opt.offset_mm = 0.5;
  const TriMesh a = alpha_wrap_strands(cm, 10.0, opt);
  const TriMesh b = alpha_wrap_strands(mm, 1.0, opt);
  EXPECT_NEAR(a.signed_volume() * 1000.0, b.signed_volume(), 0.02 * b.signed_volume());
  EXPECT_EQ(a.unit, LengthUnit::kCentimeter);
  EXPECT_EQ(b.unit, LengthUnit::kMillimeter);
}

TEST(AlphaWrapTest, BadOptionsAreInvalidArgument) {
  const Strands s = testing::make_helix_strands(3, 8);
  auto wrap_with = [&](WrapOptions o, double scale = 10.0) { alpha_wrap_strands(s, scale, o); };
  WrapOptions o;
  o.alpha_mm = 0.0;
  EXPECT_THROW(wrap_with(o), InvalidArgument);
  o.alpha_mm = std::nan("");
  EXPECT_THROW(wrap_with(o), InvalidArgument);
  o = {};
  o.offset_mm = -1.0;
  EXPECT_THROW(wrap_with(o), InvalidArgument);
  o = {};
  o.segment_mm = -0.5;
  EXPECT_THROW(wrap_with(o), InvalidArgument);
  o = {};
  EXPECT_THROW(wrap_with(o, 0.0), InvalidArgument);
  EXPECT_THROW(wrap_with(o, -2.0), InvalidArgument);
  EXPECT_THROW(wrap_with(o, std::numeric_limits<double>::infinity()), InvalidArgument);
  // An alpha far below the object's size would run for hours: refused.
  o.alpha_mm = 1e-4;
  try {
    wrap_with(o);
    ADD_FAILURE() << "no error for a tiny alpha";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "alpha_mm");
  }
}

TEST(AlphaWrapTest, BadStrandsAreInvalidData) {
  EXPECT_THROW(alpha_wrap_strands(Strands{}, 1.0), InvalidData);
  Strands nan = testing::make_helix_strands(3, 8);
  nan.points[5].y() = std::nanf("");
  EXPECT_THROW(alpha_wrap_strands(nan, 10.0), InvalidData);
  Strands empty_strand = testing::make_helix_strands(2, 8);
  empty_strand.offsets.push_back(empty_strand.offsets.back());  // a strand with no point
  EXPECT_THROW(alpha_wrap_strands(empty_strand, 10.0), InvalidData);
}

}  // namespace
}  // namespace hairfab
