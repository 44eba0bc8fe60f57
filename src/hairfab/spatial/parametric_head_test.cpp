#include "hairfab/spatial/parametric_head.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

const ParametricHead& default_head() {
  static const ParametricHead head;
  return head;
}

TEST(ParametricHead, MeshIsClosedOrientedManifoldWithPositiveVolume) {
  for (int res : {1, 3, 24}) {
    const TriMesh m = default_head().mesh(res);
    EXPECT_NO_THROW(m.validate());
    EXPECT_EQ(m.num_vertices(), 10u * res * res + 2);
    EXPECT_EQ(m.num_faces(), 20u * res * res);
    const MeshTopology topo(m);
    EXPECT_TRUE(topo.is_closed_2_manifold()) << "resolution " << res;
    EXPECT_EQ(topo.euler_characteristic(), 2);
    EXPECT_EQ(topo.num_isolated_vertices(), 0u);
    std::size_t components = 0;
    topo.face_components(&components);
    EXPECT_EQ(components, 1u);
    EXPECT_GT(m.signed_volume(), 0.0);
    EXPECT_EQ(m.unit, LengthUnit::kCentimeter);
  }
}

TEST(ParametricHead, MeshVerticesLieOnTheSurfaceAndFacesPointOutward) {
  const ParametricHead& head = default_head();
  const TriMesh m = head.mesh(32);
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    ASSERT_LT(std::abs(head.signed_distance(m.positions[v])), 1e-4f) << "vertex " << v;
    ASSERT_NEAR(m.normals[v].norm(), 1.f, 1e-4f);
  }
  // No folded triangle: every face normal agrees with the field's gradient.
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const Vec3f n = m.face_normal(f);
    ASSERT_GT(n.norm(), 0.f) << "degenerate face " << f;
    const Vec3f c =
        (m.positions[m.faces[f][0]] + m.positions[m.faces[f][1]] + m.positions[m.faces[f][2]]) /
        3.f;
    ASSERT_GT(n.normalized().dot(head.gradient(c)), 0.5f) << "face " << f;
  }
  // Volume approaches that of the analytic head from below as the mesh refines.
  const double v_coarse = head.mesh(8).signed_volume(), v_fine = m.signed_volume();
  EXPECT_LT(v_coarse, v_fine);
}

TEST(ParametricHead, DimensionsFollowTheConvention) {
  ParametricHeadOptions no_neck;
  no_neck.neck = false;
  const ParametricHead head(no_neck);
  const auto [lo, hi] = head.mesh(48).bounds();
  const Vec3f size = hi - lo;
  EXPECT_NEAR(size.y(), 21.f, 0.6f);                  // chin to crown
  EXPECT_GT(size.z(), size.x());                      // deeper than wide
  EXPECT_NEAR(0.5f * (lo.x() + hi.x()), 0.f, 1e-3f);  // left-right symmetric
  // The face (jaw) is in front: the lowest point of the head is at z > 0.
  const TriMesh m = head.mesh(48);
  std::size_t lowest = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    if (m.positions[v].y() < m.positions[lowest].y()) lowest = v;
  EXPECT_GT(m.positions[lowest].z(), 0.f);
  // With the neck the mesh reaches 16 cm below the centre.
  const auto [nlo, nhi] = default_head().mesh(24).bounds();
  EXPECT_NEAR(nlo.y(), -16.f, 0.3f);
  // Scale scales everything.
  ParametricHeadOptions big;
  big.scale = 2.f;
  const auto [blo, bhi] = ParametricHead(big).mesh(24).bounds();
  EXPECT_NEAR(bhi.y(), 2.f * nhi.y(), 1e-3f);
}

TEST(ParametricHead, SignedDistanceAndGradientAreConsistent) {
  const ParametricHead& head = default_head();
  EXPECT_LT(head.signed_distance(head.projection_centre()), -3.f);
  EXPECT_GT(head.signed_distance(Vec3f(0, 40, 0)), 25.f);
  EXPECT_GT(head.signed_distance(Vec3f(30, 0, 0)), 15.f);
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vec3f p(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-20, 20));
    const Vec3f g = head.gradient(p);
    ASSERT_NEAR(g.norm(), 1.f, 1e-4f);
    Vec3f g2;
    const float d = head.signed_distance(p, g2);
    ASSERT_EQ(d, head.signed_distance(p));
    ASSERT_TRUE(g2.isApprox(g));
    // The analytic gradient matches central differences of the distance.
    const double h = 1e-3;
    Eigen::Vector3d fd;
    for (int k = 0; k < 3; ++k) {
      Vec3f a = p, b = p;
      a[k] += float(h);
      b[k] -= float(h);
      fd[k] = (double(head.signed_distance(a)) - head.signed_distance(b)) / (2 * h);
    }
    ASSERT_GT(fd.normalized().dot(g.cast<double>()), 0.999) << p.transpose();
    // A small step along the gradient increases the distance.
    ASSERT_GT(head.signed_distance(p + 0.05f * g), d);
  }
  // On the surface the gradient points away from the projection centre.
  const TriMesh m = head.mesh(12);
  for (const Vec3f& p : m.positions)
    ASSERT_GT(head.gradient(p).dot(p - head.projection_centre()), 0.f);
}

TEST(ParametricHead, SignAgreesWithTheMeshDistance) {
  const ParametricHead& head = default_head();
  const MeshDistance md(head.mesh(48));
  Rng rng(5);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3f p(rng.uniform(-15, 15), rng.uniform(-20, 15), rng.uniform(-15, 15));
    const float d = head.signed_distance(p);
    if (std::abs(d) < 0.2f) continue;  // chords cut corners near the surface
    ASSERT_EQ(d < 0, md.signed_distance(p) < 0) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

TEST(ParametricHead, ScalpRegionFollowsTheHairline) {
  const ParametricHead& head = default_head();
  const auto surface = [&](float x, float y, float z) {
    return head.project_to_surface(head.projection_centre() + Vec3f(x, y, z));
  };
  EXPECT_TRUE(head.in_scalp(surface(0, 1, 0)));          // crown
  EXPECT_TRUE(head.in_scalp(surface(0, 0.2f, -1)));      // back of the head
  EXPECT_TRUE(head.in_scalp(surface(0, -0.2f, -1)));     // towards the nape
  EXPECT_FALSE(head.in_scalp(surface(0, 0, 1)));         // face
  EXPECT_FALSE(head.in_scalp(surface(0, -1, 0.3f)));     // chin / neck
  EXPECT_FALSE(head.in_scalp(surface(0, -1, -0.1f)));    // neck
  EXPECT_TRUE(head.in_scalp(surface(1, 0.5f, 0)));       // above the ears
  EXPECT_FALSE(head.in_scalp(surface(1, -0.4f, 0.2f)));  // below the ears
  // A scalp area of a few hundred cm^2 (adult scalps are ~600-700 cm^2).
  EXPECT_GT(head.scalp_area(), 400.0);
  EXPECT_LT(head.scalp_area(), 900.0);
}

TEST(ParametricHead, ScalpSamplesAreOnTheScalpAndDeterministic) {
  const ParametricHead& head = default_head();
  const auto a = head.sample_scalp(3000, 11);
  const auto b = head.sample_scalp(3000, 11);
  const auto c = head.sample_scalp(3000, 12);
  ASSERT_EQ(a.size(), 3000u);
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].position, b[i].position);
    differ += a[i].position != c[i].position;
    ASSERT_GE(head.signed_distance(a[i].position), 0.f);
    ASSERT_LT(head.signed_distance(a[i].position), 1e-2f);
    ASSERT_TRUE(head.in_scalp(a[i].position)) << "sample " << i;
    ASSERT_NEAR(a[i].normal.norm(), 1.f, 1e-4f);
    ASSERT_TRUE(a[i].normal.isApprox(head.gradient(a[i].position)));
    ASSERT_GE(a[i].uv.minCoeff(), 0.f);
    ASSERT_LE(a[i].uv.maxCoeff(), 1.f);
  }
  EXPECT_GT(differ, 2900);
  EXPECT_TRUE(head.sample_scalp(0, 1).empty());
}

TEST(ParametricHead, ScalpSamplesAreUniformByArea) {
  const ParametricHead& head = default_head();
  // Area of the scalp per octant (sign of x, of z, above/below y = 3), from
  // a fine mesh, against the share of samples.
  const TriMesh m = head.mesh(96);
  auto octant = [](const Vec3f& p) {
    return (p.x() > 0 ? 1 : 0) + (p.z() > 0 ? 2 : 0) + (p.y() > 3 ? 4 : 0);
  };
  double area[8] = {}, total = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    const Vec3f c =
        (m.positions[m.faces[f][0]] + m.positions[m.faces[f][1]] + m.positions[m.faces[f][2]]) /
        3.f;
    if (!head.in_scalp(c)) continue;
    const double a = 0.5 * m.face_normal(f).norm();
    area[octant(c)] += a;
    total += a;
  }
  EXPECT_NEAR(total, head.scalp_area(), 0.02 * total);
  const std::size_t n = 20000;
  const auto samples = head.sample_scalp(n, 99);
  double count[8] = {};
  for (const auto& s : samples) count[octant(s.position)] += 1;
  for (int o = 0; o < 8; ++o) EXPECT_NEAR(count[o] / n, area[o] / total, 0.01) << "octant " << o;
}

TEST(ParametricHead, StratifiedSamplesAreEvenlySpread) {
  // Stratification leaves fewer near-coincident roots than independent
  // area-uniform sampling would.
  const ParametricHead& head = default_head();
  const std::size_t n = 2000;
  const auto samples = head.sample_scalp(n, 4);
  const double spacing = std::sqrt(head.scalp_area() / n);
  int close = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      close += (samples[i].position - samples[j].position).norm() < 0.2 * spacing;
  // Poisson sampling expects about n * pi * (0.2 spacing)^2 / spacing^2 / 2 = 126 pairs.
  EXPECT_LT(close, 80);
}

TEST(ParametricHead, RejectsBadOptions) {
  auto expect_bad = [](ParametricHeadOptions o, const std::string& field) {
    try {
      ParametricHead head(o);
      ADD_FAILURE() << field << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "parametric_head." + field) << e.what();
    }
  };
  ParametricHeadOptions o;
  o.scale = 0;
  expect_bad(o, "scale");
  o = {};
  o.scale = std::nanf("");
  expect_bad(o, "scale");
  o = {};
  o.hairline_front_deg = 90;
  expect_bad(o, "hairline_front_deg");
  o = {};
  o.hairline_back_deg = -100;
  expect_bad(o, "hairline_back_deg");
  o = {};
  o.sampling_resolution = 3;
  expect_bad(o, "sampling_resolution");
  o = {};
  o.mesh_resolution = 3;
  expect_bad(o, "mesh_resolution");
  EXPECT_THROW(default_head().mesh(0), InvalidArgument);
  EXPECT_THROW(default_head().mesh(513), InvalidArgument);
}

// mesh() without a resolution is the head mesh `hairfab generate --head-out`
// writes: 20 r^2 faces at the declared default (48).
TEST(ParametricHead, MeshResolutionComesFromTheOptions) {
  EXPECT_EQ(default_head().mesh().num_faces(), 20u * 48 * 48);
  ParametricHeadOptions o;
  o.mesh_resolution = 8;
  EXPECT_EQ(ParametricHead(o).mesh().num_faces(), 20u * 8 * 8);
}

TEST(ParametricHead, HighHairlineLeavesASmallCrown) {
  ParametricHeadOptions o;
  o.hairline_front_deg = o.hairline_side_deg = o.hairline_back_deg = 85;
  const ParametricHead head(o);
  EXPECT_LT(head.scalp_area(), 10.0);
  for (const auto& s : head.sample_scalp(200, 3)) ASSERT_TRUE(head.in_scalp(s.position));
}

TEST(ScalpUv, IsContinuousAndInTheUnitSquare) {
  EXPECT_TRUE(scalp_uv(Vec3f(0, 1, 0)).isApprox(Vec2f(0.5f, 0.5f)));
  const Vec2f front = scalp_uv(Vec3f(0, 0, 1));
  EXPECT_NEAR(front.y(), 0.75f, 1e-6f);
  EXPECT_NEAR(front.x(), 0.5f, 1e-6f);
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    Vec3f d(rng.normal(), rng.normal(), rng.normal());
    d.normalize();
    const Vec2f uv = scalp_uv(d);
    ASSERT_GE(uv.minCoeff(), 0.f);
    ASSERT_LE(uv.maxCoeff(), 1.f);
    Vec3f e = (d + 1e-3f * Vec3f(rng.normal(), rng.normal(), rng.normal())).normalized();
    if (d.y() > -0.9f) {
      ASSERT_LT((scalp_uv(e) - uv).norm(), 0.01f);
    }
  }
}

TEST(TriangleAreaSampler, SkipsDegenerateFacesAndStaysInside) {
  std::vector<Vec3f> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  std::vector<Face> faces = {{0, 1, 2}, {0, 1, 3}};  // the second has zero area
  std::vector<std::uint32_t> sel = {0, 1};
  TriangleAreaSampler s(pos, faces, sel);
  EXPECT_NEAR(s.total_area(), 0.5, 1e-9);
  Rng rng(2);
  for (std::size_t i = 0; i < 100; ++i) {
    const auto x = s.stratified(i, 100, rng);
    EXPECT_EQ(x.face, 0u);
    EXPECT_GE(x.barycentric.minCoeff(), 0.f);
    EXPECT_NEAR(x.barycentric.sum(), 1.f, 1e-5f);
    EXPECT_LE(x.point.x() + x.point.y(), 1.f + 1e-6f);
  }
  EXPECT_TRUE(TriangleAreaSampler(pos, faces, std::vector<std::uint32_t>{1}).empty());
}

}  // namespace
}  // namespace hairfab
