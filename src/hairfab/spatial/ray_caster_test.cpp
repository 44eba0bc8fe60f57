#include "hairfab/spatial/ray_caster.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using testing::make_box_mesh;
using Vec3d = Eigen::Vector3d;

// Latitude-longitude sphere of radius r about c (closed, outward faces).
TriMesh make_uv_sphere(float r, const Vec3f& c, int rings = 16, int sectors = 32) {
  TriMesh m;
  m.positions.push_back(c + Vec3f(0, r, 0));  // north pole
  for (int i = 1; i < rings; ++i) {
    const float th = float(M_PI) * float(i) / float(rings);
    for (int j = 0; j < sectors; ++j) {
      const float ph = 2.f * float(M_PI) * float(j) / float(sectors);
      m.positions.push_back(c + r * Vec3f(std::sin(th) * std::cos(ph), std::cos(th),
                                          std::sin(th) * std::sin(ph)));
    }
  }
  m.positions.push_back(c + Vec3f(0, -r, 0));  // south pole
  const auto ring = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * sectors + (j % sectors));
  };
  const auto south = static_cast<std::uint32_t>(m.positions.size() - 1);
  for (int j = 0; j < sectors; ++j) {
    m.faces.push_back({0, ring(1, j + 1), ring(1, j)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.faces.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j)});
      m.faces.push_back({ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)});
    }
    m.faces.push_back({south, ring(rings - 1, j), ring(rings - 1, j + 1)});
  }
  return m;
}

// Reference: closest hit by testing every triangle (Moeller-Trumbore in
// double). `ambiguous` is set when some triangle is hit or missed within
// `margin` of its boundary (or the ray grazes its plane), where float and
// double may legitimately disagree.
struct BruteHit {
  double t = std::numeric_limits<double>::infinity();
  std::uint32_t face = RayCaster::kNoFace;
  bool ambiguous = false;
};

BruteHit brute_force(const TriMesh& m, const Vec3f& o, const Vec3f& d, double t_min = 0.0,
                     double t_max = std::numeric_limits<double>::infinity(),
                     std::uint32_t ignore = RayCaster::kNoFace) {
  const double margin = 1e-5;
  BruteHit best;
  const Vec3d od = o.cast<double>(), dd = d.cast<double>();
  for (std::uint32_t f = 0; f < m.faces.size(); ++f) {
    if (f == ignore) continue;
    const Vec3d p0 = m.positions[m.faces[f][0]].cast<double>();
    const Vec3d e1 = m.positions[m.faces[f][1]].cast<double>() - p0;
    const Vec3d e2 = m.positions[m.faces[f][2]].cast<double>() - p0;
    const Vec3d pv = dd.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-12 * e1.norm() * e2.norm() * dd.norm()) continue;
    const Vec3d tv = od - p0;
    const double u = tv.dot(pv) / det;
    const Vec3d qv = tv.cross(e1);
    const double v = dd.dot(qv) / det;
    const double t = e2.dot(qv) / det;
    const double w = 1.0 - u - v;
    const bool inside = u >= 0 && v >= 0 && w >= 0;
    const bool near_edge = std::abs(u) < margin || std::abs(v) < margin || std::abs(w) < margin;
    const bool in_range = t > t_min && t < t_max;
    if (near_edge && (std::abs(t - t_min) < 1e-4 || t > t_min)) best.ambiguous = true;
    if (inside && in_range && (std::abs(t - t_min) < 1e-4 || std::abs(t - t_max) < 1e-4))
      best.ambiguous = true;
    if (inside && in_range && t < best.t) {
      best.t = t;
      best.face = f;
    }
  }
  return best;
}

Vec3f random_unit(std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.f, 1.f);
  Vec3f v;
  do v = Vec3f(n(rng), n(rng), n(rng));
  while (v.norm() < 1e-3f);
  return v.normalized();
}

// Random rays (origins in and around the mesh, isotropic directions)
// against the brute force: same hit/miss, distance, face and barycentrics;
// occluded agrees with intersect.
void expect_matches_brute_force(const TriMesh& m, int num_rays, std::uint64_t seed) {
  const RayCaster rc(m);
  ASSERT_EQ(rc.num_faces(), m.num_faces());
  std::mt19937_64 rng(seed);
  const auto [lo, hi] = m.bounds();
  const Vec3f c = 0.5f * (lo + hi), ext = hi - lo;
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  int compared = 0, hits = 0;
  for (int k = 0; k < num_rays; ++k) {
    const Vec3f o = c + Vec3f(u(rng) * ext.x(), u(rng) * ext.y(), u(rng) * ext.z());
    // Every other ray aims at a point inside the bounds (mostly hits).
    const Vec3f target = c + 0.5f * Vec3f(u(rng) * ext.x(), u(rng) * ext.y(), u(rng) * ext.z());
    const Vec3f d = k % 2 == 0 ? random_unit(rng) : Vec3f((target - o).normalized());
    if (!d.allFinite()) continue;
    const BruteHit ref = brute_force(m, o, d);
    if (ref.ambiguous) continue;
    ++compared;
    const std::optional<RayCaster::Hit> hit = rc.intersect(o, d);
    ASSERT_EQ(hit.has_value(), ref.face != RayCaster::kNoFace) << "ray " << k;
    EXPECT_EQ(rc.occluded(o, d), hit.has_value()) << "ray " << k;
    if (!hit) continue;
    ++hits;
    EXPECT_EQ(hit->face, ref.face) << "ray " << k;
    EXPECT_NEAR(hit->distance, ref.t, 1e-4 * (1.0 + ref.t)) << "ray " << k;
    const Face& f = m.faces[hit->face];
    const Vec3f p = (1.f - hit->u - hit->v) * m.positions[f[0]] + hit->u * m.positions[f[1]] +
                    hit->v * m.positions[f[2]];
    EXPECT_LT((p - (o + hit->distance * d)).norm(), 1e-4f * (1.f + ext.norm())) << "ray " << k;
    EXPECT_NEAR(hit->geometric_normal.norm(), 1.f, 1e-5f);
    EXPECT_GT(hit->geometric_normal.dot(m.face_normal(hit->face)), 0.f);
  }
  // The ambiguous rays are rare; most rays are compared and a fair share hit.
  EXPECT_GT(compared, (num_rays - 10) * 9 / 10);
  EXPECT_GT(hits, compared / 4);
}

TEST(RayCaster, BoxMatchesBruteForce) {
  expect_matches_brute_force(make_box_mesh(Vec3f(-1, -2, -0.5f), Vec3f(2, 1, 0.5f)), 3000, 1);
}

TEST(RayCaster, SphereMatchesBruteForce) {
  expect_matches_brute_force(make_uv_sphere(1.5f, Vec3f(0.3f, -0.2f, 1.f)), 2000, 2);
}

TEST(RayCaster, TwoShellsMatchBruteForce) {
  TriMesh m = make_uv_sphere(1.f, Vec3f(0, 0, 0), 8, 16);
  m.append(make_box_mesh(Vec3f(0.5f, -0.5f, -0.5f), Vec3f(2, 0.5f, 0.5f)));  // overlapping
  expect_matches_brute_force(m, 2000, 3);
}

TEST(RayCaster, SegmentLimitsAndUnnormalisedDirection) {
  // Unit box [0,1]^3, ray along +x through its middle from x = -1.
  const TriMesh box = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  const RayCaster rc(box);
  const Vec3f o(-1, 0.3f, 0.6f), d(1, 0, 0);
  auto h = rc.intersect(o, d);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 1.f, 1e-6f);  // enters the x = 0 face
  EXPECT_LT(h->geometric_normal.x(), -0.99f);
  // Past the entry: the exit through x = 1.
  h = rc.intersect(o, d, 1.5f);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 2.f, 1e-6f);
  EXPECT_GT(h->geometric_normal.x(), 0.99f);
  // Segment ending before the box; beyond it.
  EXPECT_FALSE(rc.intersect(o, d, 0.f, 0.9f));
  EXPECT_FALSE(rc.occluded(o, d, 0.f, 0.9f));
  EXPECT_TRUE(rc.occluded(o, d, 0.f, 1.1f));
  EXPECT_FALSE(rc.intersect(o, d, 2.1f));
  EXPECT_FALSE(rc.intersect(o, d, 1.5f, 1.f));  // empty segment
  // Distances are in units of |direction|.
  h = rc.intersect(o, 4.f * d);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 0.25f, 1e-6f);
  // Pointing away: nothing.
  EXPECT_FALSE(rc.intersect(o, -d));
  EXPECT_FALSE(rc.occluded(o, -d));
}

TEST(RayCaster, IgnoreFaceFindsTheOppositeWall) {
  // From each face's centroid along the inward normal, skipping that face:
  // the opposite wall of the slab, at its thickness along that axis.
  const Vec3f lo(0, 0, 0), hi(0.2f, 3, 5);
  const TriMesh box = make_box_mesh(lo, hi);
  const RayCaster rc(box);
  for (std::uint32_t f = 0; f < box.num_faces(); ++f) {
    const Face& face = box.faces[f];
    const Vec3f c = (box.positions[face[0]] + box.positions[face[1]] + box.positions[face[2]]) / 3;
    const Vec3f n = box.face_normal(f).normalized();
    const auto h = rc.intersect(c, -n, 0.f, std::numeric_limits<float>::infinity(), f);
    ASSERT_TRUE(h) << "face " << f;
    EXPECT_NE(h->face, f);
    int axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(h->distance, (hi - lo)[axis], 1e-5f) << "face " << f;
    EXPECT_LT(h->geometric_normal.dot(n), -0.99f) << "the opposite wall faces the other way";
    const BruteHit ref = brute_force(box, c, -n, 0.0, std::numeric_limits<double>::infinity(), f);
    EXPECT_NEAR(h->distance, ref.t, 1e-5);
  }
  // The ignored face is skipped even when the ray starts in front of it.
  const Vec3f o(-1, 1, 1), d(1, 0, 0);
  const auto first = rc.intersect(o, d);
  ASSERT_TRUE(first);
  const auto past = rc.intersect(o, d, 0.f, std::numeric_limits<float>::infinity(), first->face);
  ASSERT_TRUE(past);
  EXPECT_GT(past->distance, first->distance);
}

TEST(RayCaster, ConcurrentQueriesAgree) {
  const TriMesh m = make_uv_sphere(1.f, Vec3f(0, 0, 0));
  const RayCaster rc(m);
  std::mt19937_64 rng(5);
  std::vector<Vec3f> dirs(4000);
  for (Vec3f& d : dirs) d = random_unit(rng);
  std::vector<float> serial(dirs.size()), parallel(dirs.size());
  const Vec3f o(0.1f, 0.2f, -0.3f);  // inside: every ray hits
  for (std::size_t i = 0; i < dirs.size(); ++i) serial[i] = rc.intersect(o, dirs[i])->distance;
  parallel_for(0, dirs.size(), [&](std::size_t i) {
    const auto h = rc.intersect(o, dirs[i]);
    parallel[i] = h ? h->distance : -1.f;
  }, 16);
  EXPECT_EQ(serial, parallel);
}

TEST(RayCaster, MoveKeepsTheScene) {
  RayCaster a(make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)));
  RayCaster b(std::move(a));
  EXPECT_TRUE(b.occluded(Vec3f(-1, 0.5f, 0.5f), Vec3f(1, 0, 0)));
  RayCaster c(make_uv_sphere(1.f, Vec3f(5, 0, 0), 4, 8));
  c = std::move(b);
  EXPECT_EQ(c.num_faces(), 12u);
}

TEST(RayCaster, BadMeshesAreInvalidData) {
  EXPECT_THROW(RayCaster(TriMesh{}), InvalidData);
  TriMesh no_faces = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  no_faces.faces.clear();
  EXPECT_THROW(RayCaster{no_faces}, InvalidData);
  TriMesh nan = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  nan.positions[3].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(RayCaster{nan}, InvalidData);
  TriMesh inf = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  inf.positions[0].x() = std::numeric_limits<float>::infinity();
  EXPECT_THROW(RayCaster{inf}, InvalidData);
  TriMesh bad_index = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  bad_index.faces.push_back({0, 1, 8});
  EXPECT_THROW(RayCaster{bad_index}, InvalidData);
}

TEST(RayCaster, DegenerateFacesAreNeverHit) {
  TriMesh m = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  m.positions.emplace_back(0.5f, 0.5f, -1.f);
  m.positions.emplace_back(0.5f, 0.5f, -2.f);
  m.faces.push_back({8, 9, 8});  // zero area, on the ray below
  const RayCaster rc(m);
  const auto h = rc.intersect(Vec3f(0.5f, 0.5f, -3.f), Vec3f(0, 0, 1));
  ASSERT_TRUE(h);
  EXPECT_LT(h->face, 12u);
  EXPECT_NEAR(h->distance, 3.f, 1e-6f);
}

TEST(RayCaster, BadRaysAreInvalidArgument) {
  const RayCaster rc(make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Vec3f o(-1, 0.5f, 0.5f), d(1, 0, 0);
  EXPECT_THROW(rc.intersect(o, Vec3f::Zero()), InvalidArgument);
  EXPECT_THROW(rc.intersect(o, Vec3f(nan, 0, 0)), InvalidArgument);
  EXPECT_THROW(rc.intersect(Vec3f(nan, 0, 0), d), InvalidArgument);
  EXPECT_THROW(rc.intersect(o, d, -1.f), InvalidArgument);
  EXPECT_THROW(rc.intersect(o, d, nan), InvalidArgument);
  EXPECT_THROW(rc.intersect(o, d, 0.f, nan), InvalidArgument);
  EXPECT_THROW(rc.occluded(o, Vec3f::Zero()), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
