#include "hairfab/geometry/surface_trace.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// n x n quads on [0, 1]^2 at z = 0, each split along an alternating diagonal;
// interior vertices jittered by up to `jitter` of a cell (irregular
// triangulation of a plane). Normals +z.
// (Its own jitter, not make_grid_mesh's: interior only, in cells, x first.)
TriMesh make_flat_grid(int n, float jitter, unsigned seed = 5) {
  const float h = 1.f / float(n);
  TriMesh m = testing::make_grid_mesh(n, n, h, 0.f, 0, testing::GridDiagonals::kAlternateMainFirst);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      Vec3f& p = m.positions[std::size_t(j * (n + 1) + i)];
      const float dx = jitter * h * u(rng), dy = jitter * h * u(rng);
      p += Vec3f(dx, dy, 0.f);
    }
  return m;
}

// Open cylinder of radius 1 around z, `segs` segments, `rings` bands on z in [0, 1].
TriMesh make_cylinder(int segs, int rings) { return testing::make_cylinder_mesh(1.f, 0.f, 1.f, segs, rings); }

// A face whose plane holds p (to 1e-5) and whose triangle contains it.
SurfacePoint locate_planar(const TriMesh& m, const Vec3f& p) {
  for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
    const Vec3f A = m.positions[m.faces[f][0]], B = m.positions[m.faces[f][1]], C = m.positions[m.faces[f][2]];
    const Vec3f n = (B - A).cross(C - A);
    if (std::abs((p - A).dot(n.normalized())) > 1e-5f) continue;
    const float l0 = (C - B).cross(p - B).dot(n) / n.squaredNorm(), l1 = (A - C).cross(p - C).dot(n) / n.squaredNorm();
    const float l2 = 1.f - l0 - l1;
    if (l0 >= 0 && l1 >= 0 && l2 >= 0) return {f, Vec3f(l0, l1, l2)};
  }
  ADD_FAILURE() << "point not on the mesh";
  return {};
}

// The face of a sphere mesh hit by the ray from the centre through p.
SurfacePoint locate_radial(const TriMesh& m, const Vec3f& p) {
  for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
    const Vec3f a = m.positions[m.faces[f][0]], b = m.positions[m.faces[f][1]], c = m.positions[m.faces[f][2]];
    const float l0 = b.cross(c).dot(p), l1 = c.cross(a).dot(p), l2 = a.cross(b).dot(p);
    if (l0 >= 0 && l1 >= 0 && l2 >= 0) {
      const float s = l0 + l1 + l2;
      return {f, Vec3f(l0 / s, l1 / s, l2 / s)};
    }
  }
  ADD_FAILURE() << "no face under the ray";
  return {};
}

TEST(SurfaceTrace, FlatGridInsideEndsAtStartPlusDistanceTimesDirection) {
  const TriMesh m = make_flat_grid(12, 0.3f);
  const MeshTopology topo(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  int traced = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3f p(0.3f + 0.4f * u(rng), 0.3f + 0.4f * u(rng), 0.f);
    const float a = 2.f * float(M_PI) * u(rng);
    const Vec3f t(std::cos(a), std::sin(a), 0.f);
    const float d = 0.28f * u(rng);  // stays inside [0.02, 0.98]^2
    const SurfaceStep step = trace_on_surface(m, topo, locate_planar(m, p), t, d);
    ASSERT_EQ(step.stop, StopReason::kDistance);
    EXPECT_FLOAT_EQ(step.travelled, d);
    EXPECT_LT((position(m, step.end) - (p + d * t)).norm(), 1e-5f) << "trial " << trial;
    EXPECT_LT((step.direction - t).norm(), 1e-5f);
    traced += step.crossings > 2;
  }
  EXPECT_GT(traced, 100);  // most traces cross several edges
}

TEST(SurfaceTrace, FlatGridStopsAtTheBoundary) {
  const TriMesh m = make_flat_grid(12, 0.3f);
  const MeshTopology topo(m);
  const Vec3f p(0.4f, 0.45f, 0.f), t = Vec3f(0.8f, 0.6f, 0.f);
  const SurfaceStep step = trace_on_surface(m, topo, locate_planar(m, p), t, 2.f);
  EXPECT_EQ(step.stop, StopReason::kBoundary);
  EXPECT_NEAR(step.travelled, 0.6f / 0.8f, 1e-5f);  // reaches x = 1 first
  const Vec3f e = position(m, step.end);
  EXPECT_NEAR(e.x(), 1.f, 1e-5f);
  EXPECT_LT((e - (p + step.travelled * t)).norm(), 1e-5f);
}

// Icosphere level 4: edges ~0.063 rad. The developed straight path is a
// polyhedral geodesic, not the great circle: over 1.5 rad it drifts off the
// great circle's plane by up to 8.4e-3 (measured over these 10 traces, about
// 0.13 edge) and its angle differs from d by < 1e-3 (the inscribed mesh is
// slightly smaller than the sphere). Bounds: 1.5e-2 off-plane, 3e-3 in angle.
TEST(SurfaceTrace, SphereFollowsTheGreatCircle) {
  const TriMesh m = testing::make_icosphere(1.f, 4);
  const MeshTopology topo(m);
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3f p = Vec3f(g(rng), g(rng), g(rng)).normalized();
    const SurfacePoint sp = locate_radial(m, p);
    const Vec3f x = position(m, sp);
    const Vec3f t = Vec3f(g(rng), g(rng), g(rng)).cross(x).normalized();
    const float d = 1.5f;
    const SurfaceStep step = trace_on_surface(m, topo, sp, t, d);
    ASSERT_EQ(step.stop, StopReason::kDistance);
    EXPECT_FLOAT_EQ(step.travelled, d);
    const Vec3f e = position(m, step.end).normalized();
    const Vec3f plane = x.cross(t).normalized();
    EXPECT_LT(std::abs(e.dot(plane)), 1.5e-2f) << "off the great circle";
    const float angle = std::atan2(x.normalized().cross(e).norm(), x.normalized().dot(e));
    EXPECT_NEAR(angle, d, 3e-3f);
  }
}

TEST(SurfaceTrace, ClosedPathAroundACylinderReturnsToStart) {
  const int segs = 256;
  const TriMesh m = make_cylinder(segs, 4);
  const MeshTopology topo(m);
  // Start inside a quad at z = 0.37, direction around the axis (+phi).
  const float a = 2.f * float(M_PI) * 0.5f / float(segs);
  const Vec3f p(std::cos(a) * std::cos(float(M_PI) / segs), std::sin(a) * std::cos(float(M_PI) / segs), 0.37f);
  const SurfacePoint sp = locate_planar(m, p);
  const Vec3f x = position(m, sp);
  const Vec3f t(-std::sin(a), std::cos(a), 0.f);
  const double perimeter = 2.0 * segs * std::sin(M_PI / segs);  // of the polygon
  const SurfaceStep once = trace_on_surface(m, topo, sp, t, float(perimeter));
  ASSERT_EQ(once.stop, StopReason::kDistance);
  EXPECT_LT((position(m, once.end) - x).norm(), 1e-4f);
  // 2 pi overshoots the polygon by 2 pi - perimeter (1.6e-4 at 256 segments).
  const SurfaceStep full = trace_on_surface(m, topo, sp, t, float(2 * M_PI));
  EXPECT_LT((position(m, full.end) - x).norm(), float(2 * M_PI - perimeter) + 1e-4f);
  EXPECT_NEAR(position(m, full.end).z(), 0.37f, 1e-5f);  // developable: stays on its circle
}

TEST(SurfaceTrace, CubeEdgeUnfoldsWithTheSameAngle) {
  const TriMesh m = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  const MeshTopology topo(m);
  // Face x = 1 is triangles {1, 3, 5} and {3, 7, 5}; start at (1, 0.5, 0.3).
  const Vec3f p(1.f, 0.5f, 0.3f);
  const SurfacePoint sp = locate_planar(m, p);
  ASSERT_NEAR(position(m, sp).z(), 0.3f, 1e-6f);
  // (0, 0.8, 0.6) reaches the edge y = 1 after 0.625 at z = 0.675, then
  // continues on face y = 1 as (-0.8, 0, 0.6): 0.8 to the edge, 0.6 along it.
  const SurfaceStep step = trace_on_surface(m, topo, sp, Vec3f(0.f, 0.8f, 0.6f), 1.f);
  ASSERT_EQ(step.stop, StopReason::kDistance);
  EXPECT_LT((position(m, step.end) - Vec3f(0.7f, 1.f, 0.9f)).norm(), 1e-5f);
  EXPECT_LT((step.direction - Vec3f(-0.8f, 0.f, 0.6f)).norm(), 1e-5f);
}

TEST(SurfaceTrace, FieldFollowingMeridiansStaysOnOneMeridian) {
  const TriMesh m = testing::make_icosphere(1.f, 4);
  const MeshTopology topo(m);
  std::vector<Vec3f> field;  // meridian tangents (towards +z; sign-free anyway)
  for (const Vec3f& v : m.positions) {
    const Vec3f t = Vec3f::UnitZ() - v.z() * v;
    field.push_back(t.norm() > 1e-6f ? Vec3f(t.normalized()) : Vec3f(1, 0, 0));
  }
  // Flip half the vectors: a line field has no sign.
  for (std::size_t v = 0; v < field.size(); v += 2) field[v] = -field[v];
  const Vec3f p = Vec3f(0.6f, 0.3f, -0.5f).normalized();
  const SurfacePoint sp = locate_radial(m, p);
  FieldTraceOptions options;
  options.num_steps = 12;  // 12 mean edges ~ 0.75 rad: stays clear of the pole
  const double h = mean_edge_length(m);
  float first_dz[2] = {0, 0};
  for (const int sign : {1, -1}) {
    const FieldTrace tr = trace_along_field(m, topo, sp, field, options, sign);
    ASSERT_EQ(tr.points.size(), 13u);
    EXPECT_EQ(tr.stop, StopReason::kDistance);
    const Vec3f x0 = position(m, sp);
    const Vec3f plane = Vec3f::UnitZ().cross(x0).normalized();  // the meridian's plane
    float z_prev = x0.z(), dz0 = 0.f;
    for (std::size_t k = 1; k < tr.points.size(); ++k) {
      const Vec3f x = position(m, tr.points[k]);
      EXPECT_LT(std::abs(x.normalized().dot(plane)), 1.5e-2f) << "step " << k;  // as above
      EXPECT_NEAR(tr.distances[k], float(double(k) * h), 1e-4f);
      // Every step goes the same way along the meridian (sign-aligned field).
      const float dz = x.z() - z_prev;
      if (k == 1) dz0 = dz;
      EXPECT_GT(dz * dz0, 0.f) << "step " << k << " turned back";
      z_prev = x.z();
    }
    first_dz[sign > 0 ? 0 : 1] = dz0;
    EXPECT_GT(std::abs(position(m, tr.points.back()).z() - x0.z()), 0.3f);  // it moved along the meridian
  }
  EXPECT_LT(first_dz[0] * first_dz[1], 0.f);  // sign -1 walks the other way
}

TEST(SurfaceTrace, StartAtAVertexAlongAnEdge) {
  const TriMesh m = make_flat_grid(8, 0.f);
  const MeshTopology topo(m);
  const std::uint32_t v = 4 * 9 + 4;  // (0.5, 0.5)
  const SurfacePoint sp = vertex_surface_point(m, topo, v);
  EXPECT_LT((position(m, sp) - Vec3f(0.5f, 0.5f, 0.f)).norm(), 1e-7f);
  const std::vector<Vec3f> dirs = {Vec3f(1, 0, 0), Vec3f(-1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, -1, 0),
                                   Vec3f(1, 1, 0).normalized(), Vec3f(-1, -1, 0).normalized(),
                                   Vec3f(1, -1, 0).normalized(), Vec3f(0.3f, 0.9f, 0).normalized()};
  for (const Vec3f& t : dirs) {
    const SurfaceStep step = trace_on_surface(m, topo, sp, t, 0.4f);  // through several vertices
    ASSERT_EQ(step.stop, StopReason::kDistance) << t.transpose();
    EXPECT_LT((position(m, step.end) - (Vec3f(0.5f, 0.5f, 0.f) + 0.4f * t)).norm(), 1e-5f) << t.transpose();
  }
}

TEST(SurfaceTrace, ZeroDistanceReturnsTheStart) {
  const TriMesh m = make_flat_grid(4, 0.2f);
  const MeshTopology topo(m);
  const SurfacePoint sp{3, Vec3f(0.2f, 0.3f, 0.5f)};
  const SurfaceStep step = trace_on_surface(m, topo, sp, Vec3f(1, 2, 3), 0.f);
  EXPECT_EQ(step.stop, StopReason::kDistance);
  EXPECT_EQ(step.travelled, 0.f);
  EXPECT_EQ(step.end.face, 3u);
  EXPECT_LT((step.end.bary - sp.bary).norm(), 1e-7f);
  EXPECT_LT((step.direction - Vec3f(1, 2, 0).normalized()).norm(), 1e-6f);  // projected onto z = 0
}

TEST(SurfaceTrace, BadArgumentsAreRefused) {
  const TriMesh m = make_flat_grid(4, 0.2f);
  const MeshTopology topo(m);
  const SurfacePoint sp{3, Vec3f(0.2f, 0.3f, 0.5f)};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(trace_on_surface(m, topo, sp, Vec3f::Zero(), 0.1f), InvalidArgument);
  EXPECT_THROW(trace_on_surface(m, topo, sp, Vec3f(nan, 0, 0), 0.1f), InvalidArgument);
  EXPECT_THROW(trace_on_surface(m, topo, sp, Vec3f(0, 0, 1), 0.1f), InvalidArgument);  // normal to the face
  EXPECT_THROW(trace_on_surface(m, topo, sp, Vec3f(1, 0, 0), -0.1f), InvalidArgument);
  EXPECT_THROW(trace_on_surface(m, topo, sp, Vec3f(1, 0, 0), nan), InvalidArgument);
  EXPECT_THROW(trace_on_surface(m, topo, {999, sp.bary}, Vec3f(1, 0, 0), 0.1f), InvalidArgument);
  EXPECT_THROW(trace_on_surface(m, topo, {3, Vec3f(0.5f, 0.5f, 0.5f)}, Vec3f(1, 0, 0), 0.1f), InvalidArgument);
  EXPECT_THROW(trace_on_surface(m, topo, {3, Vec3f(nan, 0.5f, 0.5f)}, Vec3f(1, 0, 0), 0.1f), InvalidArgument);
  EXPECT_THROW(vertex_surface_point(m, topo, 1000), InvalidArgument);
  const std::vector<Vec3f> short_field(3, Vec3f(1, 0, 0));
  EXPECT_THROW(trace_along_field(m, topo, sp, short_field), InvalidArgument);
  const std::vector<Vec3f> field(m.num_vertices(), Vec3f(1, 0, 0));
  EXPECT_THROW(trace_along_field(m, topo, sp, field, {}, 0), InvalidArgument);
  FieldTraceOptions bad;
  bad.step = -1;
  EXPECT_THROW(trace_along_field(m, topo, sp, field, bad), InvalidArgument);
  std::vector<Vec3f> nan_field = field;
  nan_field[m.faces[3][0]] = Vec3f(nan, 0, 0);
  EXPECT_THROW(trace_along_field(m, topo, sp, nan_field), InvalidData);
}

TEST(SurfaceTrace, DegenerateFaceStopsTheWalk) {
  // Two triangles sharing edge 1-2; the second is flat (vertex 3 on the edge's line).
  TriMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(2, -1, 0)};
  m.faces = {{0, 1, 2}, {2, 1, 3}};
  const MeshTopology topo(m);
  const SurfaceStep step = trace_on_surface(m, topo, {0, Vec3f(0.6f, 0.2f, 0.2f)}, Vec3f(1, 1, 0), 1.f);
  EXPECT_EQ(step.stop, StopReason::kDegenerateFace);
  EXPECT_LT(step.travelled, 1.f);
  const Vec3f e = position(m, step.end);
  EXPECT_NEAR(e.x() + e.y(), 1.f, 1e-6f);  // on the shared edge x + y = 1
  EXPECT_THROW(trace_on_surface(m, topo, {1, Vec3f(0.3f, 0.3f, 0.4f)}, Vec3f(1, 0, 0), 0.1f), InvalidData);
}

TEST(SurfaceTrace, NonManifoldEdgeStopsTheWalk) {
  // Three triangles on edge 0-1 (a fin).
  TriMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0.5f, 1, 0), Vec3f(0.5f, -1, 0), Vec3f(0.5f, 0, 1)};
  m.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshTopology topo(m);
  ASSERT_FALSE(topo.is_edge_manifold());
  const SurfaceStep step = trace_on_surface(m, topo, {0, Vec3f(0.3f, 0.3f, 0.4f)}, Vec3f(0, -1, 0), 1.f);
  EXPECT_EQ(step.stop, StopReason::kNonManifoldEdge);
  EXPECT_NEAR(position(m, step.end).y(), 0.f, 1e-6f);
  EXPECT_NEAR(step.travelled, 0.4f, 1e-5f);  // height of the start above the edge
}

TEST(SurfaceTrace, InterpolationReproducesLinearAttributes) {
  const TriMesh m = make_flat_grid(4, 0.2f);
  const MeshTopology topo(m);
  std::vector<float> xy;
  for (const Vec3f& p : m.positions) xy.insert(xy.end(), {p.x(), 2.f * p.y() + 1.f});
  const SurfacePoint sp{5, Vec3f(0.1f, 0.6f, 0.3f)};
  const Vec3f x = position(m, sp);
  const std::vector<float> v = interpolate(m, sp, xy, 2);
  EXPECT_NEAR(v[0], x.x(), 1e-6f);
  EXPECT_NEAR(v[1], 2.f * x.y() + 1.f, 1e-6f);
  EXPECT_LT((interpolate(m, sp, m.positions) - x).norm(), 1e-6f);
  EXPECT_THROW(interpolate(m, sp, xy, 3), InvalidArgument);
  EXPECT_THROW(interpolate(m, sp, std::vector<Vec3f>(2)), InvalidArgument);
}

TEST(SurfaceTrace, MeanEdgeLengthCountsEachEdgeOnce) {
  const TriMesh box = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  EXPECT_NEAR(mean_edge_length(box), (12.0 + 6.0 * std::sqrt(2.0)) / 18.0, 1e-6);
  EXPECT_EQ(mean_edge_length(TriMesh{}), 0.0);
}

}  // namespace
}  // namespace hairfab
