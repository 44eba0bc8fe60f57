#include "hairfab/spatial/mesh_head.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

const ParametricHead& parametric() {
  static const ParametricHead h;
  return h;
}

Vec3f centroid(const TriMesh& m, std::size_t f) {
  return (m.positions[m.faces[f][0]] + m.positions[m.faces[f][1]] + m.positions[m.faces[f][2]]) /
         3.f;
}

TEST(MeshHead, ScalpHeuristicFollowsTheBoundingBox) {
  const MeshHead head(parametric().mesh(24));
  const TriMesh& m = head.mesh();
  const auto [lo, hi] = m.bounds();
  const MeshHeadOptions o;
  double area = 0;
  std::size_t scalp = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f) {
    if (!head.scalp_faces()[f]) continue;
    ++scalp;
    area += 0.5 * m.face_normal(f).norm();
    const Vec3f c = centroid(m, f);
    EXPECT_GE(c.y(), lo.y() + o.scalp_min_height * (hi.y() - lo.y()) - 1e-4f);
    const bool face_region =
        c.z() > 0.5f * (lo.z() + hi.z()) + o.face_front * 0.5f * (hi.z() - lo.z()) &&
        c.y() < lo.y() + o.forehead_height * (hi.y() - lo.y());
    EXPECT_FALSE(face_region) << "face " << f;
  }
  EXPECT_GT(scalp, 0u);
  EXPECT_NEAR(area, head.scalp_area(), 1e-3 * area);
  // The crown is scalp; the face (front, mid-height) and the neck are not.
  EXPECT_TRUE(head.in_scalp(Vec3f(0, hi.y(), -0.8f)));
  EXPECT_FALSE(head.in_scalp(Vec3f(0, 0, hi.z())));
  EXPECT_FALSE(head.in_scalp(Vec3f(0, lo.y(), -1.6f)));
}

TEST(MeshHead, DistancesAndGradientsComeFromTheMesh) {
  const TriMesh mesh = parametric().mesh(24);
  const MeshHead head(mesh);
  const MeshDistance reference(mesh);
  EXPECT_TRUE(head.is_exact_distance());
  Rng rng(8);
  for (int i = 0; i < 300; ++i) {
    const Vec3f p(rng.uniform(-15, 15), rng.uniform(-20, 15), rng.uniform(-15, 15));
    Vec3f g;
    const float d = head.signed_distance(p, g);
    ASSERT_EQ(d, reference.signed_distance(p));
    ASSERT_EQ(d, head.signed_distance(p));
    ASSERT_NEAR(g.norm(), 1.f, 1e-4f);
    ASSERT_TRUE(g.isApprox(head.gradient(p)));
    // The gradient points from the closest surface point to p (outside).
    if (std::abs(d) > 0.1f) {
      ASSERT_NEAR(head.signed_distance(p + 0.05f * g), d + 0.05f, 2e-3f) << p.transpose();
    }
  }
}

TEST(MeshHead, RootsAreOnScalpFacesUniformAndDeterministic) {
  const MeshHead head(parametric().mesh(32));
  const std::size_t n = 3000;
  const auto a = head.sample_scalp(n, 5);
  const auto b = head.sample_scalp(n, 5);
  ASSERT_EQ(a.size(), n);
  double left = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(a[i].position, b[i].position);
    const float d = head.signed_distance(a[i].position);
    ASSERT_GE(d, 0.f);
    ASSERT_LT(d, 1e-2f);
    ASSERT_TRUE(head.in_scalp(a[i].position)) << "sample " << i;
    ASSERT_NEAR(a[i].normal.norm(), 1.f, 1e-4f);
    ASSERT_GT(a[i].normal.dot(head.gradient(a[i].position)), 0.8f);
    ASSERT_GE(a[i].uv.minCoeff(), 0.f);
    ASSERT_LE(a[i].uv.maxCoeff(), 1.f);
    left += a[i].position.x() > 0;
  }
  // Left and right halves of the symmetric scalp get equal shares.
  EXPECT_NEAR(left / n, 0.5, 0.02);
}

TEST(MeshHead, ConvertsUnitsToCentimetres) {
  TriMesh mm = parametric().mesh(16);
  for (Vec3f& p : mm.positions) p *= 10.f;
  mm.unit = LengthUnit::kMillimeter;
  const MeshHead head(mm);
  EXPECT_EQ(head.mesh().unit, LengthUnit::kCentimeter);
  for (const auto& s : head.sample_scalp(200, 1))
    ASSERT_LT(std::abs(parametric().signed_distance(s.position)), 0.5f);  // on the cm head
}

TEST(MeshHead, RejectsBadInput) {
  MeshHeadOptions none;
  none.scalp_min_height = 1.f;  // nothing is that high: no scalp
  EXPECT_THROW(MeshHead(parametric().mesh(8), none), InvalidArgument);
  EXPECT_THROW(MeshHead(TriMesh{}), InvalidData);
  MeshHeadOptions bad;
  bad.scalp_min_height = 2.f;
  try {
    MeshHead head(parametric().mesh(4), bad);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "mesh_head.scalp_min_height");
    EXPECT_STREQ(e.what(), "mesh_head.scalp_min_height must be in [0, 1], got 2");
  }
  bad = {};
  bad.min_normal_y = std::nanf("");
  EXPECT_THROW(MeshHead(parametric().mesh(4), bad), InvalidArgument);
  TriMesh nan = parametric().mesh(4);
  nan.positions[3].x() = std::nanf("");
  EXPECT_THROW(MeshHead{nan}, InvalidData);
}

}  // namespace
}  // namespace hairfab
