#include "hairfab/geometry/printability.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <utility>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using testing::make_box_mesh;

// Unit sphere: an octahedron subdivided `levels` times (8 * 4^levels faces),
// vertices pushed onto the sphere. Closed, outward-oriented.
TriMesh make_octasphere(int levels) {
  TriMesh m;
  m.positions = {Vec3f(1, 0, 0), Vec3f(-1, 0, 0), Vec3f(0, 1, 0),
                 Vec3f(0, -1, 0), Vec3f(0, 0, 1), Vec3f(0, 0, -1)};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto id = static_cast<std::uint32_t>(m.positions.size());
      m.positions.push_back((m.positions[a] + m.positions[b]).normalized());
      mid.emplace(key, id);
      return id;
    };
    std::vector<Face> next;
    next.reserve(4 * m.faces.size());
    for (const Face& f : m.faces) {
      const std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]),
                          ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({ab, f[1], bc});
      next.push_back({ca, bc, f[2]});
      next.push_back({ab, bc, ca});
    }
    m.faces = std::move(next);
  }
  return m;
}

TriMesh unit_box() { return make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)); }

TEST(Printability, BoxIsPrintable) {
  const PrintabilityReport r = check_printability(unit_box());
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.edge_manifold);
  EXPECT_TRUE(r.vertex_manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_TRUE(r.positive_volume);
  EXPECT_TRUE(r.no_self_intersections);
  EXPECT_TRUE(r.no_degenerate_faces);
  EXPECT_EQ(r.shells, 1u);
  EXPECT_NEAR(r.volume, 1.0, 1e-6);
  EXPECT_NEAR(r.area, 6.0, 1e-6);
  EXPECT_EQ(r.self_intersecting_pairs, 0u);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_TRUE(r.printable());
}

TEST(Printability, ReversedBoxHasNegativeVolume) {
  TriMesh m = unit_box();
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  const PrintabilityReport r = check_printability(m);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.oriented);  // consistently, but inward
  EXPECT_LT(r.volume, 0.0);
  EXPECT_FALSE(r.positive_volume);
  EXPECT_FALSE(r.printable());
  EXPECT_FALSE(r.problems.empty());
}

TEST(Printability, MissingFaceIsNotClosed) {
  TriMesh m = unit_box();
  m.faces.pop_back();
  const PrintabilityReport r = check_printability(m);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_FALSE(r.printable());
}

TEST(Printability, FlippedFaceIsInconsistent) {
  TriMesh m = unit_box();
  std::swap(m.faces[0][1], m.faces[0][2]);
  const PrintabilityReport r = check_printability(m);
  EXPECT_FALSE(r.oriented);
  EXPECT_EQ(r.inconsistent_edges, 3u);
  EXPECT_FALSE(r.printable());
}

TEST(Printability, DisjointBoxesAreTwoShells) {
  TriMesh m = unit_box();
  m.append(make_box_mesh(Vec3f(2, 0, 0), Vec3f(3, 1, 1)));
  const PrintabilityReport r = check_printability(m);
  EXPECT_EQ(r.shells, 2u);
  EXPECT_TRUE(r.no_self_intersections);
  EXPECT_NEAR(r.volume, 2.0, 1e-6);
  EXPECT_TRUE(r.printable());
}

TEST(Printability, OverlappingBoxesSelfIntersect) {
  TriMesh m = unit_box();
  m.append(make_box_mesh(Vec3f(0.5f, 0.5f, 0.5f), Vec3f(1.5f, 1.5f, 1.5f)));
  const PrintabilityReport r = check_printability(m);
  EXPECT_EQ(r.shells, 2u);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.no_self_intersections);
  EXPECT_GT(r.self_intersecting_pairs, 0u);
  EXPECT_FALSE(r.printable());
  bool named = false;
  for (const std::string& p : r.problems) named |= p.find("intersect") != std::string::npos;
  EXPECT_TRUE(named);

  PrintabilityOptions skip;
  skip.check_self_intersections = false;
  const PrintabilityReport s = check_printability(m, skip);
  EXPECT_TRUE(s.no_self_intersections);
  EXPECT_EQ(s.self_intersecting_pairs, 0u);
}

TEST(Printability, TouchingBoxesCount) {
  // Sharing a face plane (contact, different vertex indices) counts.
  TriMesh m = unit_box();
  m.append(make_box_mesh(Vec3f(1, 0.25f, 0.25f), Vec3f(2, 0.75f, 0.75f)));
  EXPECT_FALSE(check_printability(m).no_self_intersections);
}

TEST(Printability, DegenerateFacesDetected) {
  TriMesh m = unit_box();
  m.positions.emplace_back(0.5f, 0.f, 0.f);  // on the edge 0-1
  m.faces.push_back({0, 1, 8});              // zero area
  m.faces.push_back({2, 2, 3});              // repeated index
  const PrintabilityReport r = check_printability(m);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_FALSE(r.no_degenerate_faces);
  EXPECT_FALSE(r.printable());
}

TEST(Printability, NonManifoldEdgeDetected) {
  TriMesh m = unit_box();
  // A fin on the edge 0-1 (which already has two faces), outside the box.
  m.positions.emplace_back(0.5f, -1.f, -1.f);
  m.faces.push_back({0, 1, 8});
  const PrintabilityReport r = check_printability(m);
  EXPECT_FALSE(r.edge_manifold);
  EXPECT_GE(r.non_manifold_edges, 1u);
  EXPECT_TRUE(r.no_self_intersections);  // shares the edge, not folded
  EXPECT_FALSE(r.printable());
}

TEST(Printability, SharedVertexRule) {
  // Two triangles sharing vertex 0, the second crossing the first's plane.
  TriMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(1, 1, 1),
                 Vec3f(1, 1, -1)};
  m.faces = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 1u);
  // Same, but the second points away: they touch only at the shared vertex.
  m.positions[3] = Vec3f(-1, -1, 1);
  m.positions[4] = Vec3f(-1, -1, -1);
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 0u);
  // Coplanar, sharing vertex 0, overlapping wedges.
  m.positions[3] = Vec3f(1, 1, 0);
  m.positions[4] = Vec3f(0.2f, 1, 0);
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 1u);
  // Coplanar, sharing vertex 0, disjoint wedges.
  m.positions[3] = Vec3f(-1, 0.2f, 0);
  m.positions[4] = Vec3f(-1, 1, 0);
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 0u);
}

TEST(Printability, SharedEdgeFoldRule) {
  TriMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0.5f, 0.2f, 0)};
  m.faces = {{0, 1, 2}, {1, 0, 3}};  // folded onto the first
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 1u);
  m.positions[3] = Vec3f(0.5f, -0.5f, 0);  // flat, unfolded
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 0u);
  m.positions[3] = Vec3f(0.5f, 0.2f, 0.3f);  // bent, not coplanar
  EXPECT_EQ(check_printability(m).self_intersecting_pairs, 0u);
  m.faces.push_back({0, 2, 1});  // the first face, reversed: a duplicate
  EXPECT_GE(check_printability(m).self_intersecting_pairs, 1u);
}

TEST(Printability, SphereHasNoFalseIntersections) {
  const TriMesh m = make_octasphere(6);  // 32768 faces
  ASSERT_GE(m.num_faces(), 20000u);
  const PrintabilityReport r = check_printability(m);
  EXPECT_EQ(r.self_intersecting_pairs, 0u) << (r.problems.empty() ? "" : r.problems.front());
  EXPECT_TRUE(r.no_degenerate_faces);
  EXPECT_EQ(r.shells, 1u);
  EXPECT_TRUE(r.printable());
}

TEST(Printability, LargeSphereIsFast) {
  const TriMesh m = make_octasphere(7);  // 131072 faces
  const auto t0 = std::chrono::steady_clock::now();
  const PrintabilityReport r = check_printability(m);
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("check_printability on %zu faces: %.3f s\n", m.num_faces(), s);
  EXPECT_TRUE(r.printable());
  EXPECT_LT(s, 20.0);  // generous: sanitizer and debug builds
}

TEST(Printability, DentedSphereIntersects) {
  TriMesh m = make_octasphere(3);
  TriMesh inner = make_octasphere(3);
  for (Vec3f& p : inner.positions) p = 0.5f * p + Vec3f(0.7f, 0.f, 0.f);
  m.append(inner);
  const PrintabilityReport r = check_printability(m);
  EXPECT_GT(r.self_intersecting_pairs, 0u);
}

TEST(Printability, MaxReportedLimitsProblems) {
  TriMesh m = unit_box();
  for (int k = 0; k < 30; ++k) m.faces.push_back({0, 0, 1});
  PrintabilityOptions o;
  o.max_reported = 5;
  const PrintabilityReport r = check_printability(m, o);
  EXPECT_EQ(r.degenerate_faces, 30u);
  std::size_t lines = 0;
  for (const std::string& p : r.problems) lines += p.rfind("degenerate face", 0) == 0;
  EXPECT_EQ(lines, 5u);
}

TEST(Printability, OptionsValidate) {
  PrintabilityOptions o;
  o.degenerate_area = -1.0;
  try {
    o.validate();
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "degenerate_area");
  }
  EXPECT_THROW(check_printability(unit_box(), o), InvalidArgument);
  TriMesh bad = unit_box();
  bad.faces.push_back({0, 1, 99});
  EXPECT_THROW(check_printability(bad), InvalidData);
}

TEST(Printability, EmptyMeshIsNotPrintable) {
  const PrintabilityReport r = check_printability(TriMesh{});
  EXPECT_FALSE(r.printable());
  EXPECT_EQ(r.shells, 0u);
}

}  // namespace
}  // namespace hairfab
