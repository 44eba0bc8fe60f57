#include "hairfab/geometry/printability.h"

#include <gtest/gtest.h>

#include <set>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <utility>

#include "hairfab/testing/external_clients.h"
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
  testing::subdivide_on_unit_sphere(m, levels);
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
  // Asked for one solid, the second box is a piece that falls off the print.
  const PrintabilityReport one = check_printability(m, {.single_shell = true});
  EXPECT_FALSE(one.printable());
  EXPECT_TRUE(one.single_shell_required);
  ASSERT_FALSE(one.problems.empty());
  EXPECT_NE(one.problems[0].find("2 shells, one required"), std::string::npos) << one.problems[0];
  EXPECT_TRUE(check_printability(unit_box(), {.single_shell = true}).printable());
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

  // The face list holds exactly the faces of the pairs (all of them listed
  // as problems here).
  PrintabilityOptions all;
  all.max_reported = 1000;
  const PrintabilityReport a = check_printability(m, all);
  std::set<std::uint32_t> from_pairs;
  for (const std::string& p : a.problems) {
    unsigned f = 0, g = 0;
    if (std::sscanf(p.c_str(), "faces %u and %u intersect", &f, &g) == 2)
      from_pairs.insert({f, g});
  }
  EXPECT_EQ(a.self_intersecting_pairs, r.self_intersecting_pairs);
  EXPECT_EQ(std::vector<std::uint32_t>(from_pairs.begin(), from_pairs.end()),
            a.self_intersecting_faces);
  EXPECT_EQ(r.self_intersecting_faces, a.self_intersecting_faces);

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

// Speed: bench/check_bench.cpp.
TEST(Printability, LargeSphereIsPrintable) {
  const TriMesh m = make_octasphere(7);  // 131072 faces
  const PrintabilityReport r = check_printability(m);
  EXPECT_TRUE(r.printable());
  EXPECT_EQ(r.self_intersecting_pairs, 0u);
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
    EXPECT_EQ(e.option(), "printability.degenerate_area");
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

// Thickness ---------------------------------------------------------------

PrintabilityOptions thickness_options(double height_mm, double min_wall_mm,
                                      double max_thin = 0.05) {
  PrintabilityOptions o;
  o.print_height_mm = height_mm;
  o.min_wall_mm = min_wall_mm;
  o.max_thin_fraction = max_thin;
  return o;
}

bool has_problem(const PrintabilityReport& r, const std::string& text) {
  for (const std::string& p : r.problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

TEST(PrintabilityThickness, UncheckedByDefault) {
  const PrintabilityReport r = check_printability(unit_box());
  EXPECT_FALSE(r.thickness_checked);
  EXPECT_TRUE(r.thick_enough);
  EXPECT_TRUE(r.printable());
}

TEST(PrintabilityThickness, SlabThinnerOrThickerThanMinWall) {
  // Slab 1 x 10 x 10 (units): the two big faces (area 2 x 100) are 1 unit
  // apart, the four rims (area 4 x 10) 10 units. Height (y) is 10 units.
  const TriMesh slab = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 10, 10));
  const double big = 200.0 / 240.0;
  // 5 mm tall: walls of 0.5 mm (thin) and 5 mm.
  PrintabilityReport r = check_printability(slab, thickness_options(5.0, 0.8));
  EXPECT_TRUE(r.thickness_checked);
  EXPECT_NEAR(r.mm_per_unit, 0.5, 1e-12);
  EXPECT_NEAR(r.thin_fraction, big, 1e-6);
  EXPECT_NEAR(r.min_thickness_mm, 0.5, 1e-5);
  EXPECT_EQ(r.unmeasured_fraction, 0.0);
  EXPECT_FALSE(r.thick_enough);
  EXPECT_FALSE(r.printable());
  EXPECT_TRUE(has_problem(r, "83.3% of the surface is thinner than 0.8 mm at 5 mm height"))
      << r.problems.back();
  EXPECT_TRUE(r.closed && r.oriented && r.no_self_intersections);  // only thickness fails
  // 20 mm tall: 2 mm and 20 mm, all thick.
  r = check_printability(slab, thickness_options(20.0, 0.8));
  EXPECT_EQ(r.thin_fraction, 0.0);
  EXPECT_NEAR(r.min_thickness_mm, 2.0, 1e-5);
  EXPECT_TRUE(r.thick_enough);
  EXPECT_TRUE(r.printable());
  // Between the two walls: min_wall 3 mm at 20 mm catches the big faces.
  r = check_printability(slab, thickness_options(20.0, 3.0));
  EXPECT_NEAR(r.thin_fraction, big, 1e-6);
  // A tolerance above the thin fraction accepts it.
  r = check_printability(slab, thickness_options(20.0, 3.0, 0.9));
  EXPECT_TRUE(r.thick_enough);
  EXPECT_TRUE(r.printable());
}

TEST(PrintabilityThickness, ThickSpherePasses) {
  const TriMesh m = make_octasphere(4);  // radius 1: height 2
  const PrintabilityReport r = check_printability(m, thickness_options(200.0, 0.8));
  EXPECT_NEAR(r.mm_per_unit, 100.0, 1e-3);
  EXPECT_EQ(r.thin_fraction, 0.0);
  // Inward rays from the centroids pass near the centre: about a diameter.
  EXPECT_GT(r.min_thickness_mm, 190.0);
  EXPECT_LT(r.min_thickness_mm, 200.0 + 1e-3);
  EXPECT_TRUE(r.printable());
}

TEST(PrintabilityThickness, HollowShellWallIsMeasured) {
  // Outer sphere r = 1 and an inward-facing inner sphere r = 0.95: a shell
  // 0.05 thick. At 20 mm height (10 mm/unit) it is 0.5 mm; at 80 mm, 2 mm.
  TriMesh m = make_octasphere(4);
  TriMesh inner = make_octasphere(4);
  for (Vec3f& p : inner.positions) p *= 0.95f;
  for (Face& f : inner.faces) std::swap(f[1], f[2]);
  m.append(inner);
  PrintabilityReport r = check_printability(m, thickness_options(20.0, 0.8));
  EXPECT_TRUE(r.closed && r.oriented && r.positive_volume && r.no_self_intersections);
  EXPECT_NEAR(r.thin_fraction, 1.0, 1e-9);
  EXPECT_NEAR(r.min_thickness_mm, 0.5, 0.05);  // faceting moves centroids a little
  EXPECT_FALSE(r.printable());
  r = check_printability(m, thickness_options(80.0, 0.8));
  EXPECT_EQ(r.thin_fraction, 0.0);
  EXPECT_NEAR(r.min_thickness_mm, 2.0, 0.2);
  EXPECT_TRUE(r.printable());
}

TEST(PrintabilityThickness, EscapingRaysCountAsThin) {
  // Inside out: every inward ray leaves the box.
  TriMesh inverted = unit_box();
  for (Face& f : inverted.faces) std::swap(f[1], f[2]);
  PrintabilityReport r = check_printability(inverted, thickness_options(100.0, 0.8));
  EXPECT_NEAR(r.unmeasured_fraction, 1.0, 1e-9);
  EXPECT_NEAR(r.thin_fraction, 1.0, 1e-9);
  EXPECT_FALSE(r.thick_enough);
  EXPECT_TRUE(has_problem(r, "no wall behind it"));
  // Open: the triangle opposite the missing one has nothing behind it.
  TriMesh open = unit_box();
  open.faces.pop_back();
  r = check_printability(open, thickness_options(100.0, 0.8, 1.0));
  EXPECT_GT(r.unmeasured_fraction, 0.0);
  EXPECT_LT(r.unmeasured_fraction, 0.2);
  EXPECT_NEAR(r.thin_fraction, r.unmeasured_fraction, 1e-12);
  EXPECT_TRUE(r.thick_enough);  // max_thin_fraction 1 accepts it; closed does not
  EXPECT_FALSE(r.printable());
}

TEST(PrintabilityThickness, ZeroHeightFails) {
  TriMesh flat;
  flat.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1)};
  flat.faces = {{0, 2, 1}};
  const PrintabilityReport r = check_printability(flat, thickness_options(100.0, 0.8));
  EXPECT_TRUE(r.thickness_checked);
  EXPECT_FALSE(r.thick_enough);
  EXPECT_TRUE(has_problem(r, "zero height"));
  // An empty mesh: checked, not thick, no extra line.
  const PrintabilityReport e = check_printability(TriMesh{}, thickness_options(100.0, 0.8));
  EXPECT_FALSE(e.thick_enough);
  EXPECT_FALSE(e.printable());
}

TEST(PrintabilityThickness, DegenerateFacesAreLeftOut) {
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 10, 10));
  m.faces.push_back({0, 0, 1});
  const PrintabilityReport r = check_printability(m, thickness_options(20.0, 0.8));
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.thin_fraction, 0.0);
  EXPECT_NEAR(r.min_thickness_mm, 2.0, 1e-5);
}

TEST(PrintabilityThickness, OptionsValidate) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto expect_bad = [](const PrintabilityOptions& o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << field << ": no throw";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "printability." + field);
    }
  };
  for (double h : {-1.0, nan, inf}) expect_bad(thickness_options(h, 0.8), "print_height_mm");
  for (double w : {0.0, -0.5, nan, inf}) expect_bad(thickness_options(100, w), "min_wall_mm");
  for (double f : {-0.1, 1.5, nan}) expect_bad(thickness_options(100, 0.8, f), "max_thin_fraction");
  EXPECT_NO_THROW(thickness_options(0.0, 0.8, 0.0).validate());
  EXPECT_NO_THROW(thickness_options(100.0, 0.1, 1.0).validate());
  EXPECT_THROW(check_printability(unit_box(), thickness_options(-5, 0.8)), InvalidArgument);
}

// Speed: bench/check_bench.cpp.
TEST(PrintabilityThickness, LargeSphereIsThickEverywhere) {
  const TriMesh m = make_octasphere(6);  // 32768 faces
  PrintabilityOptions thick;
  thick.check_self_intersections = false;
  thick.print_height_mm = 200.0;
  const PrintabilityReport b = check_printability(m, thick);
  EXPECT_TRUE(b.thickness_checked);
  EXPECT_EQ(b.thin_fraction, 0.0);
  EXPECT_NEAR(b.min_thickness_mm, 200.0, 2.0);  // a sphere's inward ray crosses its diameter
  EXPECT_TRUE(b.printable());
}

// External clients ----------------------------------------------------------

// ASCII STL (facet normals from the winding), written here because the
// geometry tests do not link the io layer.
void write_ascii_stl(const TriMesh& m, const std::filesystem::path& path) {
  std::ofstream out(path);
  out << "solid test\n";
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const Vec3f n = m.face_normal(f).normalized();
    out << " facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n  outer loop\n";
    for (std::uint32_t v : m.faces[f]) {
      const Vec3f& p = m.positions[v];
      out << "   vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
  ASSERT_TRUE(out.good()) << path;
}

TEST(PrintabilityExternal, SlicersAgreeWithCheckPrintability) {
  const bool have_prusa = testing::program_available("prusa-slicer");
  const bool have_admesh = testing::program_available("admesh");
  if (!have_prusa && !have_admesh) GTEST_SKIP() << "neither prusa-slicer nor admesh installed";
  testing::TempDir dir;
  struct Case {
    std::string name;
    TriMesh mesh;
  };
  TriMesh open = make_box_mesh(Vec3f(0, 0, 0), Vec3f(10, 20, 5));
  open.faces.pop_back();
  TriMesh inverted = make_box_mesh(Vec3f(0, 0, 0), Vec3f(10, 20, 5));
  for (Face& f : inverted.faces) std::swap(f[1], f[2]);
  const std::vector<Case> cases = {{"box", make_box_mesh(Vec3f(0, 0, 0), Vec3f(10, 20, 5))},
                                   {"sphere", make_octasphere(3)},
                                   {"open_box", open},
                                   {"inverted_box", inverted}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::filesystem::path path = dir / (c.name + ".stl");
    write_ascii_stl(c.mesh, path);
    const PrintabilityReport r = check_printability(c.mesh);
    // One prusa-slicer call takes 0.2-0.6 s (start-up): a closed and a
    // broken mesh only.
    if (have_prusa && (c.name == "box" || c.name == "open_box")) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::optional<bool> manifold = testing::prusa_slicer_manifold(path.string());
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("prusa-slicer --info %s: %.2f s\n", c.name.c_str(), s);
      ASSERT_TRUE(manifold.has_value());
      // PrusaSlicer's "manifold" is topological: closed, each edge twice.
      EXPECT_EQ(*manifold, r.closed && r.edge_manifold);
    }
    if (have_admesh) {
      const std::optional<testing::AdmeshReport> a = testing::admesh_check(path.string());
      ASSERT_TRUE(a.has_value());
      EXPECT_EQ(a->facets, static_cast<long>(c.mesh.num_faces()));
      // The normals written match the winding (a filled hole adds one more).
      if (r.closed) {
        EXPECT_EQ(a->normals_fixed, 0);
      }
      // ADMesh also orients: clean iff closed, oriented and outward.
      EXPECT_EQ(a->clean(), r.printable());
      EXPECT_EQ(a->disconnected_facets == 0, r.closed);
    }
  }
}

TEST(PrintabilityExternal, ClientsRejectGarbage) {
  testing::TempDir dir;
  const std::filesystem::path path = dir / "garbage.stl";
  std::ofstream(path) << "not an stl";
  EXPECT_EQ(testing::shell_quote("a'b c"), "'a'\\''b c'");
  if (testing::program_available("admesh")) {
    EXPECT_THROW(testing::admesh_check(path.string()), Error);
    EXPECT_THROW(testing::admesh_check((dir / "missing 'x'.stl").string()), Error);
  }
}

}  // namespace
}  // namespace hairfab
