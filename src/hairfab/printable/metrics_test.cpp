#include "hairfab/printable/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/printable/direction_field.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// A closed unit-ish sphere from the parametric head's icosphere mesh is not
// exact; a box is: distances to its faces are known in closed form.
TriMesh unit_box() { return testing::make_box_mesh(Vec3f(-1, -1, -1), Vec3f(1, 1, 1)); }

// Straight strands along +x at height y = 1 + d above the box's top face
// (inside the face's x/z range), so every point is at distance d.
Strands strands_above(float d, std::size_t n) {
  Strands s;
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<Vec3f> pts;
    const float z = -0.8f + 1.6f * float(k) / float(std::max<std::size_t>(1, n - 1));
    for (int i = 0; i < 9; ++i) pts.emplace_back(-0.8f + 0.2f * i, 1 + d, z);
    s.add_strand(pts);
  }
  return s;
}

TEST(Fidelity, CoverageCountsPointsInsideOrWithinTheDistance) {
  // Points 0.25 above the top face: covered at a distance of 0.3, not at 0.2.
  FidelityOptions o;
  o.coverage_distance = 0.3;
  EXPECT_DOUBLE_EQ(measure_fidelity(unit_box(), strands_above(0.25f, 5), o).covered_fraction, 1.0);
  o.coverage_distance = 0.2;
  EXPECT_DOUBLE_EQ(measure_fidelity(unit_box(), strands_above(0.25f, 5), o).covered_fraction, 0.0);
  // Points 0.5 below the top face are inside the box, far from its surface.
  EXPECT_DOUBLE_EQ(measure_fidelity(unit_box(), strands_above(-0.5f, 5), o).covered_fraction, 1.0);
  // Half the strands inside, half 0.25 above: half covered.
  Strands mixed = strands_above(-0.5f, 4);
  const Strands above = strands_above(0.25f, 4);
  for (std::size_t s = 0; s < above.num_strands(); ++s) {
    const auto pts = above.strand(s);
    mixed.add_strand(std::vector<Vec3f>(pts.begin(), pts.end()));
  }
  const FidelityMetrics m = measure_fidelity(unit_box(), mixed, o);
  EXPECT_DOUBLE_EQ(m.covered_fraction, 0.5);
  EXPECT_DOUBLE_EQ(m.coverage_distance, 0.2);
  // Auto: 1/250 of the strands' height (here 0.75).
  o.coverage_distance = 0;
  EXPECT_NEAR(measure_fidelity(unit_box(), mixed, o).coverage_distance, 0.75 / 250, 1e-7);
  // An open mesh (the box less two faces) judges by distance only: the
  // points inside, all >= 0.2 from every face, are not covered at 0.1.
  TriMesh open = unit_box();
  open.faces.pop_back();
  open.faces.pop_back();
  o.coverage_distance = 0.1;
  EXPECT_DOUBLE_EQ(measure_fidelity(unit_box(), strands_above(-0.5f, 5), o).covered_fraction, 1.0);
  EXPECT_DOUBLE_EQ(measure_fidelity(open, strands_above(-0.5f, 5), o).covered_fraction, 0.0);
}

TEST(Fidelity, DistancesAreExactForPointsAboveAFace) {
  const FidelityMetrics m = measure_fidelity(unit_box(), strands_above(0.25f, 5));
  EXPECT_EQ(m.strand_points, 45u);
  EXPECT_NEAR(m.mean_distance, 0.25, 1e-6);
  EXPECT_NEAR(m.std_distance, 0.0, 1e-6);
  EXPECT_NEAR(m.max_distance, 0.25, 1e-6);
  // The box's bottom corners are far from every strand point.
  EXPECT_GT(m.max_reverse, 2.0);
  EXPECT_DOUBLE_EQ(m.hausdorff, std::max(m.max_distance, m.max_reverse));
  EXPECT_LT(m.direction_agreement, 0);  // the box has no direction field
}

TEST(Fidelity, StdGrowsWithSpreadAndMaxPointsSubsamples) {
  Strands s = strands_above(0.1f, 3);
  const Strands far = strands_above(0.5f, 3);
  for (std::size_t k = 0; k < far.num_strands(); ++k) s.add_strand(far.strand(k));
  const FidelityMetrics m = measure_fidelity(unit_box(), s);
  EXPECT_NEAR(m.mean_distance, 0.3, 1e-6);
  EXPECT_NEAR(m.std_distance, 0.2, 1e-6);
  const FidelityMetrics sub = measure_fidelity(unit_box(), s, {.max_strand_points = 10});
  EXPECT_LE(sub.strand_points, 11u);
  EXPECT_GE(sub.strand_points, 10u);
}

TEST(Fidelity, DirectionAgreementFollowsTheField) {
  TriMesh box = unit_box();
  const Strands s = strands_above(0.001f, 5);  // within the band of the top face
  box.directions.assign(box.num_vertices(), Vec3f(1, 0, 0));
  EXPECT_NEAR(measure_fidelity(box, s).direction_agreement, 1.0, 1e-5);
  box.directions.assign(box.num_vertices(), Vec3f(0, 0, 1));
  EXPECT_NEAR(measure_fidelity(box, s).direction_agreement, 0.0, 1e-5);
  // The embedded field takes the strands' own tangents.
  embed_direction_field(box, s);
  EXPECT_GT(measure_fidelity(box, s).direction_agreement, 0.99);
  // A line field: corners of opposite sign (strands running either way)
  // agree as well as corners of one sign; unaligned interpolation would
  // cancel them.
  for (std::size_t v = 0; v < box.num_vertices(); ++v) box.directions[v] = Vec3f(v % 2 ? 1.f : -1.f, 0, 0);
  EXPECT_NEAR(measure_fidelity(box, s).direction_agreement, 1.0, 1e-5);
}

TEST(Fidelity, BadInputIsRefused) {
  EXPECT_THROW(measure_fidelity(TriMesh{}, strands_above(0.1f, 2)), InvalidData);
  EXPECT_THROW(measure_fidelity(unit_box(), Strands{}), InvalidData);
  Strands nan = strands_above(0.1f, 2);
  nan.points[3].x() = std::nanf("");
  EXPECT_THROW(measure_fidelity(unit_box(), nan), InvalidData);
  EXPECT_THROW(measure_fidelity(unit_box(), strands_above(0.1f, 2), {.direction_band = 0}),
               InvalidArgument);
}

TEST(DirectionField, TangentsFollowStrandOrder) {
  const Strands s = testing::make_helix_strands(4, 20, 3);
  const std::vector<Vec3f> t = strand_tangents(s);
  ASSERT_EQ(t.size(), s.num_points());
  for (std::size_t k = 0; k < s.num_strands(); ++k) {
    const auto p = s.strand(k);
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const std::size_t at = s.offsets[k] + i;
      EXPECT_NEAR(t[at].norm(), 1.f, 1e-5f);
      EXPECT_GT(t[at].dot((p[i + 1] - p[i]).normalized()), 0.5f);  // root -> tip
    }
  }
}

TEST(DirectionField, EveryVertexGetsItsNearestStrandTangent) {
  ParametricHead head;
  TriMesh mesh = head.mesh(8);
  const Strands s = testing::make_helix_strands(30, 16, 5);
  embed_direction_field(mesh, s, 1.0, {.radius_mm = 0});  // Chen et al.'s field
  ASSERT_EQ(mesh.directions.size(), mesh.num_vertices());
  const StrandPointIndex index(s);
  const std::vector<Vec3f> t = strand_tangents(s);
  for (std::size_t v = 0; v < mesh.num_vertices(); v += 7) {
    // Brute force nearest point.
    std::size_t best = 0;
    for (std::size_t i = 1; i < s.num_points(); ++i)
      if ((s.points[i] - mesh.positions[v]).squaredNorm() <
          (s.points[best] - mesh.positions[v]).squaredNorm())
        best = i;
    EXPECT_NEAR((s.points[index.nearest(mesh.positions[v])] - mesh.positions[v]).norm(),
                (s.points[best] - mesh.positions[v]).norm(), 1e-5f);
    EXPECT_NEAR(std::abs(mesh.directions[v].dot(t[best])), 1.f, 1e-3f);
  }
  EXPECT_THROW(embed_direction_field(mesh, Strands{}), InvalidData);
  EXPECT_THROW(embed_direction_field(mesh, s, 0.0), InvalidArgument);
  EXPECT_THROW(embed_direction_field(mesh, s, 1.0, {.radius_mm = -1}), InvalidArgument);
}

// Wavy strands along +y in a sheet (x = x0 + A sin(2 pi y / L + phase), a
// different phase per strand, tangents up to ~43 degrees off y): the
// averaged field follows the sheet's direction, y, while the nearest
// tangent is whichever wave's phase passes closest.
TEST(DirectionField, AveragedFieldFollowsTheLockNotOneWave) {
  Strands s;
  const float kPi = 3.14159265f, amplitude = 0.15f, wavelength = 1.0f;
  for (int k = 0; k < 40; ++k) {
    const float x0 = 0.05f * float(k), phase = 2.399963f * float(k);  // golden angle
    std::vector<Vec3f> pts;
    for (int i = 0; i <= 200; ++i) {
      const float y = 0.02f * float(i);
      pts.emplace_back(x0 + amplitude * std::sin(2 * kPi * y / wavelength + phase), y, 0.f);
    }
    s.add_strand(pts);
  }
  TriMesh mesh;  // vertices in front of the sheet, as a wrap's would be
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) mesh.positions.emplace_back(0.3f + 0.15f * i, 0.5f + 0.3f * j, 0.05f);
  auto worst_angle_to_y = [&](const DirectionFieldOptions& o) {
    embed_direction_field(mesh, s, 1.0, o);
    float worst = 0;
    for (const Vec3f& d : mesh.directions)
      worst = std::max(worst, std::acos(std::min(1.f, std::abs(d.y()))) * 180.f / kPi);
    return worst;
  };
  EXPECT_LT(worst_angle_to_y({.radius_mm = 1.0}), 10.f);  // a ball of a wavelength
  EXPECT_GT(worst_angle_to_y({.radius_mm = 0.0}), 20.f);
  // Signs stay root to tip (+y) after averaging.
  embed_direction_field(mesh, s, 1.0, {.radius_mm = 1.0});
  for (const Vec3f& d : mesh.directions) EXPECT_GT(d.y(), 0.f);
}

}  // namespace
}  // namespace hairfab
