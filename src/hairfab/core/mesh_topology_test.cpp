#include "hairfab/core/mesh_topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

TriMesh unit_box() {
  return testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
}

// Two tetrahedra (outward faces) sharing vertex 3 only.
TriMesh two_tetrahedra_touching_at_a_vertex() {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},  // tet A
                 {1, 1, 2}, {0, 1, 2}, {0, 0, 2}};            // tet B with apex 3 at (0,0,1)
  auto add_tet = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    m.faces.push_back({a, c, b});
    m.faces.push_back({a, b, d});
    m.faces.push_back({b, c, d});
    m.faces.push_back({c, a, d});
  };
  add_tet(0, 1, 2, 3);
  add_tet(4, 5, 6, 3);
  return m;
}

// n x n grid of quads split in two triangles each, in the z = 0 plane.
TriMesh grid(std::uint32_t n) {
  TriMesh m;
  for (std::uint32_t y = 0; y <= n; ++y)
    for (std::uint32_t x = 0; x <= n; ++x) m.positions.emplace_back(float(x), float(y), 0.f);
  auto id = [n](std::uint32_t x, std::uint32_t y) { return y * (n + 1) + x; };
  for (std::uint32_t y = 0; y < n; ++y)
    for (std::uint32_t x = 0; x < n; ++x) {
      m.faces.push_back({id(x, y), id(x + 1, y), id(x + 1, y + 1)});
      m.faces.push_back({id(x, y), id(x + 1, y + 1), id(x, y + 1)});
    }
  return m;
}

// Invariants any topology must satisfy, whatever the mesh.
void expect_consistent(const TriMesh& mesh, const MeshTopology& t) {
  ASSERT_EQ(t.num_halfedges(), 3 * mesh.num_faces());
  std::size_t total_edge_faces = 0;
  for (std::uint32_t e = 0; e < t.num_edges(); ++e) total_edge_faces += t.edge_face_count(e);
  EXPECT_EQ(total_edge_faces, t.num_halfedges());
  for (std::uint32_t h = 0; h < t.num_halfedges(); ++h) {
    EXPECT_EQ(t.from_vertex(h), mesh.faces[h / 3][h % 3]);
    EXPECT_EQ(t.to_vertex(h), t.from_vertex(t.next(h)));
    EXPECT_EQ(t.next(t.next(t.next(h))), h);
    EXPECT_LT(t.edge(h), t.num_edges());
    std::uint32_t o = t.opposite(h);
    if (o != MeshTopology::kInvalid) {
      EXPECT_EQ(t.opposite(o), h);
      EXPECT_EQ(t.from_vertex(o), t.to_vertex(h));
      EXPECT_EQ(t.to_vertex(o), t.from_vertex(h));
      EXPECT_EQ(t.edge(o), t.edge(h));
      EXPECT_EQ(t.edge_face_count(t.edge(h)), 2u);
    }
  }
  std::size_t incidences = 0;
  for (std::uint32_t v = 0; v < t.num_vertices(); ++v) {
    auto faces = t.vertex_faces(v);
    incidences += faces.size();
    for (std::uint32_t f : faces) {
      const Face& tri = mesh.faces[f];
      EXPECT_TRUE(std::find(tri.begin(), tri.end(), v) != tri.end());
    }
    auto nb = t.vertex_neighbors(v);
    EXPECT_TRUE(std::is_sorted(nb.begin(), nb.end()));
    EXPECT_TRUE(std::adjacent_find(nb.begin(), nb.end()) == nb.end());
    for (std::uint32_t u : nb) {
      auto back = t.vertex_neighbors(u);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), v)) << u << " - " << v;
    }
  }
  EXPECT_EQ(incidences, 3 * mesh.num_faces());  // no degenerate faces in these fixtures
}

TEST(MeshTopology, BoxIsAClosedOrientedSphere) {
  TriMesh box = unit_box();
  MeshTopology t(box);
  expect_consistent(box, t);
  EXPECT_EQ(t.num_vertices(), 8u);
  EXPECT_EQ(t.num_faces(), 12u);
  EXPECT_EQ(t.num_edges(), 18u);  // 3F / 2 on a closed manifold
  EXPECT_TRUE(t.is_closed());
  EXPECT_TRUE(t.is_edge_manifold());
  EXPECT_TRUE(t.is_vertex_manifold());
  EXPECT_TRUE(t.is_oriented());
  EXPECT_TRUE(t.is_closed_2_manifold());
  EXPECT_EQ(t.euler_characteristic(), 2);
  EXPECT_TRUE(t.boundary_loops().empty());
  EXPECT_EQ(t.num_isolated_vertices(), 0u);
  for (std::uint32_t h = 0; h < t.num_halfedges(); ++h)
    EXPECT_NE(t.opposite(h), MeshTopology::kInvalid);
  std::size_t nc = 0;
  auto comp = t.face_components(&nc);
  EXPECT_EQ(nc, 1u);
  EXPECT_TRUE(std::all_of(comp.begin(), comp.end(), [](std::uint32_t c) { return c == 0; }));
  // Each box corner touches three axis-aligned neighbours plus the face diagonals.
  for (std::uint32_t v = 0; v < 8; ++v) {
    auto nb = t.vertex_neighbors(v);
    EXPECT_GE(nb.size(), 3u);
    EXPECT_EQ(t.vertex_faces(v).size(), nb.size());  // closed disk: #faces == #neighbours
  }
}

TEST(MeshTopology, BoxWithOneFaceRemovedHasOneTriangularHole) {
  TriMesh box = unit_box();
  const Face removed = box.faces[5];
  box.faces.erase(box.faces.begin() + 5);
  MeshTopology t(box);
  expect_consistent(box, t);
  EXPECT_FALSE(t.is_closed());
  EXPECT_EQ(t.num_boundary_edges(), 3u);
  EXPECT_TRUE(t.is_edge_manifold());
  EXPECT_TRUE(t.is_vertex_manifold());
  EXPECT_TRUE(t.is_oriented());
  EXPECT_FALSE(t.is_closed_2_manifold());
  EXPECT_EQ(t.euler_characteristic(), 1);  // a disk
  auto loops = t.boundary_loops();
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 3u);
  // The hole runs against the removed face: its loop is the face reversed.
  std::vector<std::uint32_t> reversed = {removed[2], removed[1], removed[0]};
  auto it = std::find(reversed.begin(), reversed.end(), loops[0][0]);
  ASSERT_NE(it, reversed.end());
  std::rotate(reversed.begin(), it, reversed.end());
  EXPECT_EQ(loops[0], reversed);
}

TEST(MeshTopology, FlippedFaceIsInconsistentlyOriented) {
  TriMesh box = unit_box();
  std::swap(box.faces[3][1], box.faces[3][2]);
  MeshTopology t(box);
  expect_consistent(box, t);
  EXPECT_EQ(t.num_inconsistently_oriented_edges(), 3u);  // all three edges of the face
  EXPECT_FALSE(t.is_oriented());
  EXPECT_TRUE(t.is_closed());  // every edge still has two faces
  EXPECT_TRUE(t.is_edge_manifold());
  EXPECT_FALSE(t.is_closed_2_manifold());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(t.opposite(3 * 3 + k), MeshTopology::kInvalid);
}

TEST(MeshTopology, ThreeTrianglesOnOneEdgeAreNonManifold) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  MeshTopology t(m);
  expect_consistent(m, t);
  auto bad = t.non_manifold_edges();
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(t.edge_face_count(bad[0]), 3u);
  EXPECT_EQ(t.edge(0), bad[0]);  // half-edge 0 runs 0 -> 1
  EXPECT_FALSE(t.is_edge_manifold());
  EXPECT_FALSE(t.is_closed_2_manifold());
  for (std::uint32_t h = 0; h < t.num_halfedges(); ++h)
    if (t.edge(h) == bad[0]) {
      EXPECT_EQ(t.opposite(h), MeshTopology::kInvalid);
    }
  EXPECT_EQ(t.num_boundary_edges(), 6u);
  // The three faces are connected through the shared edge.
  EXPECT_TRUE(t.is_vertex_manifold());
  std::size_t nc = 0;
  t.face_components(&nc);
  EXPECT_EQ(nc, 1u);
}

TEST(MeshTopology, TetrahedraTouchingAtAVertexMakeABowTie) {
  TriMesh m = two_tetrahedra_touching_at_a_vertex();
  MeshTopology t(m);
  expect_consistent(m, t);
  EXPECT_TRUE(t.is_closed());
  EXPECT_TRUE(t.is_edge_manifold());
  EXPECT_TRUE(t.is_oriented());
  EXPECT_EQ(t.non_manifold_vertices(), std::vector<std::uint32_t>{3});
  EXPECT_FALSE(t.is_closed_2_manifold());
  std::size_t nc = 0;
  auto comp = t.face_components(&nc);
  EXPECT_EQ(nc, 2u);
  for (std::size_t f = 0; f < 8; ++f) EXPECT_EQ(comp[f], f < 4 ? 0u : 1u);
  // Two spheres glued at a point: 2 + 2 - 1.
  EXPECT_EQ(t.euler_characteristic(), 3);
  EXPECT_EQ(t.vertex_faces(3).size(), 6u);
}

TEST(MeshTopology, IsolatedVerticesAreCountedAndIgnoredByEuler) {
  TriMesh box = unit_box();
  box.positions.emplace_back(5, 5, 5);
  box.positions.emplace_back(6, 5, 5);
  box.positions.insert(box.positions.begin() + 8, Vec3f(7, 7, 7));  // index 8, unused
  MeshTopology t(box);
  expect_consistent(box, t);
  EXPECT_EQ(t.num_isolated_vertices(), 3u);
  EXPECT_EQ(t.euler_characteristic(), 2);
  EXPECT_TRUE(t.is_closed_2_manifold());
  EXPECT_TRUE(t.vertex_neighbors(9).empty());
  EXPECT_TRUE(t.vertex_faces(10).empty());
}

TEST(MeshTopology, EmptyMesh) {
  TriMesh m;
  MeshTopology t(m);
  EXPECT_EQ(t.num_vertices(), 0u);
  EXPECT_EQ(t.num_faces(), 0u);
  EXPECT_EQ(t.num_edges(), 0u);
  EXPECT_TRUE(t.boundary_loops().empty());
  EXPECT_TRUE(t.non_manifold_edges().empty());
  EXPECT_TRUE(t.non_manifold_vertices().empty());
  EXPECT_EQ(t.euler_characteristic(), 0);
  std::size_t nc = 7;
  EXPECT_TRUE(t.face_components(&nc).empty());
  EXPECT_EQ(nc, 0u);
}

TEST(MeshTopology, GridDiskHasOneBoundaryLoopAroundTheRim) {
  const std::uint32_t n = 6;
  TriMesh m = grid(n);
  // Shuffle the face order: topology must not depend on it.
  std::mt19937 rng(3);
  std::shuffle(m.faces.begin(), m.faces.end(), rng);
  MeshTopology t(m);
  expect_consistent(m, t);
  EXPECT_EQ(t.euler_characteristic(), 1);
  EXPECT_EQ(t.num_boundary_edges(), 4 * n);
  EXPECT_TRUE(t.is_vertex_manifold());
  EXPECT_TRUE(t.is_oriented());
  auto loops = t.boundary_loops();
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 4 * n);
  for (std::size_t i = 0; i < loops[0].size(); ++i) {
    const Vec3f& a = m.positions[loops[0][i]];
    const Vec3f& b = m.positions[loops[0][(i + 1) % loops[0].size()]];
    EXPECT_TRUE(a.x() == 0 || a.y() == 0 || a.x() == n || a.y() == n);
    EXPECT_FLOAT_EQ((a - b).norm(), 1.f);  // consecutive rim vertices
  }
}

TEST(MeshTopology, OutOfRangeFaceIsInvalidData) {
  TriMesh box = unit_box();
  box.faces[2][1] = 8;
  EXPECT_THROW(MeshTopology{box}, InvalidData);
}

}  // namespace
}  // namespace hairfab
