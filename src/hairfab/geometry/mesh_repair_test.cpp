#include "hairfab/geometry/mesh_repair.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using testing::make_box_mesh;

// Every face gets its own three vertices (an unwelded "STL" mesh).
TriMesh unweld(const TriMesh& m) {
  TriMesh out;
  out.unit = m.unit;
  for (const Face& f : m.faces) {
    const auto base = std::uint32_t(out.positions.size());
    for (int k = 0; k < 3; ++k) out.positions.push_back(m.positions[f[k]]);
    out.faces.push_back({base, base + 1, base + 2});
  }
  return out;
}

// Vertices at the same position get one index.
TriMesh weld(const TriMesh& m) {
  TriMesh out;
  std::map<std::array<float, 3>, std::uint32_t> index;
  std::vector<std::uint32_t> remap;
  for (const Vec3f& p : m.positions) {
    auto [it, fresh] = index.emplace(std::array<float, 3>{p.x(), p.y(), p.z()},
                                     std::uint32_t(out.positions.size()));
    if (fresh) out.positions.push_back(p);
    remap.push_back(it->second);
  }
  for (const Face& f : m.faces) out.faces.push_back({remap[f[0]], remap[f[1]], remap[f[2]]});
  return out;
}

::testing::AssertionResult printable(const TriMesh& m) {
  const PrintabilityReport r = check_printability(m);
  if (r.printable()) return ::testing::AssertionSuccess();
  auto fail = ::testing::AssertionFailure();
  for (const std::string& p : r.problems) fail << p << "; ";
  return fail;
}

TEST(MeshRepair, WeldsDuplicatedVertices) {
  const TriMesh box = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 2, 3));
  const TriMesh soup = unweld(box);
  ASSERT_FALSE(MeshTopology(soup).is_closed());
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(soup, {}, &rep);
  EXPECT_EQ(rep.merged_vertices, soup.num_vertices() - box.num_vertices());
  EXPECT_EQ(out.num_vertices(), 8u);
  EXPECT_EQ(out.num_faces(), 12u);
  EXPECT_TRUE(printable(out));
  EXPECT_NEAR(out.signed_volume(), 6.0, 1e-5);
  EXPECT_FALSE(rep.actions.empty());
}

TEST(MeshRepair, CleanMeshIsUnchanged) {
  const TriMesh box = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(box, {}, &rep);
  EXPECT_EQ(out.num_faces(), box.num_faces());
  EXPECT_EQ(rep.merged_vertices, 0u);
  EXPECT_EQ(rep.removed_degenerate_faces, 0u);
  EXPECT_EQ(rep.removed_shells, 0u);
  EXPECT_FALSE(rep.reoriented);
  EXPECT_TRUE(rep.actions.empty());
  EXPECT_NEAR(out.signed_volume(), 1.0, 1e-6);
}

TEST(MeshRepair, RemovesDegenerateFaces) {
  // A box whose top face (y = 1) has a T-vertex: the midpoint m of edge
  // 2-3 is a vertex of the top triangles, the side triangle 2-6-3 is split
  // at m as well, plus a zero-area sliver (2, m, 3) bridging them.
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  // Top (y = 1) uses vertices 2, 3, 6, 7; faces {2,6,3},{3,6,7}. Split the
  // edge 3-6 (a diagonal of the top) at its midpoint with a collinear face.
  const auto mid = std::uint32_t(m.positions.size());
  m.positions.push_back(0.5f * (m.positions[3] + m.positions[6]));
  // Replace {2,6,3} by {2,6,mid},{2,mid,3} and keep {3,6,7}; then the
  // sliver {3,mid,6} closes the crack along 3-6.
  for (Face& f : m.faces)
    if (f == Face{2, 6, 3}) f = {2, 6, mid};
  m.faces.push_back({2, mid, 3});
  m.faces.push_back({3, mid, 6});
  ASSERT_EQ(check_printability(m).degenerate_faces, 1u);
  ASSERT_TRUE(MeshTopology(m).is_closed_2_manifold());
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(m, {}, &rep);
  EXPECT_GE(rep.removed_degenerate_faces, 1u);
  EXPECT_TRUE(printable(out));
  EXPECT_NEAR(out.signed_volume(), 1.0, 1e-5);

  // Faces that repeat an index count as degenerate too.
  TriMesh rep_idx = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  rep_idx.faces.push_back({0, 0, 1});
  MeshRepairReport rep2;
  const TriMesh out2 = repair_mesh(rep_idx, {}, &rep2);
  EXPECT_EQ(rep2.removed_degenerate_faces, 1u);
  EXPECT_TRUE(printable(out2));
}

TEST(MeshRepair, DropsBubblesAndOpenFragments) {
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  m.append(make_box_mesh(Vec3f(3, 3, 3), Vec3f(3.05f, 3.05f, 3.05f)));  // floating bubble
  TriMesh fragment;                                                     // a lone open quad far away
  fragment.positions = {{5, 0, 0}, {6, 0, 0}, {6, 1, 0}, {5, 1, 0}};
  fragment.faces = {{0, 1, 2}, {0, 2, 3}};
  m.append(fragment);
  ASSERT_EQ(check_printability(m, {.check_self_intersections = false}).shells, 3u);
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(m, {}, &rep);
  EXPECT_EQ(rep.removed_shells, 2u);
  EXPECT_TRUE(printable(out));
  EXPECT_EQ(check_printability(out).shells, 1u);
  EXPECT_NEAR(out.signed_volume(), 1.0, 1e-5);

  // Keeping the open fragment: then the result is not closed, honestly.
  MeshRepairOptions keep;
  keep.drop_open_shells = false;
  keep.min_shell_area_fraction = 0.0;
  const TriMesh kept = repair_mesh(m, keep);
  EXPECT_EQ(check_printability(kept).shells, 3u);
  EXPECT_FALSE(check_printability(kept).closed);

  // keep_largest_shell_only drops a second box of any size.
  TriMesh two = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  two.append(make_box_mesh(Vec3f(2, 0, 0), Vec3f(2.9f, 0.9f, 0.9f)));
  MeshRepairOptions largest;
  largest.keep_largest_shell_only = true;
  EXPECT_EQ(check_printability(repair_mesh(two, {})).shells, 2u);
  const TriMesh one = repair_mesh(two, largest);
  EXPECT_EQ(check_printability(one).shells, 1u);
  EXPECT_NEAR(one.signed_volume(), 1.0, 1e-5);
}

TEST(MeshRepair, ReorientsInvertedBox) {
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  for (Face& f : m.faces) std::swap(f[1], f[2]);
  ASSERT_LT(m.signed_volume(), 0);
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(m, {}, &rep);
  EXPECT_TRUE(rep.reoriented);
  EXPECT_NEAR(out.signed_volume(), 1.0, 1e-6);
  EXPECT_TRUE(printable(out));

  // A box with one face flipped: orient_polygon_soup makes it consistent.
  TriMesh one = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  std::swap(one.faces[4][1], one.faces[4][2]);
  const TriMesh fixed = repair_mesh(one);
  EXPECT_TRUE(printable(fixed));
  EXPECT_NEAR(fixed.signed_volume(), 1.0, 1e-6);
}

TEST(MeshRepair, HollowShellKeepsItsCavityInward) {
  // A box with an inner cavity (both outward as given): the cavity is
  // reoriented inward, so the volume is that of the wall.
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(3, 3, 3));
  m.append(make_box_mesh(Vec3f(1, 1, 1), Vec3f(2, 2, 2)));
  MeshRepairOptions opt;
  opt.min_shell_area_fraction = 0.0;
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(m, opt, &rep);
  EXPECT_TRUE(rep.reoriented);
  EXPECT_NEAR(out.signed_volume(), 27.0 - 1.0, 1e-5);
  EXPECT_TRUE(printable(out));
}

TEST(MeshRepair, OverlappingBoxesAreMergedOrReportedHonestly) {
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  m.append(make_box_mesh(Vec3f(0.5f, 0.3f, 0.2f), Vec3f(1.5f, 1.3f, 1.2f)));
  ASSERT_GT(check_printability(m).self_intersecting_pairs, 0u);
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(m, {}, &rep);
  EXPECT_GT(rep.self_intersecting_pairs_before, 0u);
  const PrintabilityReport pr = check_printability(out);
  std::string actions;
  for (const std::string& a : rep.actions) actions += a + "; ";
  // Both shells are closed solids: the boolean union resolves them.
  EXPECT_EQ(rep.self_intersecting_pairs_after, 0u) << actions;
  EXPECT_NE(actions.find("boolean union"), std::string::npos) << actions;
  if (rep.self_intersecting_pairs_after == 0) {
    EXPECT_TRUE(pr.printable()) << (pr.problems.empty() ? "" : pr.problems.front());
    EXPECT_EQ(pr.shells, 1u);
    // The boolean union is exact: 1 + 1 - overlap (0.5 x 0.7 x 0.8).
    EXPECT_NEAR(out.signed_volume(), 2.0 - 0.5 * 0.7 * 0.8, 1e-4);
  } else {
    EXPECT_GT(pr.self_intersecting_pairs, 0u);
  }

  // With removal off the pairs are only counted.
  MeshRepairOptions off;
  off.remove_self_intersections = false;
  MeshRepairReport rep_off;
  repair_mesh(m, off, &rep_off);
  EXPECT_EQ(rep_off.self_intersecting_pairs_before, rep_off.self_intersecting_pairs_after);
  EXPECT_GT(rep_off.self_intersecting_pairs_after, 0u);
}

TEST(MeshRepair, SplitsNonManifoldEdge) {
  // Two boxes sharing one edge (four faces on it): orient_polygon_soup
  // cuts them apart, each is closed again.
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  m.append(make_box_mesh(Vec3f(1, 1, 0), Vec3f(2, 2, 1)));
  m = weld(m);
  ASSERT_FALSE(check_printability(m, {.check_self_intersections = false}).edge_manifold);
  MeshRepairReport rep;
  const TriMesh out = repair_mesh(unweld(m), {}, &rep);
  std::string actions;
  for (const std::string& a : rep.actions) actions += a + "; ";
  const PrintabilityReport pr = check_printability(out, {.check_self_intersections = false});
  EXPECT_NE(actions.find("split"), std::string::npos) << actions;
  // The two boxes still touch along the edge (a contact, reported).
  EXPECT_GT(rep.self_intersecting_pairs_after, 0u) << actions;
  EXPECT_TRUE(pr.closed && pr.edge_manifold && pr.oriented);
  EXPECT_NEAR(out.signed_volume(), 2.0, 1e-5);
}

TEST(MeshRepair, OptionsAndInvalidMesh) {
  MeshRepairOptions bad;
  bad.min_shell_area_fraction = 1.5;
  try {
    repair_mesh(make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)), bad);
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "repair.min_shell_area_fraction");
  }
  TriMesh oob = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  oob.faces[0][0] = 99;
  EXPECT_THROW(repair_mesh(oob), InvalidData);
  EXPECT_EQ(repair_mesh(TriMesh{}).num_faces(), 0u);
}

// Random soups (random indices into few, coarsely quantised points, so
// duplicates, repeated indices, collinear faces, fins and crossings are
// common) must never crash or throw, and a result that passes the
// topology checks must be consistent: positive volume for closed shells.
// A remeshing fold: one vertex of a sphere dragged tangentially across its
// one-ring, so that its fan overlaps the neighbouring faces.
TEST(MeshRepair, LocalSelfIntersectionRemovalFixesAFold) {
  TriMesh m = testing::make_icosphere(1.f, 3);  // 1280 faces, edge ~0.1
  const std::uint32_t v = 0;
  const Vec3f tangent = m.positions[v].unitOrthogonal();
  m.positions[v] = (m.positions[v] + 0.25f * tangent).normalized();
  const PrintabilityReport before = check_printability(m);
  ASSERT_TRUE(before.closed && before.edge_manifold && before.oriented);
  ASSERT_GT(before.self_intersecting_pairs, 0u);
  // The fold is local: every listed face is within 3 rings of v.
  for (const std::uint32_t f : before.self_intersecting_faces)
    for (const std::uint32_t u : m.faces[f])
      EXPECT_LT((m.positions[u] - m.positions[v]).norm(), 0.6f) << "face " << f;

  const std::optional<TriMesh> fixed = remove_self_intersections_near(m, before.self_intersecting_faces);
  ASSERT_TRUE(fixed.has_value());
  EXPECT_TRUE(printable(*fixed));
  // Only the neighbourhood changed: the area stays the sphere's.
  EXPECT_NEAR(fixed->area(), m.area(), 0.02 * m.area());
  EXPECT_NEAR(double(fixed->num_faces()), double(m.num_faces()), 60.0);
}

TEST(MeshRepair, LocalSelfIntersectionRemovalRefusesWhatItCannotHold) {
  const TriMesh box = make_box_mesh(Vec3f::Zero(), Vec3f::Ones());
  EXPECT_FALSE(remove_self_intersections_near(box, {}).has_value());   // nothing selected
  EXPECT_FALSE(remove_self_intersections_near(box, {99}).has_value()); // no such face
  TriMesh fin = box;  // a third face on edge 0-2: not a half-edge mesh
  fin.positions.emplace_back(-1.f, 0.5f, 0.f);
  fin.faces.push_back({0, 2, 8});
  fin.faces.push_back({2, 0, 8});
  EXPECT_FALSE(remove_self_intersections_near(fin, {0}).has_value());
}

TEST(MeshRepair, FuzzedSoupsNeverCrash) {
  std::mt19937 rng(11);
  const int trials =
      std::getenv("HAIRFAB_FUZZ_TRIALS") ? std::atoi(std::getenv("HAIRFAB_FUZZ_TRIALS")) : 300;
  for (int trial = 0; trial < trials; ++trial) {
    TriMesh m;
    const int nv = 4 + int(rng() % 40), nf = 1 + int(rng() % 120);
    // Mostly grid points (exact duplicates, collinear triples), every
    // fourth trial continuous ones (general crossings).
    std::uniform_int_distribution<int> coord(0, trial % 2 ? 2 : 6);
    std::uniform_real_distribution<float> real(0.f, 3.f);
    for (int i = 0; i < nv; ++i)
      if (trial % 4 == 3)
        m.positions.emplace_back(real(rng), real(rng), real(rng));
      else
        m.positions.emplace_back(float(coord(rng)), float(coord(rng)), float(coord(rng)));
    for (int f = 0; f < nf; ++f)
      m.faces.push_back(
          {std::uint32_t(rng() % nv), std::uint32_t(rng() % nv), std::uint32_t(rng() % nv)});
    if (trial % 3 == 0) {  // plus a real box, partly overlapped by the noise
      TriMesh box = make_box_mesh(Vec3f(0, 0, 0), Vec3f(2, 2, 2));
      if (trial % 2) box = unweld(box);
      m.append(box);
    }
    MeshRepairReport rep;
    TriMesh out;
    try {
      out = repair_mesh(m, {}, &rep);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << " threw: " << e.what();
      continue;
    }
    ASSERT_NO_THROW(out.validate()) << "trial " << trial;
    const MeshTopology topo(out);
    if (out.num_faces() > 0 && topo.is_closed_2_manifold() &&
        rep.self_intersecting_pairs_after == 0) {
      const PrintabilityReport pr = check_printability(out);
      EXPECT_GT(out.signed_volume(), 0.0) << "trial " << trial;
      EXPECT_TRUE(pr.closed && pr.oriented) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace hairfab
