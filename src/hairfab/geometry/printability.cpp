// Printability checks; see printability.h for the rules.
#include "hairfab/geometry/printability.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <utility>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
using Vec2d = Eigen::Vector2d;

struct Box {
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity());
  Vec3d hi = Vec3d::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Vec3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void grow(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool overlaps(const Box& b) const {
    return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
};

// Median-split BVH over boxes; leaves hold up to kLeaf items.
class Bvh {
 public:
  static constexpr std::size_t kLeaf = 4;

  explicit Bvh(const std::vector<Box>& boxes) : boxes_(boxes) {
    items_.resize(boxes.size());
    std::iota(items_.begin(), items_.end(), 0u);
    centroids_.resize(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i)
      centroids_[i] = 0.5 * (boxes[i].lo + boxes[i].hi);
    if (!items_.empty()) {
      nodes_.reserve(2 * items_.size() / kLeaf + 2);
      build(0, static_cast<std::uint32_t>(items_.size()));
    }
  }

  // Calls f(item) for every item whose box overlaps q.
  template <typename F>
  void query(const Box& q, const F& f) const {
    if (nodes_.empty()) return;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.box.overlaps(q)) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k)
          if (boxes_[items_[k]].overlaps(q)) f(items_[k]);
      } else {
        stack[top++] = n.first;  // left child
        stack[top++] = n.right;
      }
    }
  }

 private:
  struct Node {
    Box box;
    std::uint32_t first = 0, count = 0;  // leaf: items [first, first+count)
    std::uint32_t right = 0;             // inner: left = first, right child
  };

  std::uint32_t build(std::uint32_t begin, std::uint32_t end) {
    const std::uint32_t id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Box box, cbox;
    for (std::uint32_t k = begin; k < end; ++k) {
      box.grow(boxes_[items_[k]]);
      cbox.grow(centroids_[items_[k]]);
    }
    nodes_[id].box = box;
    if (end - begin <= kLeaf) {
      nodes_[id].first = begin;
      nodes_[id].count = end - begin;
      return id;
    }
    int axis = 0;
    (cbox.hi - cbox.lo).maxCoeff(&axis);
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return centroids_[a][axis] < centroids_[b][axis];
                     });
    const std::uint32_t left = build(begin, mid);
    const std::uint32_t right = build(mid, end);
    nodes_[id].first = left;
    nodes_[id].right = right;
    nodes_[id].count = 0;
    return id;
  }

  const std::vector<Box>& boxes_;
  std::vector<Vec3d> centroids_;
  std::vector<std::uint32_t> items_;
  std::vector<Node> nodes_;
};

struct Tri {
  std::array<Vec3d, 3> p;
  Vec3d n;  // unit normal
};

// Closed 2D segment-segment intersection with tolerance eps (lengths).
bool segments_2d(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d, double eps) {
  auto cross = [](const Vec2d& u, const Vec2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  auto side = [&](const Vec2d& p, const Vec2d& q, const Vec2d& r) {
    const double len = (q - p).norm();
    const double s = len > 0 ? cross(q - p, r - p) / len : 0.0;
    return s > eps ? 1 : (s < -eps ? -1 : 0);
  };
  auto on_segment = [&](const Vec2d& p, const Vec2d& q, const Vec2d& r) {
    // r is collinear with pq: within its extent?
    return r.x() >= std::min(p.x(), q.x()) - eps && r.x() <= std::max(p.x(), q.x()) + eps &&
           r.y() >= std::min(p.y(), q.y()) - eps && r.y() <= std::max(p.y(), q.y()) + eps;
  };
  const int d1 = side(a, b, c), d2 = side(a, b, d), d3 = side(c, d, a), d4 = side(c, d, b);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && on_segment(a, b, c)) return true;
  if (d2 == 0 && on_segment(a, b, d)) return true;
  if (d3 == 0 && on_segment(c, d, a)) return true;
  if (d4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

// Closed point-in-triangle for a point on the triangle's plane.
bool point_in_triangle(const Vec3d& x, const Tri& t, double eps) {
  for (int k = 0; k < 3; ++k) {
    const Vec3d& a = t.p[k];
    const Vec3d e = t.p[(k + 1) % 3] - a;
    const double len = e.norm();
    if (len == 0) return false;
    // Signed in-plane distance of x from the edge line, positive inside.
    if (e.cross(x - a).dot(t.n) / len < -eps) return false;
  }
  return true;
}

// Closed segment pq against triangle t.
bool segment_triangle(const Vec3d& p, const Vec3d& q, const Tri& t, double eps) {
  const double dp = (p - t.p[0]).dot(t.n), dq = (q - t.p[0]).dot(t.n);
  if ((dp > eps && dq > eps) || (dp < -eps && dq < -eps)) return false;
  const bool zp = std::abs(dp) <= eps, zq = std::abs(dq) <= eps;
  if (zp && zq) {
    // Coplanar: 2D test, dropping the normal's dominant axis.
    int axis = 0;
    t.n.cwiseAbs().maxCoeff(&axis);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    auto proj = [&](const Vec3d& x) { return Vec2d(x[u], x[v]); };
    if (point_in_triangle(p - dp * t.n, t, eps) || point_in_triangle(q - dq * t.n, t, eps))
      return true;
    for (int k = 0; k < 3; ++k)
      if (segments_2d(proj(p), proj(q), proj(t.p[k]), proj(t.p[(k + 1) % 3]), eps)) return true;
    return false;
  }
  if (zp && point_in_triangle(p - dp * t.n, t, eps)) return true;
  if (zq && point_in_triangle(q - dq * t.n, t, eps)) return true;
  if (zp || zq) return false;
  // Proper crossing of the plane.
  const double s = dp / (dp - dq);
  const Vec3d x = p + s * (q - p);
  return point_in_triangle(x, t, eps);
}

// Every point of P's side of a's plane beyond eps: quick rejection.
bool separated_by_plane(const Tri& a, const Tri& b, double eps) {
  int pos = 0, neg = 0;
  for (const Vec3d& x : b.p) {
    const double d = (x - a.p[0]).dot(a.n);
    pos += d > eps;
    neg += d < -eps;
  }
  return pos == 3 || neg == 3;
}

bool triangles_intersect(const Tri& a, const Tri& b, double eps) {
  if (separated_by_plane(a, b, eps) || separated_by_plane(b, a, eps)) return false;
  for (int k = 0; k < 3; ++k) {
    if (segment_triangle(a.p[k], a.p[(k + 1) % 3], b, eps)) return true;
    if (segment_triangle(b.p[k], b.p[(k + 1) % 3], a, eps)) return true;
  }
  return false;
}

// Faces fa, fb (non-degenerate) with their geometry: the sharing rules.
bool faces_intersect(const Face& fa, const Face& fb, const Tri& a, const Tri& b, double eps) {
  int shared = 0;
  int ia = -1, ib = -1;  // position of a shared vertex in fa, fb
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (fa[i] == fb[j]) {
        ++shared;
        ia = i;
        ib = j;
      }
  if (shared == 0) return triangles_intersect(a, b, eps);
  if (shared >= 3) return true;
  if (shared == 1) {
    // Opposite edges: the two vertices other than the shared one.
    const Vec3d& a1 = a.p[(ia + 1) % 3];
    const Vec3d& a2 = a.p[(ia + 2) % 3];
    const Vec3d& b1 = b.p[(ib + 1) % 3];
    const Vec3d& b2 = b.p[(ib + 2) % 3];
    return segment_triangle(a1, a2, b, eps) || segment_triangle(b1, b2, a, eps);
  }
  // Shared edge: folded over when coplanar with the third vertices on the
  // same side of the edge.
  int ka = 0, kb = 0;  // the unshared vertex of each
  for (int i = 0; i < 3; ++i) {
    if (fa[i] != fb[0] && fa[i] != fb[1] && fa[i] != fb[2]) ka = i;
    if (fb[i] != fa[0] && fb[i] != fa[1] && fb[i] != fa[2]) kb = i;
  }
  const Vec3d& xb = b.p[kb];
  if (std::abs((xb - a.p[0]).dot(a.n)) > eps) return false;
  const Vec3d& u = a.p[(ka + 1) % 3];
  const Vec3d& w = a.p[(ka + 2) % 3];
  const Vec3d e = w - u;
  const double len = e.norm();
  const double sa = e.cross(a.p[ka] - u).dot(a.n) / len;
  const double sb = e.cross(xb - u).dot(a.n) / len;
  return (sa > eps && sb > eps) || (sa < -eps && sb < -eps);
}

void add_problems(std::vector<std::string>& problems, const std::string& what,
                  const std::vector<std::uint32_t>& items, std::size_t max_reported) {
  for (std::size_t i = 0; i < items.size() && i < max_reported; ++i)
    problems.push_back(what + " " + std::to_string(items[i]));
}

template <typename... Args>
std::string printf_string(const char* fmt, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// Wall thickness at print size (see PrintabilityOptions::print_height_mm):
// one inward ray per non-degenerate face, from its centroid, skipping the
// face itself; the first hit is the opposite wall. Rays are cast in mesh
// units (Embree is single precision) and scaled to millimetres.
void check_thickness(const TriMesh& mesh, const std::vector<Tri>& tris,
                     const std::vector<char>& degenerate, const PrintabilityOptions& options,
                     PrintabilityReport& r) {
  r.thickness_checked = true;
  const auto [lo, hi] = mesh.bounds();
  const double height = static_cast<double>(hi.y()) - static_cast<double>(lo.y());
  if (mesh.faces.empty() || !(height > 0.0)) {
    r.thick_enough = false;
    r.thin_fraction = 1.0;
    if (!mesh.faces.empty())
      r.problems.push_back(printf_string(
          "mesh has zero height (y extent): cannot scale it to %g mm", options.print_height_mm));
    return;
  }
  const double scale = options.print_height_mm / height;
  r.mm_per_unit = scale;

  const std::size_t nf = mesh.faces.size();
  // Thickness in mm per face; NaN: degenerate (not measured), +inf: no hit.
  std::vector<double> thickness(nf, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> area(nf, 0.0);
  const RayCaster caster(mesh);
  const float t_min = static_cast<float>(1e-6 * (hi - lo).cast<double>().norm());
  parallel_for(0, nf, [&](std::size_t f) {
    if (degenerate[f]) return;
    const Tri& t = tris[f];
    area[f] = 0.5 * (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).norm();
    const Vec3d c = (t.p[0] + t.p[1] + t.p[2]) / 3.0;
    const auto hit = caster.intersect(c.cast<float>(), (-t.n).cast<float>(), t_min,
                                      std::numeric_limits<float>::infinity(),
                                      static_cast<std::uint32_t>(f));
    thickness[f] = hit ? static_cast<double>(hit->distance) * scale
                       : std::numeric_limits<double>::infinity();
  }, 256);

  double total = 0.0, thin = 0.0, unmeasured = 0.0;
  double thinnest = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < nf; ++f) {
    if (std::isnan(thickness[f])) continue;
    total += area[f];
    if (std::isinf(thickness[f])) {
      unmeasured += area[f];
      thin += area[f];
      continue;
    }
    thinnest = std::min(thinnest, thickness[f]);
    if (thickness[f] < options.min_wall_mm) thin += area[f];
  }
  r.thin_fraction = total > 0.0 ? thin / total : 1.0;
  r.unmeasured_fraction = total > 0.0 ? unmeasured / total : 0.0;
  r.min_thickness_mm = std::isfinite(thinnest) ? thinnest : 0.0;
  r.thick_enough = total > 0.0 && r.thin_fraction <= options.max_thin_fraction;
  if (!r.thick_enough)
    r.problems.push_back(printf_string(
        "%.1f%% of the surface is thinner than %g mm at %g mm height (thinnest %.3g mm)",
        100.0 * r.thin_fraction, options.min_wall_mm, options.print_height_mm,
        r.min_thickness_mm));
  if (unmeasured > 0.0)
    r.problems.push_back(printf_string(
        "%.1f%% of the surface has no wall behind it (inward rays escape: open or inside-out "
        "parts), counted as thin",
        100.0 * r.unmeasured_fraction));
}

}  // namespace

void PrintabilityOptions::validate() const {
  if (!(degenerate_area >= 0.0) || !std::isfinite(degenerate_area))
    throw InvalidArgument("degenerate_area", "must be finite and >= 0, got " +
                                                 std::to_string(degenerate_area));
  if (!(print_height_mm >= 0.0) || !std::isfinite(print_height_mm))
    throw InvalidArgument("print_height_mm", "must be finite and >= 0 (0 = no thickness "
                                             "check), got " + std::to_string(print_height_mm));
  if (!(min_wall_mm > 0.0) || !std::isfinite(min_wall_mm))
    throw InvalidArgument("min_wall_mm",
                          "must be finite and > 0, got " + std::to_string(min_wall_mm));
  if (!(max_thin_fraction >= 0.0 && max_thin_fraction <= 1.0))
    throw InvalidArgument("max_thin_fraction",
                          "must be in [0, 1], got " + std::to_string(max_thin_fraction));
}

bool PrintabilityReport::printable() const {
  return closed && edge_manifold && vertex_manifold && oriented && positive_volume &&
         no_self_intersections && no_degenerate_faces && shells > 0 &&
         (!thickness_checked || thick_enough);
}

PrintabilityReport check_printability(const TriMesh& mesh, const PrintabilityOptions& options) {
  options.validate();
  mesh.validate();
  PrintabilityReport r;
  const std::size_t max_rep = options.max_reported;
  const MeshTopology topo(mesh);

  r.boundary_edges = topo.num_boundary_edges();
  const std::vector<std::uint32_t> nm_edges = topo.non_manifold_edges();
  const std::vector<std::uint32_t> nm_vertices = topo.non_manifold_vertices();
  r.non_manifold_edges = nm_edges.size();
  r.non_manifold_vertices = nm_vertices.size();
  r.inconsistent_edges = topo.num_inconsistently_oriented_edges();
  topo.face_components(&r.shells);
  r.volume = mesh.signed_volume();
  r.area = mesh.area();

  r.closed = r.boundary_edges == 0;
  r.edge_manifold = r.non_manifold_edges == 0;
  r.vertex_manifold = r.non_manifold_vertices == 0;
  r.oriented = r.inconsistent_edges == 0;
  r.positive_volume = r.volume > 0.0;

  if (mesh.faces.empty()) r.problems.push_back("mesh has no faces");
  if (!r.closed)
    r.problems.push_back(std::to_string(r.boundary_edges) + " boundary edges (mesh not closed)");
  add_problems(r.problems, "non-manifold edge", nm_edges, max_rep);
  add_problems(r.problems, "non-manifold vertex", nm_vertices, max_rep);
  if (!r.oriented)
    r.problems.push_back(std::to_string(r.inconsistent_edges) +
                         " inconsistently oriented edges");
  if (!r.positive_volume)
    r.problems.push_back("signed volume " + std::to_string(r.volume) +
                         " is not positive (inside out or open)");

  // Geometry in double.
  const auto [blo, bhi] = mesh.bounds();
  const double diag = (bhi - blo).cast<double>().norm();
  const double area_tol = options.degenerate_area * diag * diag;
  const double eps = 1e-12 * diag;
  const std::size_t nf = mesh.faces.size();
  std::vector<Tri> tris(nf);
  std::vector<char> degenerate(nf, 0);
  parallel_for(0, nf, [&](std::size_t f) {
    const Face& face = mesh.faces[f];
    Tri& t = tris[f];
    for (int k = 0; k < 3; ++k) t.p[k] = mesh.positions[face[k]].cast<double>();
    const Vec3d n = (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]);
    const double a2 = n.norm();
    t.n = a2 > 0 ? Vec3d(n / a2) : Vec3d::Zero();
    degenerate[f] = face[0] == face[1] || face[1] == face[2] || face[0] == face[2] ||
                    0.5 * a2 <= area_tol || a2 == 0.0;
  });
  std::vector<std::uint32_t> degenerate_list;
  for (std::size_t f = 0; f < nf; ++f)
    if (degenerate[f]) degenerate_list.push_back(static_cast<std::uint32_t>(f));
  r.degenerate_faces = degenerate_list.size();
  r.no_degenerate_faces = degenerate_list.empty();
  add_problems(r.problems, "degenerate face", degenerate_list, max_rep);

  r.no_self_intersections = true;
  if (options.check_self_intersections && nf > 1) {
    std::vector<std::uint32_t> ids;  // non-degenerate faces
    std::vector<Box> boxes;
    for (std::size_t f = 0; f < nf; ++f) {
      if (degenerate[f]) continue;
      ids.push_back(static_cast<std::uint32_t>(f));
      Box b;
      for (const Vec3d& p : tris[f].p) b.grow(p);
      b.lo.array() -= 2 * eps;
      b.hi.array() += 2 * eps;
      boxes.push_back(b);
    }
    const Bvh bvh(boxes);
    std::vector<std::uint32_t> counts(ids.size(), 0);
    std::mutex mutex;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> found;  // first pairs seen
    parallel_for(0, ids.size(), [&](std::size_t i) {
      const std::uint32_t fa = ids[i];
      std::uint32_t count = 0;
      std::vector<std::pair<std::uint32_t, std::uint32_t>> local;
      bvh.query(boxes[i], [&](std::uint32_t j) {
        if (j <= i) return;
        const std::uint32_t fb = ids[j];
        if (faces_intersect(mesh.faces[fa], mesh.faces[fb], tris[fa], tris[fb], eps)) {
          ++count;
          if (local.size() < max_rep) local.emplace_back(fa, fb);
        }
      });
      counts[i] = count;
      if (!local.empty()) {
        std::lock_guard<std::mutex> lock(mutex);
        found.insert(found.end(), local.begin(), local.end());
      }
    }, 256);
    for (std::uint32_t c : counts) r.self_intersecting_pairs += c;
    if (r.self_intersecting_pairs > 0) {
      // Every face of a pair: a second, serial pass over the (few) faces
      // with a crossing is cheaper than collecting all pairs in the first.
      std::vector<char> involved(nf, 0);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        if (counts[i] == 0) continue;
        involved[ids[i]] = 1;
        bvh.query(boxes[i], [&](std::uint32_t j) {
          if (j > i && faces_intersect(mesh.faces[ids[i]], mesh.faces[ids[j]], tris[ids[i]],
                                       tris[ids[j]], eps))
            involved[ids[j]] = 1;
        });
      }
      for (std::size_t f = 0; f < nf && r.self_intersecting_faces.size() < kMaxListedIntersectingFaces; ++f)
        if (involved[f]) r.self_intersecting_faces.push_back(static_cast<std::uint32_t>(f));
    }
    r.no_self_intersections = r.self_intersecting_pairs == 0;
    std::sort(found.begin(), found.end());
    if (!r.no_self_intersections)
      r.problems.push_back(std::to_string(r.self_intersecting_pairs) +
                           " self-intersecting face pairs");
    for (std::size_t k = 0; k < found.size() && k < max_rep; ++k)
      r.problems.push_back("faces " + std::to_string(found[k].first) + " and " +
                           std::to_string(found[k].second) + " intersect");
  }

  r.thick_enough = true;  // unless checked
  if (options.print_height_mm > 0.0) check_thickness(mesh, tris, degenerate, options, r);
  return r;
}

}  // namespace hairfab
