#include "hairfab/strands/tubify.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

Strands straight(std::size_t n, float length) {
  Strands s;
  std::vector<Vec3f> pts;
  for (std::size_t i = 0; i < n; ++i)
    pts.emplace_back(length * float(i) / float(n - 1), 0.3f, -0.2f);
  s.add_strand(pts);
  return s;
}

TEST(TubifyTest, StraightTubeCountsVolumeAndTopology) {
  const float r = 0.1f, L = 2.f;
  for (int sides : {3, 6, 64}) {
    const Strands s = straight(11, L);
    const TriMesh m = tubify(s, {.sides = sides, .radius = r});
    EXPECT_EQ(m.num_vertices(), 11u * sides + 2);
    EXPECT_EQ(m.num_faces(), 2u * sides * 11);
    m.validate();
    const MeshTopology topo(m);
    EXPECT_TRUE(topo.is_closed_2_manifold());
    EXPECT_EQ(topo.euler_characteristic(), 2);  // a sphere
    // Prism of a regular polygon; -> pi r^2 L for many sides.
    const double polygon = 0.5 * sides * r * r * std::sin(2 * M_PI / sides);
    EXPECT_NEAR(m.signed_volume(), polygon * L, 1e-4 * polygon * L);
    if (sides == 64) {
      EXPECT_NEAR(m.signed_volume(), M_PI * r * r * L, 0.01 * M_PI * r * r * L);
    }
  }
}

TEST(TubifyTest, HelixTubesAreClosedOutwardShellsWithoutTwist) {
  const Strands s = testing::make_helix_strands(25, 30, 2, true);
  const TriMesh m = tubify(s, {.sides = 6, .radius = 0.01f});
  EXPECT_EQ(m.num_vertices(), s.num_points() * 6 + 2 * s.num_strands());
  const MeshTopology topo(m);
  EXPECT_TRUE(topo.is_closed_2_manifold());
  std::size_t components = 0;
  topo.face_components(&components);
  EXPECT_EQ(components, s.num_strands());
  EXPECT_GT(m.signed_volume(), 0);
  EXPECT_EQ(m.directions.size(), m.num_vertices());
  EXPECT_EQ(m.colors.size(), m.num_vertices());
  // Parallel transport: ring vertex j barely rotates from one point to the next.
  std::size_t v0 = 0;
  for (std::size_t st = 0; st < s.num_strands(); ++st) {
    const auto p = s.strand(st);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const Vec3f a = (m.positions[v0 + i * 6] - p[i]).normalized();
      const Vec3f b = (m.positions[v0 + (i + 1) * 6] - p[i + 1]).normalized();
      EXPECT_GT(a.dot(b), 0.9f) << "strand " << st << " point " << i;
    }
    v0 += p.size() * 6 + 2;
  }
}

TEST(TubifyTest, RadiusFromThicknessAndSkippedStrands) {
  Strands s = straight(5, 1.f);
  s.thickness = {0.2f, 0.2f, 0.1f, 0.1f, 0.f};
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0)});  // single point: skipped
  s.thickness.push_back(0.1f);
  const TriMesh m = tubify(s, {.sides = 8, .min_radius = 0.01f});
  ASSERT_EQ(m.num_vertices(), 5u * 8 + 2);
  for (std::size_t i = 0; i < 5; ++i) {
    const float expect = std::max(0.5f * s.thickness[i], 0.01f);
    for (int j = 0; j < 8; ++j)
      EXPECT_NEAR((m.positions[i * 8 + j] - s.points[i]).norm(), expect, 1e-6);
  }
  EXPECT_TRUE(MeshTopology(m).is_closed_2_manifold());
  EXPECT_TRUE(m.colors.empty());
}

TEST(TubifyTest, HairpinsAndDuplicatePointsStayFinite) {
  Strands s;
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 0),
                                  Vec3f(0, 1, 0)});
  s.add_strand(std::vector<Vec3f>{Vec3f(2, 2, 2), Vec3f(2, 2, 2)});
  const TriMesh m = tubify(s, {.radius = 0.05f});
  for (const Vec3f& p : m.positions) EXPECT_TRUE(p.allFinite());
  for (const Vec3f& d : m.directions) EXPECT_NEAR(d.norm(), 1.f, 1e-5);
  EXPECT_TRUE(MeshTopology(m).is_closed_2_manifold());
}

// Strands without thickness (OBJ polylines) get tubes of 0.1% of their
// bounding-box diagonal (the README tour's `tubify few.obj`); strands with
// thickness keep half of it; an explicit radius wins over both.
TEST(TubifyTest, AutoRadiusWithoutThicknessIsRelativeToTheSize) {
  Strands s = straight(5, 3.f);
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 4.3f, -0.2f), Vec3f(0, 4.3f, 3.8f)});
  const double diagonal = Vec3f(3.f, 4.f, 4.f).norm();
  EXPECT_NEAR(tubify_auto_radius(s), kTubifyAutoRadiusFraction * diagonal, 1e-9);
  EXPECT_EQ(tubify_auto_radius(Strands{}), 0.0);
  const TriMesh m = tubify(s, {.sides = 8});
  ASSERT_EQ(m.num_vertices(), 5u * 8 + 2 + 2u * 8 + 2);
  for (std::size_t i = 0; i < 5; ++i)
    for (int j = 0; j < 8; ++j)
      EXPECT_NEAR((m.positions[i * 8 + j] - s.points[i]).norm(), kTubifyAutoRadiusFraction * diagonal, 1e-6);
  EXPECT_TRUE(MeshTopology(m).is_closed_2_manifold());

  s.thickness.assign(s.num_points(), 0.2f);
  EXPECT_NEAR((tubify(s, {.sides = 8}).positions[0] - s.points[0]).norm(), 0.1f, 1e-6);
  EXPECT_NEAR((tubify(s, {.sides = 8, .radius = 0.3f}).positions[0] - s.points[0]).norm(), 0.3f, 1e-6);
}

TEST(TubifyTest, BadOptionsThrow) {
  const Strands s = straight(3, 1.f);  // no thickness
  EXPECT_THROW(tubify(s, {.radius = 0}), InvalidArgument);
  EXPECT_THROW(tubify(s, {.sides = 2, .radius = 1}), InvalidArgument);
  EXPECT_THROW(tubify(s, {.sides = 300, .radius = 1}), InvalidArgument);
  EXPECT_THROW(tubify(s, {.radius = -1}), InvalidArgument);
  EXPECT_THROW(tubify(s, {.radius = NAN}), InvalidArgument);
  EXPECT_EQ(tubify(Strands{}, {.radius = 1}).num_vertices(), 0u);
  EXPECT_THROW(tubify(s, {.sides = 8, .radius = 1, .max_vertices = 25}),
               InvalidArgument);  // needs 26
  EXPECT_EQ(tubify(s, {.sides = 8, .radius = 1, .max_vertices = 26}).num_vertices(), 26u);
}

TEST(TubifyTest, RealHairGivesClosedManifoldTubes) {
  HAIRFAB_REQUIRE_SHARED_DATA("Bangs_100.bin");
  const Strands hair = io::read_strands(testing::shared_data("Bangs_100.bin"));  // mm
  const TriMesh m = tubify(hair, {.sides = 8, .radius = 0.2f});
  EXPECT_EQ(m.num_vertices(), hair.num_points() * 8 + 2 * hair.num_strands());
  EXPECT_EQ(m.unit, LengthUnit::kMillimeter);
  const MeshTopology topo(m);
  EXPECT_TRUE(topo.is_closed_2_manifold());
  std::size_t components = 0;
  topo.face_components(&components);
  EXPECT_EQ(components, hair.num_strands());
  EXPECT_GT(m.signed_volume(), 0);
}

}  // namespace
}  // namespace hairfab
