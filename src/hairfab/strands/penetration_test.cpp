#include "hairfab/strands/penetration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// Closed, outward-oriented UV sphere.
TriMesh make_uv_sphere(float radius, int rings, int segments) {
  TriMesh m;
  m.positions.emplace_back(0, radius, 0);
  for (int i = 1; i < rings; ++i) {
    const float phi = float(M_PI) * i / rings;
    for (int j = 0; j < segments; ++j) {
      const float th = 2.f * float(M_PI) * j / segments;
      m.positions.emplace_back(radius * std::sin(phi) * std::cos(th), radius * std::cos(phi),
                               radius * std::sin(phi) * std::sin(th));
    }
  }
  m.positions.emplace_back(0, -radius, 0);
  const std::uint32_t south = static_cast<std::uint32_t>(m.positions.size() - 1);
  auto v = [&](int ring, int j) {
    return static_cast<std::uint32_t>(1 + (ring - 1) * segments + (j % segments));
  };
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, v(1, j + 1), v(1, j)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i + 1, j)});
    }
  for (int j = 0; j < segments; ++j)
    m.faces.push_back({south, v(rings - 1, j), v(rings - 1, j + 1)});
  return m;
}

// Strands rooted on the unit sphere (helix fixture, roots slightly
// scaled), hanging down through the sphere's lower half for some of them.
Strands hair_around_head() {
  Strands s = testing::make_helix_strands(300, 40, 7);
  return s;
}

TEST(PenetrationTest, SphereMeshIsClosed) {
  MeshDistance md(make_uv_sphere(1.f, 24, 48), {.require_closed = true});
  EXPECT_TRUE(md.inside(Vec3f(0, 0, 0)));
  EXPECT_FALSE(md.inside(Vec3f(0, 1.1f, 0)));
}

TEST(PenetrationTest, FindMatchesExhaustiveSignedDistances) {
  TriMesh head = make_uv_sphere(0.95f, 24, 48);
  head.unit = LengthUnit::kCentimeter;
  const MeshDistance md(head);
  const Strands hair = hair_around_head();
  for (float margin : {0.f, 0.05f}) {
    PenetrationOptions opt;
    opt.margin = margin;
    const PenetrationReport r = find_penetrations(hair, md, opt);
    std::size_t inside = 0, near = 0, strands = 0;
    float depth = 0;
    for (std::size_t s = 0; s < hair.num_strands(); ++s) {
      std::size_t bad = 0;
      for (std::size_t i = 1; i < hair.strand_size(s); ++i) {
        const float d = md.signed_distance(hair.strand(s)[i]);
        if (d < 0)
          ++inside, depth = std::max(depth, -d);
        else if (d < margin)
          ++near;
        bad += d < margin;
      }
      strands += bad > 0;
    }
    EXPECT_GT(inside, 100u);  // the fixture does penetrate
    EXPECT_EQ(r.num_points_inside, inside);
    EXPECT_EQ(r.num_points_within_margin, near);
    EXPECT_EQ(r.num_strands_affected, strands);
    EXPECT_EQ(r.affected_strands.size(), strands);
    EXPECT_FLOAT_EQ(r.max_depth, depth);
    EXPECT_EQ(r.num_points_tested, hair.num_points() - hair.num_strands());
  }
  // strand_fraction: only strands with more than half their points inside.
  const PenetrationReport most = find_penetrations(hair, md, {.strand_fraction = 0.5});
  EXPECT_LT(most.num_strands_affected, find_penetrations(hair, md).num_strands_affected);
}

TEST(PenetrationTest, PushedPointsEndUpOutside) {
  const MeshDistance md(make_uv_sphere(0.95f, 24, 48));
  Strands hair = hair_around_head();
  const Strands before = hair;
  PenetrationOptions opt;
  opt.margin = 0.02f;
  const PenetrationReport r = push_out_penetrations(hair, md, opt);
  EXPECT_GT(r.num_points_moved, 100u);
  EXPECT_EQ(r.num_points_moved, r.num_points_inside + r.num_points_within_margin);
  for (std::size_t s = 0; s < hair.num_strands(); ++s) {
    EXPECT_EQ(hair.strand(s)[0], before.strand(s)[0]);  // roots skipped
    for (std::size_t i = 1; i < hair.strand_size(s); ++i) {
      const float d = md.signed_distance(hair.strand(s)[i]);
      EXPECT_GT(d, 0.f);
      EXPECT_GE(d, opt.margin * 0.999f);
    }
  }
  const PenetrationReport after = find_penetrations(hair, md, opt);
  EXPECT_EQ(after.num_points_inside, 0u);
  EXPECT_EQ(after.num_points_within_margin, 0u);
  EXPECT_EQ(after.num_strands_affected, 0u);
}

TEST(PenetrationTest, RootsCanBeIncluded) {
  const MeshDistance md(make_uv_sphere(1.f, 24, 48));
  Strands s;
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0.5f, 0), Vec3f(0, 1.5f, 0), Vec3f(0, 2.5f, 0)});
  EXPECT_EQ(find_penetrations(s, md).num_points_inside, 0u);
  EXPECT_EQ(find_penetrations(s, md, {.skip_root = false}).num_points_inside, 1u);
  push_out_penetrations(s, md, {.skip_root = false});
  EXPECT_GT(md.signed_distance(s.points[0]), 0.f);
}

TEST(PenetrationTest, UnitMismatchAndBadOptionsThrow) {
  TriMesh head = make_uv_sphere(1.f, 8, 16);
  head.unit = LengthUnit::kMillimeter;
  const MeshDistance md(head);
  const Strands hair = testing::make_helix_strands(3, 5);  // centimetres
  EXPECT_THROW(find_penetrations(hair, md), InvalidData);
  Strands unknown = hair;
  unknown.unit = LengthUnit::kUnknown;
  EXPECT_NO_THROW(find_penetrations(unknown, md));
  EXPECT_THROW(find_penetrations(unknown, md, {.margin = -1}), InvalidArgument);
  EXPECT_THROW(find_penetrations(unknown, md, {.strand_fraction = 1}), InvalidArgument);
  EXPECT_THROW(find_penetrations(unknown, md, {.max_iterations = 0}), InvalidArgument);
}

TEST(PenetrationTest, LargeInputFindsTheCurledTips) {
  // Realistic layout: 10k strands of 100 points growing out of a head of
  // radius 1 from roots 0.01 below its surface, curling back against it at
  // the tips for some of them.
  const MeshDistance md(make_uv_sphere(1.f, 48, 96));
  const Strands helix = testing::make_helix_strands(10000, 100, 9);
  Strands hair;
  for (std::size_t s = 0; s < helix.num_strands(); ++s) {
    const Vec3f dir = helix.strand(s)[0].normalized();
    std::vector<Vec3f> pts;
    for (int k = 0; k < 100; ++k) {
      const float t = k / 99.f;
      const float r = 0.99f + 0.6f * t * (1 - t) + (s % 7 == 0 ? -0.02f * t : 0.f);
      pts.push_back(r * dir + Vec3f(0, -0.4f * t * t, 0));
    }
    hair.add_strand(pts);
  }
  // Speed: bench/strand_ops_bench.cpp (BM_Penetration10k).
  for (PenetrationOptions opt : {PenetrationOptions{}, PenetrationOptions{.margin = 0.01f}}) {
    const PenetrationReport r = find_penetrations(hair, md, opt);
    EXPECT_GT(r.num_points_inside, 0u);
  }
}

TEST(PenetrationTest, RealHairAndHead) {
  HAIRFAB_REQUIRE_SHARED_DATA("sintel.tfx");
  HAIRFAB_REQUIRE_SHARED_DATA("sintel_head.obj");
  Strands hair = io::read_strands(testing::shared_data("sintel.tfx"));
  const MeshDistance head(io::read_mesh(testing::shared_data("sintel_head.obj")));
  const PenetrationReport r = find_penetrations(hair, head);
  EXPECT_EQ(r.num_points_tested, hair.num_points() - hair.num_strands());
  EXPECT_GT(r.num_points_inside, 0u);  // hair lies on the head; some points dip below it
  EXPECT_LT(r.num_points_inside, r.num_points_tested / 20);
  const PenetrationReport moved = push_out_penetrations(hair, head, {.margin = 1e-4f});
  EXPECT_EQ(moved.num_points_moved, moved.num_points_inside + moved.num_points_within_margin);
  EXPECT_EQ(find_penetrations(hair, head).num_points_inside, 0u);
}

}  // namespace
}  // namespace hairfab
