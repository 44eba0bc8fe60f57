#include "hairfab/printable/contour_points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

TEST(ContourPointsTest, GeneratedHairstyleContourFacesOutward) {
  HairstyleOptions o;
  o.style = HairStyle::kStraight;
  o.count = 800;
  o.points_per_strand = 32;
  o.num_clumps = 80;
  const Strands s = generate_hairstyle(o, head());
  ContourOptions co;
  co.target_points = 20000;
  const ContourResult r = extract_contour_points(s, co);
  for (std::size_t b : r.boundary_points) EXPECT_GT(b, 0u);
  ASSERT_GT(r.contour.size(), 100u);
  ASSERT_EQ(r.contour.normals.size(), r.contour.size());
  // A subset of every B_i, and a small part of the candidates.
  for (std::size_t b : r.boundary_points) EXPECT_LE(r.contour.size(), b);
  EXPECT_LT(r.contour.size(), r.candidate_points / 2);
  // Normals point out of the hair: a little way along the normal there are
  // fewer strand points than the same distance against it.
  const float step = 1.f, radius = 0.8f;  // cm, ~the spacing of the points
  auto count_near = [&](const Vec3f& q) {
    std::size_t n = 0;
    for (const Vec3f& p : s.points) n += (p - q).squaredNorm() < radius * radius;
    return n;
  };
  std::size_t emptier_outside = 0, away_from_head = 0;
  const Vec3f c = head().projection_centre();
  for (std::size_t i = 0; i < r.contour.size(); ++i) {
    const Vec3f& p = r.contour.points[i];
    const Vec3f& n = r.contour.normals[i];
    EXPECT_NEAR(n.norm(), 1.f, 1e-4f);
    if (count_near(p + step * n) < count_near(p - step * n)) ++emptier_outside;
    if (n.dot(p - c) > 0) ++away_from_head;
  }
  EXPECT_GT(emptier_outside, 0.85 * r.contour.size()) << emptier_outside << " of " << r.contour.size();
  // The hair's outside dominates; its inside (against the head, inner
  // sides of hanging locks) is contour too.
  EXPECT_GT(away_from_head, 0.55 * r.contour.size()) << away_from_head << " of " << r.contour.size();
}

// A helmet of strands: meridian arcs from near the pole down to the
// equator on `layers` concentric spheres of radii 1, 1.1, ... The contour is
// the helmet's outside (outer layer, normals outward), its inside (inner
// layer, normals inward) and the rims; the layers in between are interior.
Strands helmet(int layers, int per_layer) {
  Strands s;
  s.unit = LengthUnit::kCentimeter;
  const float golden = float(M_PI) * (3.f - std::sqrt(5.f));
  for (int l = 0; l < layers; ++l) {
    const float r = 1.f + 0.1f * float(l);
    for (int i = 0; i < per_layer; ++i) {
      const float phi = golden * float(i) + 0.37f * float(l);
      const float theta0 = 0.15f + 0.25f * float(i % 7) / 7.f;  // start near the pole
      std::vector<Vec3f> pts;
      for (int k = 0; k <= 20; ++k) {
        const float theta = theta0 + (0.5f * float(M_PI) - theta0) * float(k) / 20.f;
        pts.push_back(r * Vec3f(std::sin(theta) * std::cos(phi), std::cos(theta),
                                std::sin(theta) * std::sin(phi)));
      }
      s.add_strand(pts);
    }
  }
  return s;
}

TEST(ContourPointsTest, InteriorLayersOfAThickShellAreRemoved) {
  const int layers = 5;
  const Strands s = helmet(layers, 200);
  ContourOptions o;
  o.point_spacing = 0.08;
  const ContourResult r = extract_contour_points(s, o);
  ASSERT_GT(r.contour.size(), 100u);
  std::vector<std::size_t> per_layer(layers, 0);
  std::size_t outer_outward = 0, inner_inward = 0;
  for (std::size_t i = 0; i < r.contour.size(); ++i) {
    const Vec3f& p = r.contour.points[i];
    const int l = std::clamp(int(std::lround((p.norm() - 1.f) / 0.1f)), 0, layers - 1);
    ++per_layer[l];
    const float radial = r.contour.normals[i].dot(p.normalized());
    if (l == layers - 1 && radial > 0) ++outer_outward;
    if (l == 0 && radial < 0) ++inner_inward;
  }
  std::size_t middle = 0;
  for (int l = 1; l + 1 < layers; ++l) middle += per_layer[l];
  // Interior layers contribute only near the rims (the helmet's bottom edge
  // and its top opening).
  EXPECT_LT(middle, 0.2 * r.contour.size());
  EXPECT_GT(per_layer[layers - 1], 0.3 * r.contour.size());
  EXPECT_GT(outer_outward, 0.9 * per_layer[layers - 1]);
  EXPECT_GT(inner_inward, 0.8 * per_layer[0]);
}

TEST(ContourPointsTest, RejectsBadInput) {
  ContourOptions o;
  o.clusters_xz = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.alpha_scale = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.min_normal_agreement = 1.5;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.point_spacing = -1;
  EXPECT_THROW(o.validate(), InvalidArgument);

  EXPECT_THROW(extract_contour_points(Strands{}), InvalidData);
  Strands nan = helmet(1, 10);
  nan.points[7].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(extract_contour_points(nan), InvalidData);
  // One straight strand: collinear points, no alpha shape.
  Strands one;
  const std::vector<Vec3f> line = {Vec3f(0, 0, 0), Vec3f(0, -1, 0), Vec3f(0, -2, 0)};
  one.add_strand(line);
  EXPECT_THROW(extract_contour_points(one), InvalidData);
  Strands point;
  const std::vector<Vec3f> single = {Vec3f(1, 1, 1), Vec3f(1, 1, 1)};
  point.add_strand(single);
  EXPECT_THROW(extract_contour_points(point), InvalidData);
}

}  // namespace
}  // namespace hairfab
