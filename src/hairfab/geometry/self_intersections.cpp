// Self-intersections with exact predicates; see self_intersections.h.
#include "hairfab/geometry/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Intersections_3/Triangle_3_Triangle_3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "hairfab/spatial/triangle_bvh.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

// Faces per parallel task; each task lists its own pairs, so the
// concatenation in task order is ordered by (a, b).
constexpr std::size_t kChunk = 512;

// Largest float <= x and smallest float >= x.
float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// Segment st meets the closed triangle t0 t1 t2. The exact side test first:
// both ends strictly on one side of the plane is the common case.
bool segment_meets(const Point& s, const Point& t, const Point& t0, const Point& t1,
                   const Point& t2) {
  const CGAL::Orientation os = CGAL::orientation(t0, t1, t2, s);
  if (os != CGAL::COPLANAR && os == CGAL::orientation(t0, t1, t2, t)) return false;
  return CGAL::do_intersect(K::Segment_3(s, t), K::Triangle_3(t0, t1, t2));
}

// All three points strictly on one side of the plane of a0 a1 a2.
bool one_side(const Point& a0, const Point& a1, const Point& a2, const Point& b0, const Point& b1,
              const Point& b2) {
  const CGAL::Orientation o = CGAL::orientation(a0, a1, a2, b0);
  return o != CGAL::COPLANAR && o == CGAL::orientation(a0, a1, a2, b1) &&
         o == CGAL::orientation(a0, a1, a2, b2);
}

// The rules of self_intersections.h (CGAL's do_faces_intersect) for two
// non-degenerate faces.
bool faces_intersect(const Face& fa, const Face& fb, const std::vector<Point>& p) {
  int shared = 0, ia = 0, ib = 0;  // positions of a shared vertex in fa, fb
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (fa[i] == fb[j]) ++shared, ia = i, ib = j;
  if (shared >= 3) return true;
  const Point &a0 = p[fa[0]], &a1 = p[fa[1]], &a2 = p[fa[2]];
  const Point &b0 = p[fb[0]], &b1 = p[fb[1]], &b2 = p[fb[2]];
  if (shared == 2) {
    // The unshared vertex of each; folded when coplanar with both on the
    // same side of the shared edge.
    int ka = 0, kb = 0;
    for (int i = 0; i < 3; ++i) {
      if (fa[i] != fb[0] && fa[i] != fb[1] && fa[i] != fb[2]) ka = i;
      if (fb[i] != fa[0] && fb[i] != fa[1] && fb[i] != fa[2]) kb = i;
    }
    const Point& u = p[fa[(ka + 1) % 3]];
    const Point& w = p[fa[(ka + 2) % 3]];
    const Point& c = p[fa[ka]];
    const Point& d = p[fb[kb]];
    return CGAL::coplanar(u, w, c, d) && CGAL::coplanar_orientation(u, w, c, d) == CGAL::POSITIVE;
  }
  if (shared == 1)
    return segment_meets(p[fb[(ib + 1) % 3]], p[fb[(ib + 2) % 3]], a0, a1, a2) ||
           segment_meets(p[fa[(ia + 1) % 3]], p[fa[(ia + 2) % 3]], b0, b1, b2);
  if (one_side(a0, a1, a2, b0, b1, b2) || one_side(b0, b1, b2, a0, a1, a2)) return false;
  return CGAL::do_intersect(K::Triangle_3(a0, a1, a2), K::Triangle_3(b0, b1, b2));
}

template <typename Position>
SelfIntersections find(std::size_t num_positions, const Position& position,
                       std::span<const Face> faces, std::span<const char> skip,
                       std::size_t max_pairs) {
  const std::size_t nf = faces.size();
  if (!skip.empty() && skip.size() != nf)
    throw InvalidArgument("skip", "must be empty or hold one flag per face (" + std::to_string(nf) +
                                      "), got " + std::to_string(skip.size()));
  if (nf >= std::numeric_limits<std::uint32_t>::max() / 4)
    throw InvalidData("self_intersections: too many faces");
  std::vector<Point> p(num_positions);
  for (std::size_t v = 0; v < num_positions; ++v) {
    const Eigen::Vector3d q = position(v);
    if (!q.allFinite())
      throw InvalidData("self_intersections: position " + std::to_string(v) + " is not finite");
    p[v] = Point(q.x(), q.y(), q.z());
  }
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (faces[f][k] >= num_positions)
        throw InvalidData("self_intersections: face " + std::to_string(f) + " has vertex index " +
                          std::to_string(faces[f][k]) + " of " + std::to_string(num_positions));

  // The faces tested: not skipped, not degenerate. Boxes rounded outward to
  // float contain the triangles, so every intersecting pair overlaps.
  std::vector<char> tested(nf, 0);
  parallel_for(
      0, nf,
      [&](std::size_t f) {
        const Face& t = faces[f];
        tested[f] = (skip.empty() || !skip[f]) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2] &&
                    !CGAL::collinear(p[t[0]], p[t[1]], p[t[2]]);
      },
      1024);
  std::vector<std::uint32_t> ids;
  for (std::size_t f = 0; f < nf; ++f)
    if (tested[f]) ids.push_back(static_cast<std::uint32_t>(f));
  std::vector<Vec3f> lo(ids.size()), hi(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const Face& t = faces[ids[i]];
    for (int a = 0; a < 3; ++a) {
      const double x0 = p[t[0]][a], x1 = p[t[1]][a], x2 = p[t[2]][a];
      lo[i][a] = round_down(std::min({x0, x1, x2}));
      hi[i][a] = round_up(std::max({x0, x1, x2}));
    }
  }
  const TriangleBvh bvh(lo, hi, 4);

  // Item j of the tree is face ids[j]; ids ascend, so j > i is b > a.
  const std::size_t chunks = (ids.size() + kChunk - 1) / kChunk;
  std::vector<std::vector<FacePair>> listed(chunks);
  std::vector<std::size_t> counted(chunks, 0);
  std::vector<std::uint8_t> involved(nf, 0);
  parallel_for(
      0, chunks,
      [&](std::size_t c) {
        std::vector<std::uint32_t> partners;
        std::size_t count = 0;
        for (std::size_t i = c * kChunk; i < std::min(ids.size(), (c + 1) * kChunk); ++i) {
          const std::uint32_t a = ids[i];
          partners.clear();
          bvh.overlapping(lo[i], hi[i], [&](std::uint32_t j) {
            if (j > i && faces_intersect(faces[a], faces[ids[j]], p)) partners.push_back(ids[j]);
          });
          if (partners.empty()) continue;
          count += partners.size();
          std::sort(partners.begin(), partners.end());
          std::atomic_ref<std::uint8_t>(involved[a]).store(1, std::memory_order_relaxed);
          for (const std::uint32_t b : partners) {
            std::atomic_ref<std::uint8_t>(involved[b]).store(1, std::memory_order_relaxed);
            if (listed[c].size() < max_pairs) listed[c].emplace_back(a, b);
          }
        }
        counted[c] = count;
      },
      1);

  SelfIntersections out;
  for (std::size_t c = 0; c < chunks; ++c) {
    out.count += counted[c];
    for (const FacePair& pair : listed[c]) {
      if (out.pairs.size() >= max_pairs) break;
      out.pairs.push_back(pair);
    }
  }
  for (std::size_t f = 0; f < nf; ++f)
    if (involved[f]) out.faces.push_back(static_cast<std::uint32_t>(f));
  return out;
}

}  // namespace

SelfIntersections self_intersections(std::span<const Eigen::Vector3d> positions,
                                     std::span<const Face> faces, std::span<const char> skip,
                                     std::size_t max_pairs) {
  return find(
      positions.size(), [&](std::size_t v) { return positions[v]; }, faces, skip, max_pairs);
}

SelfIntersections self_intersections(const TriMesh& mesh, std::span<const char> skip,
                                     std::size_t max_pairs) {
  return find(
      mesh.positions.size(), [&](std::size_t v) { return mesh.positions[v].cast<double>().eval(); },
      mesh.faces, skip, max_pairs);
}

}  // namespace hairfab
