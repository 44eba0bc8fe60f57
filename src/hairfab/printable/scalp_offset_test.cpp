#include "hairfab/printable/scalp_offset.h"

#include <gtest/gtest.h>

#include <vector>

#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// Strands hanging down from roots on a line along z at y = 1, z in
// [-5, 5]: the scalp's longitudinal length is 10, so beta = 1 at the
// default beta_fraction of 1/10.
Strands line_of_roots() {
  Strands s;
  for (int i = 0; i <= 10; ++i) {
    const Vec3f root(0.f, 1.f, float(i) - 5.f);
    const std::vector<Vec3f> pts = {root, root - Vec3f(0, 1, 0)};
    s.add_strand(pts);
  }
  return s;
}

TEST(ScalpOffsetTest, LongitudinalLengthIsTheRootsExtentAlongZ) {
  EXPECT_FLOAT_EQ(scalp_longitudinal_length(line_of_roots()), 10.f);
  EXPECT_EQ(scalp_longitudinal_length(Strands{}), 0.0);
}

TEST(ScalpOffsetTest, NormalisedDisplacementFollowsEquation2WithRootsAsScalp) {
  const Strands s = line_of_roots();
  OrientedPoints p;
  // On the scalp (at a root), halfway, and farthest (distance 4 from the
  // nearest root).
  p.points = {Vec3f(0, 1, 0), Vec3f(2, 1, 0), Vec3f(0, 5, 0)};
  p.normals = {Vec3f(0, 1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1)};
  ScalpOffsetOptions normalised;
  normalised.distance = ScalpDistance::kNormalised;
  compensate_scalp_offset(p, s, nullptr, normalised);
  const float beta = 1.f;
  EXPECT_NEAR((p.points[0] - Vec3f(0, 1 + beta, 0)).norm(), 0.f, 1e-5f);       // (1 - 0)^2
  EXPECT_NEAR((p.points[1] - Vec3f(2 + beta / 4, 1, 0)).norm(), 0.f, 1e-5f);   // (1 - 1/2)^2
  EXPECT_NEAR((p.points[2] - Vec3f(0, 5, 0)).norm(), 0.f, 1e-6f);              // (1 - 1)^2

  // beta scales with beta_fraction; disabled or zero leaves the points.
  OrientedPoints q;
  q.points = {Vec3f(0, 1, 0), Vec3f(0, 5, 0)};
  q.normals = {Vec3f(0, 1, 0), Vec3f(0, 1, 0)};
  ScalpOffsetOptions o = normalised;
  o.beta_fraction = 0.3;
  OrientedPoints q3 = q;
  compensate_scalp_offset(q3, s, nullptr, o);
  EXPECT_NEAR(q3.points[0].y(), 1.f + 3.f, 1e-5f);
  o.enabled = false;
  OrientedPoints q0 = q;
  compensate_scalp_offset(q0, s, nullptr, o);
  EXPECT_EQ(q0.points, q.points);
  o.enabled = true;
  o.beta_fraction = 0;
  compensate_scalp_offset(q0, s, nullptr, o);
  EXPECT_EQ(q0.points, q.points);
}

TEST(ScalpOffsetTest, PaperDisplacementMeasuresDisInMetresClampedToOne) {
  // The same roots in centimetres: dis = distance / 100, so the offset
  // fades over a metre, whatever the farthest point.
  Strands s = line_of_roots();
  s.unit = LengthUnit::kCentimeter;
  OrientedPoints p;
  p.points = {Vec3f(0, 1, 0), Vec3f(50, 1, 0), Vec3f(150, 1, 0)};
  p.normals = {Vec3f(0, 1, 0), Vec3f(1, 0, 0), Vec3f(1, 0, 0)};
  ScalpOffsetStats stats;
  compensate_scalp_offset(p, s, nullptr, {}, &stats);
  const float beta = 1.f;  // 1/10 of the 10 cm longitudinal length
  EXPECT_NEAR(p.points[0].y(), 1 + beta, 1e-5f);           // dis 0
  EXPECT_NEAR(p.points[1].x(), 50 + beta / 4, 1e-4f);      // dis 0.5
  EXPECT_NEAR(p.points[2].x(), 150.f, 1e-6f);              // dis clamped to 1
  EXPECT_EQ(stats.unit, LengthUnit::kCentimeter);
  EXPECT_FALSE(stats.unit_assumed);
  EXPECT_EQ(stats.moved_points, 2u);
  EXPECT_DOUBLE_EQ(stats.beta, 1.0);

  // Unknown unit: the one that makes the hairstyle head-sized (a 10-unit
  // diagonal is 10 cm), and the stats say it was assumed.
  s.unit = LengthUnit::kUnknown;
  OrientedPoints q = p;
  compensate_scalp_offset(q, s, nullptr, {}, &stats);
  EXPECT_EQ(stats.unit, LengthUnit::kCentimeter);
  EXPECT_TRUE(stats.unit_assumed);
}

TEST(ScalpOffsetTest, AssumedUnitMakesTheHairstyleHeadSized) {
  auto diagonal = [](float d, LengthUnit unit) {
    Strands s;
    const std::vector<Vec3f> pts = {Vec3f(0, 0, 0), Vec3f(d, 0, 0)};
    s.add_strand(pts);
    s.unit = unit;
    return assumed_length_unit(s);
  };
  EXPECT_EQ(diagonal(0.44f, LengthUnit::kUnknown), LengthUnit::kMeter);        // sintel.tfx
  EXPECT_EQ(diagonal(43.f, LengthUnit::kUnknown), LengthUnit::kCentimeter);
  EXPECT_EQ(diagonal(307.f, LengthUnit::kUnknown), LengthUnit::kMillimeter);   // testhair1.tfx
  EXPECT_EQ(diagonal(1e6f, LengthUnit::kUnknown), LengthUnit::kMillimeter);    // nearest 0.5 m
  EXPECT_EQ(diagonal(1e-3f, LengthUnit::kUnknown), LengthUnit::kMeter);
  EXPECT_EQ(diagonal(366.f, LengthUnit::kCentimeter), LengthUnit::kCentimeter);  // as declared
}

TEST(ScalpOffsetTest, HeadMeshScalpIsTheFacesUnderTheRoots) {
  // Head: the box [-1, 1]^3; roots on a grid on its top face (longitudinal
  // length 1.6, beta = 0.16).
  const TriMesh head = testing::make_box_mesh(Vec3f(-1, -1, -1), Vec3f(1, 1, 1));
  Strands s;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const Vec3f root(-0.8f + 0.4f * float(i), 1.f, -0.8f + 0.4f * float(j));
      const std::vector<Vec3f> pts = {root, root + Vec3f(0, 0.5f, 0)};
      s.add_strand(pts);
    }
  OrientedPoints p;
  // On the top face between roots; just below the bottom face (close to the
  // head but 2.2 from the scalp); farthest, 2.4 above the top.
  p.points = {Vec3f(0.1f, 1, 0.1f), Vec3f(0, -1.2f, 0), Vec3f(0, 3.4f, 0)};
  p.normals = {Vec3f(0, 1, 0), Vec3f(0, -1, 0), Vec3f(0, 1, 0)};
  OrientedPoints with_head = p, with_roots = p;
  ScalpOffsetOptions normalised;
  normalised.distance = ScalpDistance::kNormalised;
  compensate_scalp_offset(with_head, s, &head, normalised);
  compensate_scalp_offset(with_roots, s, nullptr, normalised);
  const float beta = 0.16f;
  EXPECT_NEAR(with_head.points[0].y(), 1.f + beta, 1e-5f);  // on the scalp: full beta
  const float dis = 2.2f / 2.4f;
  EXPECT_NEAR(with_head.points[1].y(), -1.2f - beta * (1 - dis) * (1 - dis), 1e-5f);
  EXPECT_NEAR(with_head.points[2].y(), 3.4f, 1e-6f);
  // Without the head the nearest root stands in: the point between roots
  // is slightly off the scalp and moves a little less.
  EXPECT_LT(with_roots.points[0].y(), 1.f + beta);
  EXPECT_GT(with_roots.points[0].y(), 1.f + 0.85f * beta);
}

TEST(ScalpOffsetTest, RejectsBadInput) {
  const Strands s = line_of_roots();
  OrientedPoints p;
  p.points = {Vec3f(0, 1, 0)};
  ScalpOffsetOptions o;
  o.beta_fraction = -1;
  EXPECT_THROW(compensate_scalp_offset(p, s, nullptr, o), InvalidArgument);
  o = {};
  o.scalp_band_fraction = 0;
  EXPECT_THROW(o.validate(), InvalidArgument);
  EXPECT_THROW(compensate_scalp_offset(p, s, nullptr), InvalidData);  // no normal
  p.normals = {Vec3f(0, 1, 0)};
  EXPECT_THROW(compensate_scalp_offset(p, Strands{}, nullptr), InvalidData);  // no roots
  OrientedPoints empty;
  EXPECT_NO_THROW(compensate_scalp_offset(empty, s, nullptr));
}

}  // namespace
}  // namespace hairfab
