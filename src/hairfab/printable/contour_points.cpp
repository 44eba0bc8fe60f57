// Contour points, Chen et al. Algorithm 1 lines 3-11; see contour_points.h.
//
// The alpha shape of a cluster is computed directly on its 3D Delaunay
// triangulation rather than through CGAL::Alpha_shape_3: in REGULARIZED
// mode a cell is interior exactly when its alpha value (the squared radius
// of its circumsphere) is at most alpha, and the shape's boundary consists
// of the facets between an interior and an exterior cell. Xu & Harada's
// optimal alpha (the criterion of CGAL's find_optimal_alpha(1)) is the
// smallest value of the spectrum at which (a) every point is a vertex of
// some interior cell (CGAL's find_alpha_solid) and (b) the interior cells
// form a single solid component (connected through shared facets). Adding
// cells in increasing alpha order to a union-find gives (b) for every alpha
// in one sweep, where Alpha_shape_3 computes the whole facet/edge/vertex
// spectrum and then bisects with a full component count per step (which
// assumes the count is monotone; it is not, so it can miss the minimum).
// The boundary at a given alpha is the same, several times faster. The
// outward side of a boundary facet is the exterior cell, so no orientation
// propagation ("growing") is needed.
#include "hairfab/printable/contour_points.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/strands/quickbundles.h"
#include "hairfab/strands/resample.h"
#include "hairfab/util/disjoint_sets.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;  // local point index
using Cb = CGAL::Triangulation_cell_base_with_info_3<std::uint32_t, K>;    // cell id
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;

constexpr std::uint32_t kInfiniteCell = std::numeric_limits<std::uint32_t>::max();


}  // namespace

namespace detail {

ClusterBoundary cluster_boundary(const std::vector<Vec3f>& points,
                                 const std::vector<std::uint32_t>& members, double alpha_scale) {
  ClusterBoundary out;
  if (members.size() < 4) return out;
  std::vector<std::pair<Point, std::uint32_t>> input;
  input.reserve(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    const Vec3f& p = points[members[i]];
    input.emplace_back(Point(p.x(), p.y(), p.z()), static_cast<std::uint32_t>(i));
  }
  // The triangulation as flat arrays (cache-friendly for the passes
  // below, and the triangulation's memory is released early): for every
  // finite cell its 4 vertices (local point indices), its 4 neighbours
  // (kInfiniteCell for the infinite ones; neighbour k is opposite vertex k)
  // and its alpha value, the squared circumradius.
  std::vector<std::uint32_t> cell_vertex, cell_neighbor;
  std::vector<double> alpha;
  {
    // Range insertion sorts spatially (Hilbert order) first; duplicates
    // keep the first point.
    Delaunay dt(input.begin(), input.end());
    if (dt.dimension() < 3) return out;
    const std::size_t num_cells = dt.number_of_finite_cells();
    cell_vertex.resize(4 * num_cells);
    cell_neighbor.resize(4 * num_cells);
    alpha.resize(num_cells);
    for (const auto c : dt.all_cell_handles()) c->info() = kInfiniteCell;
    std::uint32_t id = 0;
    for (const auto c : dt.finite_cell_handles()) {
      c->info() = id;
      for (int k = 0; k < 4; ++k) cell_vertex[4 * id + k] = c->vertex(k)->info();
      alpha[id] = CGAL::squared_radius(c->vertex(0)->point(), c->vertex(1)->point(),
                                       c->vertex(2)->point(), c->vertex(3)->point());
      ++id;
    }
    for (const auto c : dt.finite_cell_handles())
      for (int k = 0; k < 4; ++k) cell_neighbor[4 * c->info() + k] = c->neighbor(k)->info();
  }
  const std::size_t num_cells = alpha.size();

  // (a) alpha_solid: every vertex needs one interior incident cell.
  // Duplicate points have no vertex and keep +inf, so skip them.
  std::vector<double> vertex_min(members.size(), std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < num_cells; ++c)
    for (int k = 0; k < 4; ++k) {
      double& m = vertex_min[cell_vertex[4 * c + k]];
      m = std::min(m, alpha[c]);
    }
  double alpha_solid = 0;
  for (const double m : vertex_min)
    if (m < std::numeric_limits<double>::infinity()) alpha_solid = std::max(alpha_solid, m);

  // (b) one solid component: sweep the cells by alpha, merging neighbours.
  std::vector<std::pair<double, std::uint32_t>> order(num_cells);
  for (std::size_t c = 0; c < num_cells; ++c) order[c] = {alpha[c], static_cast<std::uint32_t>(c)};
  std::sort(order.begin(), order.end());
  DisjointSets sets(num_cells);
  std::vector<char> added(num_cells, 0);
  std::size_t components = 0;
  double optimal = order.back().first;
  for (std::size_t i = 0; i < num_cells; ++i) {
    const auto [a, c] = order[i];
    added[c] = 1;
    ++components;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t n = cell_neighbor[4 * c + k];
      if (n != kInfiniteCell && added[n] && sets.unite(c, n)) --components;
    }
    const bool batch_done = i + 1 == num_cells || order[i + 1].first > a;
    if (batch_done && a >= alpha_solid && components <= 1) {
      optimal = a;
      break;
    }
  }
  const double threshold = optimal * alpha_scale;
  out.alpha = threshold;

  // Boundary facets: interior cell on one side, exterior (or infinite) on
  // the other; the facet normal points into the exterior cell. Vertex
  // normals sum the facets' cross products (|n| = twice the area), i.e. are
  // area weighted.
  std::vector<Eigen::Vector3d> normal(members.size(), Eigen::Vector3d::Zero());
  std::vector<char> on_boundary(members.size(), 0);
  auto position = [&](std::uint32_t local) { return points[members[local]].cast<double>(); };
  for (std::size_t c = 0; c < num_cells; ++c) {
    if (alpha[c] > threshold) continue;
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t n = cell_neighbor[4 * c + k];
      if (n != kInfiniteCell && alpha[n] <= threshold) continue;
      std::array<std::uint32_t, 3> v;
      for (int j = 0, m = 0; j < 4; ++j)
        if (j != k) v[m++] = cell_vertex[4 * c + j];
      const Eigen::Vector3d a = position(v[0]);
      Eigen::Vector3d fn = (position(v[1]) - a).cross(position(v[2]) - a);
      if (fn.dot(a - position(cell_vertex[4 * c + k])) < 0) fn = -fn;
      for (const std::uint32_t u : v) {
        normal[u] += fn;
        on_boundary[u] = 1;
      }
    }
  }
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (!on_boundary[i]) continue;
    const double len = normal[i].norm();
    if (!(len > 0)) continue;  // facets cancel: a sheet seen from both sides
    out.points.push_back(members[i]);
    out.normals.push_back((normal[i] / len).cast<float>());
  }
  return out;
}

}  // namespace detail

namespace {

// Copy of the strands with coordinate `axis` set to zero (projection onto
// the plane of the two other axes).
Strands project(const Strands& strands, int axis) {
  Strands p;
  p.points = strands.points;
  p.offsets = strands.offsets;
  p.unit = strands.unit;
  for (Vec3f& q : p.points) q[axis] = 0.f;
  return p;
}

}  // namespace

void ContourOptions::validate(const std::string& path) const { validate_fields(*this, path); }

ContourResult extract_contour_points(const Strands& calibrated, const ContourOptions& options) {
  options.validate();
  if (calibrated.empty() || calibrated.points.empty())
    throw InvalidData("strands: no strands to extract contour points from");
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (std::size_t i = 0; i < calibrated.points.size(); ++i) {
    const Vec3f& p = calibrated.points[i];
    if (!p.allFinite())
      throw InvalidData("strands: point " + std::to_string(i) + " is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).cast<double>().norm();
  if (!(diagonal > 0)) throw InvalidData("strands: all points coincide, no alpha shape");

  // The same resampled points serve all three clusterings, so that B_i are
  // sets of the same indices.
  double spacing = options.point_spacing;
  if (!(spacing > 0)) {
    double total_length = 0;
    for (std::size_t s = 0; s < calibrated.num_strands(); ++s) {
      const auto pts = calibrated.strand(s);
      for (std::size_t i = 1; i < pts.size(); ++i)
        total_length += (pts[i] - pts[i - 1]).cast<double>().norm();
    }
    spacing = std::max(diagonal / 300.0, total_length / static_cast<double>(options.target_points));
  }
  ResampleOptions ro;
  ro.segment_length = spacing;
  const Strands strands = resample(calibrated, ro);
  const std::size_t n = strands.num_points();

  // Lines 3-6: I_0, I_1 = xz projection (y dropped), I_2 = xy projection.
  const std::array<std::size_t, 3> targets = {options.clusters_3d, options.clusters_xz,
                                              options.clusters_xy};
  std::array<QuickBundlesResult, 3> clusterings;
  clusterings[0] = quickbundles_with_count(strands, targets[0]);
  clusterings[1] = quickbundles_with_count(project(strands, 1), targets[1]);
  clusterings[2] = quickbundles_with_count(project(strands, 2), targets[2]);

  // Line 8: P_ij, the 3D points of the strands of cluster j of I_i.
  struct Task {
    int clustering;
    std::vector<std::uint32_t> members;
  };
  std::vector<Task> tasks;
  for (int i = 0; i < 3; ++i) {
    std::vector<Task> t(clusterings[i].num_clusters());
    for (auto& task : t) task.clustering = i;
    for (std::size_t s = 0; s < strands.num_strands(); ++s) {
      auto& m = t[clusterings[i].labels[s]].members;
      for (std::uint32_t k = strands.begin(s); k < strands.end(s); ++k) m.push_back(k);
    }
    for (auto& task : t) tasks.push_back(std::move(task));
  }
  // Largest first, for load balance.
  std::sort(tasks.begin(), tasks.end(),
            [](const Task& a, const Task& b) { return a.members.size() > b.members.size(); });

  // Lines 9-10: B_i = union of the cluster boundaries. Every point belongs
  // to one cluster per clustering, so clusters write disjoint entries.
  std::array<std::vector<Vec3f>, 3> normals;
  std::array<std::vector<char>, 3> in_b;
  for (int i = 0; i < 3; ++i) {
    normals[i].assign(n, Vec3f::Zero());
    in_b[i].assign(n, 0);
  }
  parallel_for(
      0, tasks.size(),
      [&](std::size_t t) {
        const detail::ClusterBoundary b =
            detail::cluster_boundary(strands.points, tasks[t].members, options.alpha_scale);
        const int i = tasks[t].clustering;
        for (std::size_t k = 0; k < b.points.size(); ++k) {
          normals[i][b.points[k]] = b.normals[k];
          in_b[i][b.points[k]] = 1;
        }
      },
      1);

  ContourResult result;
  result.candidate_points = n;
  for (int i = 0; i < 3; ++i)
    result.boundary_points[i] =
        static_cast<std::size_t>(std::count(in_b[i].begin(), in_b[i].end(), 1));
  for (int i = 0; i < 3; ++i)
    if (result.boundary_points[i] == 0)
      throw InvalidData("strands: too few or degenerate strands (" +
                        std::to_string(strands.num_strands()) + " strands, " + std::to_string(n) +
                        " points): no cluster forms an alpha shape");

  // Line 11: P = B_0 n B_1 n B_2, normals averaged.
  const float min_len = static_cast<float>(options.min_normal_agreement);
  for (std::size_t k = 0; k < n; ++k) {
    if (!(in_b[0][k] && in_b[1][k] && in_b[2][k])) continue;
    const Vec3f mean = (normals[0][k] + normals[1][k] + normals[2][k]) / 3.f;
    const float len = mean.norm();
    if (!(len >= min_len) || !(len > 0)) continue;
    result.contour.points.push_back(strands.points[k]);
    result.contour.normals.push_back(mean / len);
  }
  return result;
}

}  // namespace hairfab
