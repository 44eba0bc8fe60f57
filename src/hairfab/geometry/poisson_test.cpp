#include "hairfab/geometry/poisson.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// Points on a regular latitude-longitude grid of a sphere, normals outward
// (or inward). Regular on purpose: the solver's trap (poisson.h) is
// perfectly regular input.
OrientedPoints sphere_grid(const Vec3f& centre, float radius, int rings, int sectors,
                           bool inward = false) {
  OrientedPoints p;
  for (int i = 1; i < rings; ++i) {
    const float theta = float(M_PI) * float(i) / float(rings);
    for (int j = 0; j < sectors; ++j) {
      const float phi = 2.f * float(M_PI) * float(j) / float(sectors);
      const Vec3f n(std::sin(theta) * std::cos(phi), std::cos(theta),
                    std::sin(theta) * std::sin(phi));
      p.points.push_back(centre + radius * n);
      p.normals.push_back(inward ? Vec3f(-n) : n);
    }
  }
  for (const float y : {1.f, -1.f}) {  // poles
    p.points.push_back(centre + radius * Vec3f(0, y, 0));
    p.normals.push_back(Vec3f(0, inward ? -y : y, 0));
  }
  return p;
}

// One solver thread (the default): deterministic, and fast on a loaded
// test machine.
PoissonOptions test_options(int depth) {
  PoissonOptions o;
  o.depth = depth;
  o.threads = 1;
  return o;
}

void expect_sphere(const TriMesh& m, const Vec3f& centre, float radius, float tol) {
  ASSERT_GT(m.num_faces(), 100u);
  const MeshTopology topo(m);
  EXPECT_TRUE(topo.is_closed_2_manifold());
  EXPECT_EQ(topo.num_isolated_vertices(), 0u);
  float worst = 0;
  for (const Vec3f& v : m.positions) worst = std::max(worst, std::abs((v - centre).norm() - radius));
  EXPECT_LT(worst, tol);
  const double volume = 4.0 / 3.0 * M_PI * radius * radius * radius;
  EXPECT_NEAR(m.signed_volume(), volume, 0.05 * volume);  // positive: outward faces
}

TEST(PoissonTest, RegularSphereGridGivesClosedSphere) {
  const OrientedPoints p = sphere_grid(Vec3f(1, 2, 3), 2.f, 30, 60);
  const TriMesh m = screened_poisson(p, LengthUnit::kCentimeter, test_options(6));
  EXPECT_EQ(m.unit, LengthUnit::kCentimeter);
  expect_sphere(m, Vec3f(1, 2, 3), 2.f, 0.05f);
}

TEST(PoissonTest, InwardNormalsStillGiveOutwardFaces) {
  const OrientedPoints p = sphere_grid(Vec3f(0, 0, 0), 1.f, 20, 40, /*inward=*/true);
  expect_sphere(screened_poisson(p, LengthUnit::kMeter, test_options(6)), Vec3f(0, 0, 0), 1.f,
                0.05f);
}

TEST(PoissonTest, TrimmingDropsSparseShellsAndKeepsTheSurfaceClosed) {
  // A densely sampled sphere and a far, sparse one.
  OrientedPoints p = sphere_grid(Vec3f(0, 0, 0), 1.f, 30, 60);
  const OrientedPoints sparse = sphere_grid(Vec3f(3, 0, 0), 0.5f, 4, 6);
  p.points.insert(p.points.end(), sparse.points.begin(), sparse.points.end());
  p.normals.insert(p.normals.end(), sparse.normals.begin(), sparse.normals.end());
  PoissonOptions o = test_options(6);
  const TriMesh all = screened_poisson(p, LengthUnit::kUnknown, o);
  std::size_t shells = 0;
  MeshTopology(all).face_components(&shells);
  EXPECT_GE(shells, 2u);
  o.trim_density_quantile = 0.3;
  const TriMesh trimmed = screened_poisson(p, LengthUnit::kUnknown, o);
  MeshTopology(trimmed).face_components(&shells);
  EXPECT_EQ(shells, 1u);
  expect_sphere(trimmed, Vec3f(0, 0, 0), 1.f, 0.05f);
}

TEST(PoissonTest, IsDeterministicWithOneThread) {
  const OrientedPoints p = sphere_grid(Vec3f(0, 0, 0), 1.f, 20, 40);
  const PoissonOptions o = test_options(6);
  EXPECT_EQ(screened_poisson(p, LengthUnit::kUnknown, o),
            screened_poisson(p, LengthUnit::kUnknown, o));
}

TEST(PoissonTest, RejectsBadInput) {
  OrientedPoints p = sphere_grid(Vec3f(0, 0, 0), 1.f, 10, 10);
  PoissonOptions o;
  o.depth = 4;
  EXPECT_THROW(screened_poisson(p, LengthUnit::kUnknown, o), InvalidArgument);
  o = {};
  o.scale = 1.0;
  EXPECT_THROW(screened_poisson(p, LengthUnit::kUnknown, o), InvalidArgument);
  o = {};
  o.trim_density_quantile = 1.0;
  EXPECT_THROW(screened_poisson(p, LengthUnit::kUnknown, o), InvalidArgument);
  o = {};
  o.jitter = -1;
  EXPECT_THROW(o.validate(), InvalidArgument);

  OrientedPoints bad = p;
  bad.normals[3] = Vec3f(std::numeric_limits<float>::quiet_NaN(), 0, 0);
  EXPECT_THROW(screened_poisson(bad, LengthUnit::kUnknown), InvalidData);
  bad = p;
  bad.normals[3] = Vec3f::Zero();
  EXPECT_THROW(screened_poisson(bad, LengthUnit::kUnknown), InvalidData);
  bad = p;
  bad.points[5].y() = std::numeric_limits<float>::infinity();
  EXPECT_THROW(screened_poisson(bad, LengthUnit::kUnknown), InvalidData);
  bad = p;
  bad.normals.pop_back();
  EXPECT_THROW(screened_poisson(bad, LengthUnit::kUnknown), InvalidData);
  bad.points.resize(9);
  bad.normals.resize(9);
  EXPECT_THROW(screened_poisson(bad, LengthUnit::kUnknown), InvalidData);
  EXPECT_THROW(screened_poisson(OrientedPoints{}, LengthUnit::kUnknown), InvalidData);
}

}  // namespace
}  // namespace hairfab
