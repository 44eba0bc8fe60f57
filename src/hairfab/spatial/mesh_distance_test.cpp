#include "hairfab/spatial/mesh_distance.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "hairfab/testing/testing.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using testing::make_icosphere;

using Vec3d = Eigen::Vector3d;

// Torus around the z axis (major radius R, minor radius r), outward faces.
TriMesh make_torus(float major, float minor, int nu, int nv) {
  TriMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float u = 2.f * float(M_PI) * i / nu, v = 2.f * float(M_PI) * j / nv;
      m.positions.emplace_back((major + minor * std::cos(v)) * std::cos(u),
                               (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v));
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Independent brute force: project onto the plane; inside the triangle the
// projection is closest, otherwise the nearest of the three edges.
double brute_force_distance(const TriMesh& m, const Vec3f& pf) {
  const Vec3d p = pf.cast<double>();
  double best = std::numeric_limits<double>::infinity();
  auto seg = [&](const Vec3d& a, const Vec3d& b) {
    const Vec3d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm();
  };
  for (const Face& f : m.faces) {
    const Vec3d a = m.positions[f[0]].cast<double>(), b = m.positions[f[1]].cast<double>(),
                c = m.positions[f[2]].cast<double>();
    const Vec3d n = (b - a).cross(c - a).normalized();
    const Vec3d q = p - n * n.dot(p - a);
    const bool in = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                    (a - c).cross(q - c).dot(n) >= 0;
    const double d = in ? std::abs(n.dot(p - a)) : std::min({seg(a, b), seg(b, c), seg(c, a)});
    best = std::min(best, d);
  }
  return best;
}

// Inside a convex closed mesh <=> behind every face plane.
bool convex_inside(const TriMesh& m, const Vec3f& p) {
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    if (m.face_normal(f).dot(p - m.positions[m.faces[f][0]]) >= 0) return false;
  return true;
}

std::vector<Vec3f> random_points(std::size_t n, const Vec3f& lo, const Vec3f& hi,
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Vec3f> pts(n);
  for (auto& p : pts) p = lo + (hi - lo).cwiseProduct(Vec3f(u(rng), u(rng), u(rng)));
  return pts;
}

TEST(MeshDistanceTest, BoxMatchesBruteForceAndAnalytic) {
  const TriMesh box = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 2, 3));
  MeshDistance md(box, {.require_closed = true});
  EXPECT_TRUE(md.is_closed());
  for (const Vec3f& p : random_points(3000, Vec3f(-2, -2, -2), Vec3f(3, 4, 5), 3)) {
    const auto c = md.closest(p);
    const double bf = brute_force_distance(box, p);
    EXPECT_NEAR(c.distance, bf, 1e-5 * (1 + bf)) << p.transpose();
    EXPECT_NEAR((c.point - p).norm(), c.distance, 1e-5);
    EXPECT_LT(c.face, box.num_faces());
    // Analytic signed distance of a box.
    const Vec3f q = (p - Vec3f(0.5f, 1, 1.5f)).cwiseAbs() - Vec3f(0.5f, 1, 1.5f);
    const float sd = q.cwiseMax(0.f).norm() + std::min(q.maxCoeff(), 0.f);
    EXPECT_NEAR(md.signed_distance(p), sd, 1e-5) << p.transpose();
    EXPECT_EQ(md.inside(p), sd < 0);
  }
}

TEST(MeshDistanceTest, IcosphereMatchesBruteForce) {
  const TriMesh sphere = make_icosphere(2.f, 3);  // 1280 faces
  MeshDistance md(sphere, {.require_closed = true});
  EXPECT_EQ(md.num_faces(), 1280u);
  for (const Vec3f& p : random_points(1500, Vec3f(-4, -4, -4), Vec3f(4, 4, 4), 5)) {
    const auto c = md.closest(p);
    const double bf = brute_force_distance(sphere, p);
    ASSERT_NEAR(c.distance, bf, 1e-5 * (1 + bf)) << p.transpose();
    EXPECT_NEAR(c.normal.norm(), 1.f, 1e-5);
    const bool in = convex_inside(sphere, p);
    EXPECT_EQ(md.inside(p), in) << p.transpose() << " distance " << c.distance;
    EXPECT_EQ(md.signed_distance(p) < 0, in);
    EXPECT_NEAR(std::abs(md.signed_distance(p)), c.distance, 1e-6);
  }
}

TEST(MeshDistanceTest, PointsNearVerticesAndEdgesGetTheRightSign) {
  // Points just off vertices and edge midpoints exercise the vertex and edge
  // pseudo-normals (face normals alone give wrong signs there).
  const TriMesh sphere = make_icosphere(1.f, 1);
  MeshDistance md(sphere);
  for (std::size_t v = 0; v < sphere.num_vertices(); ++v) {
    const Vec3f p = sphere.positions[v];
    EXPECT_FALSE(md.inside(p * 1.01f));
    EXPECT_TRUE(md.inside(p * 0.99f));
    EXPECT_NEAR(md.closest(p).distance, 0.f, 1e-6);
  }
  for (const Face& f : sphere.faces) {
    const Vec3f e = 0.5f * (sphere.positions[f[0]] + sphere.positions[f[1]]);
    EXPECT_FALSE(md.inside(e * 1.01f));
    EXPECT_TRUE(md.inside(e * 0.99f));
  }
}

TEST(MeshDistanceTest, TorusIsNonConvexAndStillSignedCorrectly) {
  const float R = 2.f, r = 0.5f;
  const TriMesh torus = make_torus(R, r, 48, 24);
  MeshDistance md(torus, {.require_closed = true});
  int checked = 0;
  for (const Vec3f& p : random_points(3000, Vec3f(-3, -3, -1), Vec3f(3, 3, 1), 9)) {
    const float ring = std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r;  // analytic SDF
    if (std::abs(ring) < 0.03f) continue;  // tessellation error band
    ++checked;
    EXPECT_EQ(md.inside(p), ring < 0) << p.transpose();
    EXPECT_NEAR(md.signed_distance(p), ring, 0.03f);
  }
  EXPECT_GT(checked, 2500);
  EXPECT_FALSE(md.inside(Vec3f(0, 0, 0)));  // the hole
  EXPECT_TRUE(md.inside(Vec3f(R, 0, 0)));
}

TEST(MeshDistanceTest, ClosestWithinAgreesWithClosest) {
  MeshDistance md(make_icosphere(1.f, 2));
  for (const Vec3f& p : random_points(500, Vec3f(-2, -2, -2), Vec3f(2, 2, 2), 11)) {
    const auto c = md.closest(p);
    EXPECT_FALSE(md.closest_within(p, c.distance * 0.99f - 1e-4f).has_value());
    const auto w = md.closest_within(p, c.distance * 1.01f + 1e-4f);
    ASSERT_TRUE(w.has_value());
    EXPECT_NEAR(w->distance, c.distance, 1e-6);
  }
  EXPECT_FALSE(md.closest_within(Vec3f(0, 0, 0), -1.f).has_value());
}

TEST(MeshDistanceTest, ParallelQueriesMatchSerial) {
  MeshDistance md(make_torus(2.f, 0.7f, 32, 16));
  const auto pts = random_points(20000, Vec3f(-3, -3, -2), Vec3f(3, 3, 2), 13);
  std::vector<float> serial(pts.size()), parallel(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) serial[i] = md.signed_distance(pts[i]);
  parallel_for(0, pts.size(), [&](std::size_t i) { parallel[i] = md.signed_distance(pts[i]); });
  EXPECT_EQ(serial, parallel);
}

TEST(MeshDistanceTest, OpenOrMisorientedMeshesAreRejectedWhenClosedIsRequired) {
  TriMesh open = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  open.faces.pop_back();
  EXPECT_THROW(MeshDistance(open, {.require_closed = true}), InvalidData);
  MeshDistance lenient(open);
  EXPECT_FALSE(lenient.is_closed());
  EXPECT_NEAR(lenient.closest(Vec3f(0.5f, 0.5f, 2)).distance, 1.f, 1e-6);

  TriMesh flipped = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  std::swap(flipped.faces[3][0], flipped.faces[3][1]);
  EXPECT_THROW(MeshDistance(flipped, {.require_closed = true}), InvalidData);

  TriMesh doubled = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  doubled.faces.push_back(doubled.faces[0]);
  EXPECT_THROW(MeshDistance(doubled, {.require_closed = true}), InvalidData);
}

TEST(MeshDistanceTest, BadInputThrows) {
  EXPECT_THROW(MeshDistance(TriMesh{}), InvalidData);
  TriMesh bad = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  bad.faces[0][1] = 99;
  EXPECT_THROW(MeshDistance{bad}, InvalidData);
  TriMesh nan = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  nan.positions[0].x() = std::nanf("");
  EXPECT_THROW(MeshDistance{nan}, InvalidData);
  const TriMesh box = testing::make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  EXPECT_THROW(MeshDistance(box, {.max_leaf_size = 0}), InvalidArgument);
  EXPECT_THROW(MeshDistance(box, {.max_leaf_size = 65}), InvalidArgument);
}

TEST(MeshDistanceTest, DegenerateAndDuplicateTrianglesAreSafe) {
  TriMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(2, 0, 0), Vec3f(0, 1, 0)};
  m.faces = {{0, 1, 2}, {0, 0, 0}, {0, 1, 3}};  // collinear, a point, a real triangle
  for (int i = 0; i < 2000; ++i) m.faces.push_back({0, 1, 3});  // identical centroids
  MeshDistance md(m, {.max_leaf_size = 1});
  TriMesh real;
  real.positions = m.positions;
  real.faces = {{0, 1, 3}};
  for (const Vec3f& p : random_points(300, Vec3f(-1, -1, -1), Vec3f(3, 2, 1), 17)) {
    const auto c = md.closest(p);
    EXPECT_TRUE(std::isfinite(c.distance));
    EXPECT_TRUE(c.normal.allFinite());
    const double to_segment = (p - Vec3f(std::clamp(p.x(), 0.f, 2.f), 0, 0)).norm();
    EXPECT_NEAR(c.distance, std::min(brute_force_distance(real, p), to_segment), 1e-5);
  }
}

}  // namespace
}  // namespace hairfab
