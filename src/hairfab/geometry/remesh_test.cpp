#include "hairfab/geometry/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/mesh_repair.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// Latitude-longitude sphere: slivers at the poles, long thin quads near
// them, so a remesher has real work to do. `rings` latitude bands, `segs`
// longitude segments; radius perturbed by `noise` (relative, seeded) for a
// bumpy surface. Closed and outward oriented. With upper_half_only the
// mesh is the open cap y >= 0 (boundary on the equator, rings even).
TriMesh make_uv_sphere(int rings, int segs, float noise = 0.f, bool upper_half_only = false,
                       float jitter = 0.f) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  TriMesh m;
  m.unit = LengthUnit::kCentimeter;
  const int last_ring = upper_half_only ? rings / 2 : rings;
  m.positions.emplace_back(0.f, 1.f, 0.f);  // north pole
  for (int i = 1; i < last_ring + (upper_half_only ? 1 : 0); ++i)
    for (int j = 0; j < segs; ++j) {
      const bool on_equator_boundary = upper_half_only && i == last_ring;
      // Jittered angles spread the edge lengths (as in a reconstruction).
      const float jit = on_equator_boundary ? 0.f : jitter;
      const float th = float(M_PI) * (float(i) + jit * u(rng)) / float(rings);
      const float ph = 2.f * float(M_PI) * (float(j) + jit * u(rng)) / float(segs);
      // Smooth bumps (area and volume well defined at any resolution) plus
      // optional per-vertex noise.
      const float bump = 0.05f * std::sin(3.f * th) * std::cos(4.f * ph);
      const float r = on_equator_boundary ? 1.f : 1.f + bump + noise * u(rng);
      m.positions.emplace_back(r * std::sin(th) * std::cos(ph), r * std::cos(th),
                               r * std::sin(th) * std::sin(ph));
    }
  auto ring = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * segs + (j % segs)); };
  for (int j = 0; j < segs; ++j) m.faces.push_back({0, ring(1, j + 1), ring(1, j)});
  const int bands = upper_half_only ? last_ring : rings - 1;
  for (int i = 1; i < bands; ++i)
    for (int j = 0; j < segs; ++j) {
      m.faces.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
      m.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
    }
  if (!upper_half_only) {
    const auto south = std::uint32_t(m.positions.size());
    m.positions.emplace_back(0.f, -1.f, 0.f);
    for (int j = 0; j < segs; ++j)
      m.faces.push_back({south, ring(rings - 1, j), ring(rings - 1, j + 1)});
  }
  return m;
}

double mean_edge_length(const TriMesh& m) {
  double sum = 0;
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) sum += (m.positions[f[k]] - m.positions[f[(k + 1) % 3]]).norm();
  return sum / (3.0 * double(m.faces.size()));
}

// The pipeline's case: a ~150k-face bumpy closed surface to 100k faces.
// Prints CPU time and quality per iteration count; not run by default
// (--gtest_also_run_disabled_tests --gtest_filter=Remesh.DISABLED_*).
TEST(Remesh, DISABLED_Benchmark150kTo100k) {
  const TriMesh in = make_uv_sphere(300, 250, 0.003f, false, 0.35f);  // 149,500 faces
  const double target_l = edge_length_for_faces(in.area(), 100'000);
  for (int it : {1, 2, 3, 5}) {
    RemeshOptions opt;
    opt.iterations = it;
    const std::clock_t c0 = std::clock();
    const TriMesh out = remesh_isotropic(in, opt);
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    std::size_t off = 0, total = 0;
    for (const Face& f : out.faces)
      for (int k = 0; k < 3; ++k, ++total) {
        const double e = (out.positions[f[k]] - out.positions[f[(k + 1) % 3]]).norm();
        if (e < 0.5 * target_l || e > 1.5 * target_l) ++off;
      }
    std::printf(
        "%zu faces, %d iterations -> %zu faces in %.2f s CPU; mean edge / target %.3f, "
        "edges outside [0.5, 1.5] x target %.3f%%, volume ratio %.5f\n",
        in.num_faces(), it, out.num_faces(), cpu, mean_edge_length(out) / target_l,
        100.0 * double(off) / double(total), out.signed_volume() / in.signed_volume());
    EXPECT_TRUE(MeshTopology(out).is_closed_2_manifold());
  }
}

TEST(Remesh, EdgeLengthForFacesRoundTrip) {
  const double l = edge_length_for_faces(10.0, 1000);
  EXPECT_NEAR(1000.0 * std::sqrt(3.0) / 4.0 * l * l, 10.0, 1e-9);
  EXPECT_EQ(edge_length_for_faces(0.0, 10), 0.0);
  EXPECT_EQ(edge_length_for_faces(1.0, 0), 0.0);
}

TEST(Remesh, ClosedSphereStaysClosedWithTargetFaces) {
  const TriMesh in = make_uv_sphere(60, 80, 0.002f, false, 0.35f);  // 9440 faces
  ASSERT_TRUE(MeshTopology(in).is_closed_2_manifold());
  RemeshOptions opt;
  opt.target_faces = 4000;
  const TriMesh out = remesh_isotropic(in, opt);
  EXPECT_EQ(out.unit, in.unit);

  const PrintabilityReport rep = check_printability(out);
  EXPECT_TRUE(rep.printable()) << (rep.problems.empty() ? "" : rep.problems.front());
  EXPECT_EQ(rep.shells, 1u);
  EXPECT_EQ(MeshTopology(out).euler_characteristic(), 2);  // still a sphere

  const double target_l = edge_length_for_faces(in.area(), opt.target_faces);
  EXPECT_NEAR(double(out.num_faces()), double(opt.target_faces), 0.15 * opt.target_faces);
  EXPECT_NEAR(mean_edge_length(out), target_l, 0.1 * target_l);
  EXPECT_NEAR(out.signed_volume(), in.signed_volume(), 0.02 * in.signed_volume());
  EXPECT_NEAR(out.area(), in.area(), 0.02 * in.area());

  // Near-uniform: few edges far from the target (CGAL keeps them within
  // [4/5, 4/3] of it, up to the last relaxation).
  std::size_t off = 0, total = 0;
  for (const Face& f : out.faces)
    for (int k = 0; k < 3; ++k, ++total) {
      const double e = (out.positions[f[k]] - out.positions[f[(k + 1) % 3]]).norm();
      if (e < 0.5 * target_l || e > 1.5 * target_l) ++off;
    }
  EXPECT_LT(double(off), 0.02 * double(total));
}

TEST(Remesh, ExplicitEdgeLengthWins) {
  const TriMesh in = make_uv_sphere(30, 40);
  RemeshOptions opt;
  opt.target_edge_length = 0.1;
  opt.iterations = 2;
  const TriMesh out = remesh_isotropic(in, opt);
  EXPECT_NEAR(mean_edge_length(out), 0.1, 0.01);
  EXPECT_TRUE(MeshTopology(out).is_closed_2_manifold());
}

TEST(Remesh, OpenCapKeepsItsBoundary) {
  const TriMesh in = make_uv_sphere(40, 48, 0.01f, /*upper_half_only=*/true);
  const MeshTopology in_topo(in);
  ASSERT_EQ(in_topo.boundary_loops().size(), 1u);
  RemeshOptions opt;
  opt.target_faces = 1500;
  const TriMesh out = remesh_isotropic(in, opt);
  const MeshTopology topo(out);
  ASSERT_EQ(topo.boundary_loops().size(), 1u);
  EXPECT_TRUE(topo.is_edge_manifold() && topo.is_vertex_manifold() && topo.is_oriented());
  // The boundary stays on the equator and keeps every input boundary vertex.
  std::set<std::tuple<float, float, float>> out_pts;
  for (const Vec3f& p : out.positions) out_pts.emplace(p.x(), p.y(), p.z());
  const auto in_loops = in_topo.boundary_loops();
  for (std::uint32_t v : in_loops[0]) {
    const Vec3f& p = in.positions[v];
    EXPECT_TRUE(out_pts.count({p.x(), p.y(), p.z()})) << "boundary vertex " << v << " moved";
  }
  const auto out_loops = topo.boundary_loops();
  for (std::uint32_t v : out_loops[0]) EXPECT_NEAR(out.positions[v].y(), 0.f, 1e-5f);
  // A lat-long cap (edges of one length, a fixed boundary) lands anywhere
  // in CGAL's [4/5, 4/3] band; the target scale is calibrated on hair.
  EXPECT_NEAR(double(out.num_faces()), 1500.0, 0.25 * 1500.0);
}

TEST(Remesh, RejectsBadOptions) {
  const TriMesh in = make_uv_sphere(10, 12);
  auto expect_bad = [&](RemeshOptions o, const std::string& field) {
    try {
      remesh_isotropic(in, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "remeshing." + field);
    }
  };
  RemeshOptions o;
  o.target_faces = 10;
  expect_bad(o, "target_faces");
  o = {};
  o.target_edge_length = -1;
  expect_bad(o, "target_edge_length");
  o.target_edge_length = std::numeric_limits<double>::quiet_NaN();
  expect_bad(o, "target_edge_length");
  o.target_edge_length = 1e-6;  // ~10^13 faces on a unit sphere
  expect_bad(o, "target_edge_length");
  o = {};
  o.iterations = 0;
  expect_bad(o, "iterations");
  o = {};
  o.relaxation_steps = -1;
  expect_bad(o, "relaxation_steps");
}

TEST(Remesh, RejectsMeshesCgalCannotTake) {
  EXPECT_THROW(remesh_isotropic(TriMesh{}), InvalidData);

  TriMesh nan = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  nan.positions[3].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(remesh_isotropic(nan), InvalidData);

  TriMesh repeated = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  repeated.faces[0] = {0, 0, 1};
  EXPECT_THROW(remesh_isotropic(repeated), InvalidData);

  // Three faces on one edge.
  TriMesh fin = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  fin.positions.emplace_back(0.5f, 0.5f, -1.f);
  fin.faces.push_back({0, 1, 8});
  EXPECT_THROW(remesh_isotropic(fin), InvalidData);

  // Two boxes sharing only a vertex (bow tie).
  TriMesh bowtie = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  TriMesh second = testing::make_box_mesh(Vec3f(1, 1, 1), Vec3f(2, 2, 2));
  const auto base = std::uint32_t(bowtie.positions.size());
  bowtie.append(second);
  for (Face& f : bowtie.faces)
    for (auto& v : f)
      if (v == base) v = 7;  // second box's corner (1,1,1) is the first's vertex 7
  EXPECT_THROW(remesh_isotropic(bowtie), InvalidData);

  // A flipped face.
  TriMesh flipped = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  std::swap(flipped.faces[0][0], flipped.faces[0][1]);
  EXPECT_THROW(remesh_isotropic(flipped), InvalidData);

  // A zero-area face (collinear vertices) in an otherwise fine mesh.
  TriMesh sliver;
  sliver.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
  sliver.faces = {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}};
  EXPECT_THROW(remesh_isotropic(sliver), InvalidData);
}

// Random soups, raw and after repair_mesh (the pipeline's order), either
// remesh to a valid mesh or raise InvalidData; never crash. (This found the
// CGAL 5.5 relaxation crash noted in remesh.cpp; HAIRFAB_FUZZ_TRIALS=20000
// runs a longer campaign.)
TEST(Remesh, RandomInputsNeverCrash) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> coord(0, 4);
  int remeshed = 0;
  const int trials =
      std::getenv("HAIRFAB_FUZZ_TRIALS") ? std::atoi(std::getenv("HAIRFAB_FUZZ_TRIALS")) : 200;
  for (int trial = 0; trial < trials; ++trial) {
    TriMesh m;
    const int nv = 4 + int(rng() % 20), nf = 1 + int(rng() % 40);
    for (int i = 0; i < nv; ++i)
      m.positions.emplace_back(float(coord(rng)), float(coord(rng)), float(coord(rng)));
    for (int f = 0; f < nf; ++f)
      m.faces.push_back(
          {std::uint32_t(rng() % nv), std::uint32_t(rng() % nv), std::uint32_t(rng() % nv)});
    if (trial % 2) m = repair_mesh(m);
    RemeshOptions opt;
    opt.target_faces = 200;
    opt.iterations = 1;
    try {
      const TriMesh out = remesh_isotropic(m, opt);
      ASSERT_NO_THROW(out.validate()) << "trial " << trial;
      const MeshTopology topo(out);
      EXPECT_TRUE(topo.is_edge_manifold() && topo.is_oriented()) << "trial " << trial;
      ++remeshed;
    } catch (const InvalidData&) {
    }
  }
  EXPECT_GT(remeshed, 0);
}

}  // namespace
}  // namespace hairfab
