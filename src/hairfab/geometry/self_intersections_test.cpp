// self_intersections against CGAL's PMP::self_intersections, the reference
// whose rules it implements, on random soups, random perturbed closed
// meshes and near-degenerate configurations. The one documented difference
// (CGAL reports a degenerate face f as the pair (f, f); we leave it out) is
// asserted, never filtered silently.
#include "hairfab/geometry/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/geometry/mesh_repair.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Soup {
  std::vector<Vec3d> positions;
  std::vector<Face> faces;
};

// CGAL's answer on the same doubles: the pairs (a < b) and, separately,
// the faces it reports as (f, f) (its degenerate faces).
struct CgalAnswer {
  std::vector<FacePair> pairs;
  std::vector<std::uint32_t> degenerate;
};
CgalAnswer cgal_self_intersections(const Soup& s) {
  CgalMesh m;
  std::vector<CgalMesh::Vertex_index> v;
  for (const Vec3d& p : s.positions) v.push_back(m.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const Face& f : s.faces) {
    const auto added = m.add_face(v[f[0]], v[f[1]], v[f[2]]);
    // Face i of the soup must be CGAL's face i for the comparison.
    EXPECT_EQ(added, CgalMesh::Face_index(std::uint32_t(m.number_of_faces() - 1)));
    if (added == CgalMesh::null_face()) ADD_FAILURE() << "not a halfedge mesh";
  }
  std::vector<std::pair<CgalMesh::Face_index, CgalMesh::Face_index>> raw;
  PMP::self_intersections(m.faces(), m, std::back_inserter(raw));
  CgalAnswer a;
  for (const auto& [f, g] : raw) {
    const std::uint32_t x = std::uint32_t(f.idx()), y = std::uint32_t(g.idx());
    if (x == y)
      a.degenerate.push_back(x);
    else
      a.pairs.emplace_back(std::min(x, y), std::max(x, y));
  }
  std::sort(a.pairs.begin(), a.pairs.end());
  std::sort(a.degenerate.begin(), a.degenerate.end());
  return a;
}

// Faces with a repeated index or three collinear points, exactly (CGAL's
// predicate), which self_intersections leaves out.
std::vector<std::uint32_t> degenerate_faces(const Soup& s) {
  std::vector<std::uint32_t> out;
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const Face& t = s.faces[f];
    auto pt = [&](int k) {
      const Vec3d& p = s.positions[t[k]];
      return K::Point_3(p.x(), p.y(), p.z());
    };
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || CGAL::collinear(pt(0), pt(1), pt(2)))
      out.push_back(std::uint32_t(f));
  }
  return out;
}

// Our pairs equal CGAL's non-degenerate pairs exactly, CGAL's (f, f)
// pairs are exactly the degenerate faces, and no pair of ours holds one.
// Returns the number of pairs (so callers can require interesting input).
std::size_t expect_same_as_cgal(const Soup& s, const std::string& what) {
  const SelfIntersections ours = self_intersections(s.positions, s.faces);
  const CgalAnswer cgal = cgal_self_intersections(s);
  const std::vector<std::uint32_t> degenerate = degenerate_faces(s);
  EXPECT_EQ(ours.pairs, cgal.pairs) << what;
  EXPECT_EQ(ours.count, cgal.pairs.size()) << what;
  EXPECT_EQ(cgal.degenerate, degenerate) << what << ": CGAL's (f, f) pairs";
  std::set<std::uint32_t> faces;
  for (const auto& [a, b] : ours.pairs) {
    EXPECT_LT(a, b) << what;
    faces.insert(a);
    faces.insert(b);
    EXPECT_FALSE(std::binary_search(degenerate.begin(), degenerate.end(), a)) << what;
    EXPECT_FALSE(std::binary_search(degenerate.begin(), degenerate.end(), b)) << what;
  }
  EXPECT_EQ(ours.faces, std::vector<std::uint32_t>(faces.begin(), faces.end())) << what;
  return ours.count;
}

Vec3d random_point(Rng& rng, double lo, double hi) {
  return Vec3d(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
}

// n triangles with their own vertices, of size ~`size`, in the unit cube;
// with grid > 0 every coordinate is snapped to multiples of 1 / grid, which
// makes exact contacts, coplanar pairs and collinear faces common.
Soup random_soup(std::uint64_t seed, int n, double size, int grid) {
  Rng rng(seed);
  Soup s;
  for (int i = 0; i < n; ++i) {
    const Vec3d c = random_point(rng, 0, 1);
    for (int k = 0; k < 3; ++k) {
      Vec3d p = c + random_point(rng, -size, size);
      if (grid > 0) p = (p * grid).array().round().matrix() / grid;
      s.positions.push_back(p);
    }
    const std::uint32_t b = std::uint32_t(3 * i);
    s.faces.push_back({b, b + 1, b + 2});
  }
  return s;
}

Soup from_mesh(const TriMesh& m) {
  Soup s;
  for (const Vec3f& p : m.positions) s.positions.push_back(p.cast<double>());
  s.faces = m.faces;
  return s;
}

// A closed icosphere (radius 1) whose vertices move by up to `noise`,
// optionally snapped to a grid: folds, crossings and, snapped, coplanar
// neighbours and coincident vertices with different indices.
Soup perturbed_sphere(std::uint64_t seed, int levels, double noise, int grid) {
  Soup s = from_mesh(testing::make_icosphere(1.f, levels));
  Rng rng(seed);
  for (Vec3d& p : s.positions) {
    p += random_point(rng, -noise, noise);
    if (grid > 0) p = (p * grid).array().round().matrix() / grid;
  }
  return s;
}

TEST(SelfIntersections, RandomSoupsEqualCgal) {
  std::size_t total = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
    total += expect_same_as_cgal(random_soup(seed, 150, 0.15, 0), "soup " + std::to_string(seed));
  EXPECT_GT(total, 200u);  // the soups do intersect
}

TEST(SelfIntersections, GridSnappedSoupsEqualCgal) {
  // Touching, coplanar and collinear configurations: exactness matters.
  std::size_t total = 0, degenerate = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const Soup s = random_soup(100 + seed, 120, 0.2, 8);
    total += expect_same_as_cgal(s, "snapped soup " + std::to_string(seed));
    degenerate += degenerate_faces(s).size();
  }
  EXPECT_GT(total, 200u);
  EXPECT_GT(degenerate, 0u);  // the (f, f) difference is exercised
}

TEST(SelfIntersections, PerturbedClosedMeshesEqualCgal) {
  std::size_t total = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const double noise = 0.02 * double(seed);
    total += expect_same_as_cgal(perturbed_sphere(seed, 2, noise, 0),
                                 "sphere noise " + std::to_string(noise));
  }
  EXPECT_GT(total, 20u);
  // Unperturbed: none.
  EXPECT_EQ(expect_same_as_cgal(perturbed_sphere(0, 3, 0, 0), "sphere"), 0u);
}

TEST(SelfIntersections, SnappedClosedMeshesEqualCgal) {
  // Snapping a sphere to a coarse grid folds neighbours onto one plane and
  // makes vertices of different indices coincide (shared-vertex rules by
  // index, coplanar folds across shared edges).
  std::size_t total = 0;
  for (int grid = 2; grid <= 9; ++grid)
    total += expect_same_as_cgal(perturbed_sphere(grid, 2, 0.03, grid),
                                 "snapped sphere " + std::to_string(grid));
  EXPECT_GT(total, 0u);
}

TEST(SelfIntersections, NeedlesAndCapsEqualCgal) {
  // Needles (one edge 1e-9 long) and caps (a vertex 1e-10 off the opposite
  // edge) crossing each other and ordinary triangles.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    Soup s;
    for (int i = 0; i < 80; ++i) {
      const Vec3d a = random_point(rng, 0, 1), b = a + random_point(rng, -0.3, 0.3);
      Vec3d c;
      switch (i % 3) {
        case 0:  // needle: c next to a
          c = a + 1e-9 * random_point(rng, -1, 1);
          break;
        case 1: {  // cap: c just off the segment ab
          const double t = rng.uniform(0.1, 0.9);
          c = a + t * (b - a) + 1e-10 * random_point(rng, -1, 1);
          break;
        }
        default:
          c = a + random_point(rng, -0.3, 0.3);
      }
      const std::uint32_t k = std::uint32_t(s.positions.size());
      s.positions.insert(s.positions.end(), {a, b, c});
      s.faces.push_back({k, k + 1, k + 2});
    }
    expect_same_as_cgal(s, "needles " + std::to_string(seed));
  }
}

TEST(SelfIntersections, NearlyCoplanarNeighboursEqualCgal) {
  // A folded grid sheet: rows of a 12 x 12 grid in z = 0 with each vertex
  // lifted by +-1e-13 .. 1e-15 (or not at all), then a second sheet laid on
  // it, shifted by half a cell: coplanar overlaps decided by the last bits.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    Soup s;
    auto sheet = [&](double dx, double dy, double z) {
      const std::uint32_t base = std::uint32_t(s.positions.size());
      const int n = 12;
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const double lift = (rng.uniform() < 0.5 ? 0.0 : 1.0) *
                              std::pow(10.0, -rng.uniform(13, 15)) * (rng.uniform() < 0.5 ? -1 : 1);
          s.positions.emplace_back(dx + double(i) / n, dy + double(j) / n, z + lift);
        }
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::uint32_t v = base + std::uint32_t(j * (n + 1) + i);
          s.faces.push_back({v, v + 1, v + std::uint32_t(n) + 2});
          s.faces.push_back({v, v + std::uint32_t(n) + 2, v + std::uint32_t(n) + 1});
        }
    };
    sheet(0, 0, 0);
    sheet(0.5 / 12, 0.5 / 12, 0);
    expect_same_as_cgal(s, "near-coplanar sheets " + std::to_string(seed));
  }
}

TEST(SelfIntersections, VertexWithin1e12OfAFace) {
  // Triangle A in z = 0; B points a vertex at A's interior from distance
  // h. Exact contact (h = 0) intersects; any gap, however small, does not
  // (the former tolerance test of check_printability counted |h| <=
  // 1e-12 x diagonal as contact: that is the behaviour this changes).
  for (const double h : {0.0, 1e-300, 1e-16, 1e-13, 1e-12, -1e-13, 1e-6}) {
    Soup s;
    s.positions = {Vec3d(0, 0, 0),       Vec3d(1, 0, 0),     Vec3d(0, 1, 0),
                   Vec3d(0.25, 0.25, h), Vec3d(0.5, 0.5, 1), Vec3d(0.2, 0.6, 1)};
    s.faces = {{0, 1, 2}, {3, 4, 5}};
    const std::size_t n = expect_same_as_cgal(s, "h = " + std::to_string(h));
    EXPECT_EQ(n, h <= 0.0 ? 1u : 0u) << "h = " << h;
    // On A's edge and at A's vertex, same rule (below the plane, B crosses
    // A just inside that edge or vertex).
    s.positions[3] = Vec3d(0.5, 0, h);
    EXPECT_EQ(expect_same_as_cgal(s, "edge, h = " + std::to_string(h)), h <= 0.0 ? 1u : 0u);
    s.positions[3] = Vec3d(1, 0, h);
    EXPECT_EQ(expect_same_as_cgal(s, "vertex, h = " + std::to_string(h)), h <= 0.0 ? 1u : 0u);
  }
}

TEST(SelfIntersections, TouchingShellsIntersectAsInCgal) {
  // Touching counts, in both: boxes sharing part of a face plane, an edge,
  // a vertex (no shared vertex indices); apart by the smallest double gap
  // does not.
  auto two_boxes = [](const Vec3f& lo2, const Vec3f& hi2) {
    TriMesh m = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
    m.append(testing::make_box_mesh(lo2, hi2));
    return from_mesh(m);
  };
  EXPECT_GT(expect_same_as_cgal(two_boxes({1, 0.25f, 0.25f}, {2, 0.75f, 0.75f}), "face contact"),
            0u);
  EXPECT_GT(expect_same_as_cgal(two_boxes({1, 1, 0}, {2, 2, 1}), "edge contact"), 0u);
  EXPECT_GT(expect_same_as_cgal(two_boxes({1, 1, 1}, {2, 2, 2}), "vertex contact"), 0u);
  Soup apart = two_boxes({1, 0.25f, 0.25f}, {2, 0.75f, 0.75f});
  for (std::size_t v = 8; v < 16; ++v)
    apart.positions[v].x() = std::nextafter(apart.positions[v].x(), 3.0);
  EXPECT_EQ(expect_same_as_cgal(apart, "one ulp apart"), 0u);
}

TEST(SelfIntersections, SoupsCgalCannotHold) {
  // A duplicate face of the same orientation and a non-manifold fin: no
  // halfedge mesh, so no CGAL reference; the rules of the header apply.
  Soup s = from_mesh(testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)));
  const std::size_t nf = s.faces.size();
  EXPECT_EQ(self_intersections(s.positions, s.faces).count, 0u);
  s.faces.push_back(s.faces[0]);  // same orientation
  const SelfIntersections dup = self_intersections(s.positions, s.faces);
  ASSERT_EQ(dup.count, 1u);
  EXPECT_EQ(dup.pairs[0], FacePair(0, std::uint32_t(nf)));
  s.faces.pop_back();
  // A fin on an edge of face 0, outside the box: shares the edge, not
  // folded (no pair); folded back onto face 0's plane inside it: a pair.
  const Face f0 = s.faces[0];
  s.positions.push_back(Vec3d(0.5, -1, -1));
  const std::uint32_t fin = std::uint32_t(s.positions.size() - 1);
  s.faces.push_back({f0[0], f0[1], fin});
  EXPECT_EQ(self_intersections(s.positions, s.faces).count, 0u);
  const Vec3d mid = 0.5 * (s.positions[f0[0]] + s.positions[f0[1]]);
  s.positions[fin] = mid + 0.3 * (s.positions[f0[2]] - mid);
  const SelfIntersections folded = self_intersections(s.positions, s.faces);
  ASSERT_EQ(folded.count, 1u);
  EXPECT_EQ(folded.pairs[0], FacePair(0, std::uint32_t(nf)));
}

TEST(SelfIntersections, SkipMaxPairsAndErrors) {
  Soup s = random_soup(5, 150, 0.15, 0);
  const SelfIntersections all = self_intersections(s.positions, s.faces);
  ASSERT_GT(all.count, 10u);
  // max_pairs lists a prefix; count and faces stay complete.
  const SelfIntersections few = self_intersections(s.positions, s.faces, {}, 3);
  EXPECT_EQ(few.count, all.count);
  EXPECT_EQ(few.faces, all.faces);
  EXPECT_EQ(few.pairs, std::vector<FacePair>(all.pairs.begin(), all.pairs.begin() + 3));
  // Skipping a face drops exactly its pairs.
  const std::uint32_t f = all.pairs[0].first;
  std::vector<char> skip(s.faces.size(), 0);
  skip[f] = 1;
  std::size_t with_f = 0;
  for (const auto& [a, b] : all.pairs) with_f += a == f || b == f;
  EXPECT_EQ(self_intersections(s.positions, s.faces, skip).count, all.count - with_f);
  // The TriMesh overload is the double one on the float positions.
  TriMesh m;
  for (const Vec3d& p : s.positions) m.positions.push_back(p.cast<float>());
  m.faces = s.faces;
  Soup rounded = from_mesh(m);
  EXPECT_EQ(self_intersections(m).pairs,
            self_intersections(rounded.positions, rounded.faces).pairs);

  EXPECT_THROW(self_intersections(s.positions, s.faces, std::vector<char>(3, 0)), InvalidArgument);
  Soup bad = s;
  bad.faces[0][1] = 100000;
  EXPECT_THROW(self_intersections(bad.positions, bad.faces), InvalidData);
  bad = s;
  bad.positions[4].y() = std::nan("");
  EXPECT_THROW(self_intersections(bad.positions, bad.faces), InvalidData);
  EXPECT_EQ(self_intersections(std::vector<Vec3d>{}, std::vector<Face>{}).count, 0u);
}

TEST(SelfIntersections, CheckAndRepairAgree) {
  // The check and the repair count with the same test: on a closed mesh
  // that crosses itself, repair's "before" count is the check's count, and
  // what repair leaves with zero pairs the check accepts.
  // The first perturbed sphere (in seed order) that crosses itself.
  TriMesh m;
  PrintabilityReport before;
  for (std::uint64_t seed = 1; seed <= 50 && before.self_intersecting_pairs == 0; ++seed) {
    const Soup s = perturbed_sphere(seed, 3, 0.3, 0);
    m = TriMesh();
    for (const Vec3d& p : s.positions) m.positions.push_back(p.cast<float>());
    m.faces = s.faces;
    before = check_printability(m);
  }
  ASSERT_GT(before.self_intersecting_pairs, 0u);
  MeshRepairReport rep;
  const TriMesh fixed = repair_mesh(m, {}, &rep);
  EXPECT_EQ(rep.self_intersecting_pairs_before, before.self_intersecting_pairs);
  EXPECT_EQ(check_printability(fixed).self_intersecting_pairs, rep.self_intersecting_pairs_after);
}

}  // namespace
}  // namespace hairfab
