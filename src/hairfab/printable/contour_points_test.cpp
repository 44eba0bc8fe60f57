#include "hairfab/printable/contour_points.h"

#include <gtest/gtest.h>

#include <CGAL/Alpha_shape_3.h>
#include <CGAL/Alpha_shape_cell_base_3.h>
#include <CGAL/Alpha_shape_vertex_base_3.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/rng.h"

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

// CGAL's Alpha_shape_3 in REGULARIZED mode, the reference that
// contour_points.h compares itself with.
struct CgalAlphaShape {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vbi = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;
  using Vb = CGAL::Alpha_shape_vertex_base_3<K, Vbi>;
  using Cb = CGAL::Alpha_shape_cell_base_3<K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
  using Shape = CGAL::Alpha_shape_3<Delaunay>;
};

// Point sets of three kinds: uniform in a box, a noisy spherical shell (a
// hair surface) and strand-like random walks (what contour_points gets).
std::vector<Vec3f> random_points(int kind, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Vec3f> p;
  auto u = [&](double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); };
  while (p.size() < n) {
    if (kind == 0) {
      p.emplace_back(u(0, 1), u(0, 2), u(0, 0.5));
    } else if (kind == 1) {
      const Vec3f d(u(-1, 1), u(-1, 1), u(-1, 1));
      if (d.norm() < 0.1f || d.norm() > 1.f) continue;
      p.push_back(d.normalized() * u(1, 1.15));
    } else {
      Vec3f q(u(-1, 1), u(0, 0.3), u(-1, 1)), step(0, -0.1f, 0);
      for (int k = 0; k < 25 && p.size() < n; ++k) {
        step = (step + Vec3f(u(-0.03, 0.03), u(-0.03, 0.03), u(-0.03, 0.03))).normalized() * 0.1f;
        q += step;
        p.push_back(q);
      }
    }
  }
  return p;
}

// At the same alpha, the boundary vertices are CGAL's REGULAR vertices
// (incident to an interior and an exterior cell), and the alpha is the
// smallest of the cell spectrum at which CGAL's own predicates say "every
// point solid" (alpha >= find_alpha_solid) and "one solid component".
// CGAL's find_optimal_alpha(1) is not used as the reference for the alpha:
// it bisects the spectrum assuming the component count falls monotonically
// (adding a cell can also start a new component) and then returns the next
// spectrum value, so it can land above the minimum; the test asserts only
// that ours is never above it.
TEST(ContourPointsTest, AlphaShapeEqualsCgalAlphaShape3) {
  using Shape = CgalAlphaShape::Shape;
  std::size_t compared = 0, same_as_find_optimal = 0;
  for (int kind = 0; kind < 3; ++kind)
    for (const std::size_t n : {std::size_t{40}, std::size_t{300}, std::size_t{2000}})
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const std::vector<Vec3f> p = random_points(kind, n, 1000 * kind + 10 * n + seed);
        std::vector<std::uint32_t> members(n);
        std::iota(members.begin(), members.end(), 0u);
        std::vector<std::pair<CgalAlphaShape::K::Point_3, std::uint32_t>> input;
        for (std::uint32_t i = 0; i < n; ++i)
          input.emplace_back(CgalAlphaShape::K::Point_3(p[i].x(), p[i].y(), p[i].z()), i);
        CgalAlphaShape::Delaunay dt(input.begin(), input.end());
        ASSERT_EQ(dt.number_of_vertices(), n);
        Shape shape(dt, 0, Shape::REGULARIZED);
        const std::string what = "kind " + std::to_string(kind) + ", n " + std::to_string(n) +
                                 ", seed " + std::to_string(seed);

        const detail::ClusterBoundary optimal = detail::cluster_boundary(p, members, 1.0);
        const double alpha_solid = shape.find_alpha_solid();
        EXPECT_GE(optimal.alpha, alpha_solid) << what;
        EXPECT_EQ(shape.number_solid_components(optimal.alpha), 1u) << what;
        std::vector<double> cell_alphas;
        for (auto c = shape.finite_cells_begin(); c != shape.finite_cells_end(); ++c)
          cell_alphas.push_back(c->get_alpha());
        std::sort(cell_alphas.begin(), cell_alphas.end());
        const auto at = std::lower_bound(cell_alphas.begin(), cell_alphas.end(), optimal.alpha);
        ASSERT_TRUE(at != cell_alphas.end() && *at == optimal.alpha) << what << ": not a cell alpha";
        if (at != cell_alphas.begin()) {
          const double below = *std::prev(at);
          EXPECT_FALSE(below >= alpha_solid && shape.number_solid_components(below) <= 1)
              << what << ": " << below << " already qualifies";
        }
        const double cgal_optimal = *shape.find_optimal_alpha(1);
        EXPECT_LE(optimal.alpha, cgal_optimal) << what;
        same_as_find_optimal += optimal.alpha == cgal_optimal;

        for (const double scale : {1.0, 0.5, 2.0, 4.0}) {
          const detail::ClusterBoundary ours = detail::cluster_boundary(p, members, scale);
          ASSERT_EQ(ours.alpha, optimal.alpha * scale) << what;
          shape.set_alpha(ours.alpha);
          std::vector<std::uint32_t> regular;
          for (auto v = shape.finite_vertices_begin(); v != shape.finite_vertices_end(); ++v)
            if (shape.classify(v) == Shape::REGULAR) regular.push_back(v->info());
          std::sort(regular.begin(), regular.end());
          EXPECT_EQ(ours.points, regular) << what << ", scale " << scale;
          EXPECT_EQ(ours.normals.size(), ours.points.size());
          ++compared;
        }
      }
  EXPECT_EQ(compared, 3u * 3u * 3u * 4u);
  std::printf("alpha equal to CGAL's find_optimal_alpha(1) on %zu of 27 point sets\n",
              same_as_find_optimal);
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
