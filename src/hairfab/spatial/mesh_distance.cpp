// MeshDistance: the triangle BVH (TriangleBvh), Ericson's closest point on a triangle and
// Baerentzen & Aanaes's angle-weighted pseudo-normals. See mesh_distance.h.
#include "hairfab/spatial/mesh_distance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "hairfab/util/check.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// Which part of a triangle holds the closest point.
enum Feature : int { kV0, kV1, kV2, kE01, kE12, kE20, kFaceInterior };

struct TriangleHit {
  Vec3f point;
  Feature feature;
};

// Closest point on segment [a, b] to p; feature says vertex a, b or the edge.
TriangleHit closest_on_segment(const Vec3f& p, const Vec3f& a, const Vec3f& b, Feature fa,
                               Feature fb, Feature edge) {
  const Vec3f ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.f;
  if (t <= 0) return {a, fa};
  if (t >= 1) return {b, fb};
  return {a + t * ab, edge};
}

// Ericson, Real-Time Collision Detection, 5.1.5: the closest point is found
// by testing p against the Voronoi regions of the vertices, edges and face.
// Degenerate (zero-area) triangles fall back to their three edges.
TriangleHit closest_on_triangle(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c,
                                bool degenerate) {
  if (degenerate) {
    TriangleHit best = closest_on_segment(p, a, b, kV0, kV1, kE01);
    float best_d2 = (best.point - p).squaredNorm();
    for (const TriangleHit& h : {closest_on_segment(p, b, c, kV1, kV2, kE12),
                                 closest_on_segment(p, c, a, kV2, kV0, kE20)}) {
      const float d2 = (h.point - p).squaredNorm();
      if (d2 < best_d2) best = h, best_d2 = d2;
    }
    return best;
  }
  const Vec3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, kV0};
  const Vec3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, kV1};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const float den = d1 - d3;
    return {a + (den > 0 ? d1 / den : 0.f) * ab, kE01};
  }
  const Vec3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, kV2};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const float den = d2 - d6;
    return {a + (den > 0 ? d2 / den : 0.f) * ac, kE20};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float den = (d4 - d3) + (d5 - d6);
    return {b + (den > 0 ? (d4 - d3) / den : 0.f) * (c - b), kE12};
  }
  const float sum = va + vb + vc;
  if (!(sum > 0)) return closest_on_triangle(p, a, b, c, true);
  const float v = vb / sum, w = vc / sum;
  return {a + v * ab + w * ac, kFaceInterior};
}

// Squared distance from p to the box [lo, hi] (0 inside).
inline float box_distance2(const Vec3f& p, const Vec3f& lo, const Vec3f& hi) {
  const Vec3f d = (lo - p).cwiseMax(p - hi).cwiseMax(0.f);
  return d.squaredNorm();
}

inline Vec3f normalized_or_zero(const Vec3d& v) {
  const double n = v.norm();
  return n > 0 ? Vec3f((v / n).cast<float>()) : Vec3f::Zero();
}

// Nearest-first descent pushes at most two entries per level.
constexpr int kStackSize = 2 * TriangleBvh::kMaxDepth + 2;

}  // namespace

void MeshDistanceOptions::validate() const {
  validate_fields(*this, "mesh_distance");
}

MeshDistance::MeshDistance(const TriMesh& mesh, const MeshDistanceOptions& options) {
  options.validate();
  mesh.validate();
  if (mesh.faces.empty()) throw InvalidData("MeshDistance: mesh has no faces");
  if (mesh.faces.size() >= std::numeric_limits<std::uint32_t>::max() / 4)
    throw InvalidData("MeshDistance: mesh has too many faces");
  positions_ = mesh.positions;
  faces_ = mesh.faces;
  unit_ = mesh.unit;
  auto [lo, hi] = mesh.bounds();
  lo_ = lo;
  hi_ = hi;

  // Closed, oriented, edge-manifold <=> every directed edge (a, b) occurs once
  // and its reverse (b, a) occurs once.
  std::vector<std::uint64_t> directed;
  directed.reserve(3 * faces_.size());
  for (const Face& f : faces_)
    for (int k = 0; k < 3; ++k) directed.push_back(std::uint64_t(f[k]) << 32 | f[(k + 1) % 3]);
  std::sort(directed.begin(), directed.end());
  closed_ = std::adjacent_find(directed.begin(), directed.end()) == directed.end();
  for (std::size_t i = 0; closed_ && i < directed.size(); ++i) {
    const std::uint64_t key = directed[i];
    const std::uint64_t rev = (key & 0xffffffffull) << 32 | key >> 32;
    closed_ = std::binary_search(directed.begin(), directed.end(), rev);
  }
  if (options.require_closed && !closed_)
    throw InvalidData(
        "MeshDistance: mesh is not closed and consistently oriented (some edge lacks exactly one "
        "opposite), so inside/outside is undefined");

  compute_pseudo_normals();
  bvh_ = TriangleBvh(positions_, faces_, options.max_leaf_size);
  // Triangles copied in leaf order.
  tris_.resize(faces_.size());
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const std::uint32_t f = bvh_.order()[i];
    const Face& t = faces_[f];
    tris_[i] = {positions_[t[0]], positions_[t[1]], positions_[t[2]], face_normals_[f], f,
                face_normals_[f].isZero()};
  }
}

void MeshDistance::compute_pseudo_normals() {
  const std::size_t nf = faces_.size();
  face_normals_.resize(nf);
  vertex_normals_.assign(positions_.size(), Vec3f::Zero());
  std::vector<Vec3d> vsum(positions_.size(), Vec3d::Zero());
  std::vector<Vec3d> unit_normal(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Face& t = faces_[f];
    const Vec3d p[3] = {positions_[t[0]].cast<double>(), positions_[t[1]].cast<double>(),
                        positions_[t[2]].cast<double>()};
    const Vec3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double len = n.norm();
    unit_normal[f] = len > 0 ? Vec3d(n / len) : Vec3d::Zero();
    face_normals_[f] = unit_normal[f].cast<float>();
    if (len == 0) continue;
    // Baerentzen & Aanaes eq. (2): weight each face normal by its angle at v.
    for (int k = 0; k < 3; ++k) {
      const Vec3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      vsum[t[k]] += angle * unit_normal[f];
    }
  }
  for (std::size_t v = 0; v < positions_.size(); ++v)
    vertex_normals_[v] = normalized_or_zero(vsum[v]);

  // Edge pseudo-normal: sum of the normals of the faces sharing the edge.
  struct EdgeRef {
    std::uint64_t key;
    std::uint32_t halfedge;
  };
  std::vector<EdgeRef> edges(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = faces_[f][k], b = faces_[f][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      edges[3 * f + k] = {std::uint64_t(a) << 32 | b, static_cast<std::uint32_t>(3 * f + k)};
    }
  std::sort(edges.begin(), edges.end(), [](const EdgeRef& x, const EdgeRef& y) {
    return x.key != y.key ? x.key < y.key : x.halfedge < y.halfedge;
  });
  edge_normals_.assign(3 * nf, Vec3f::Zero());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    Vec3d sum = Vec3d::Zero();
    while (j < edges.size() && edges[j].key == edges[i].key)
      sum += unit_normal[edges[j++].halfedge / 3];
    const Vec3f n = normalized_or_zero(sum);
    for (std::size_t k = i; k < j; ++k) edge_normals_[edges[k].halfedge] = n;
    i = j;
  }
}

bool MeshDistance::query(const Vec3f& p, float& best_d2, Closest& best) const {
  struct Entry {
    std::uint32_t node;
    float d2;  // box distance when pushed
  };
  std::array<Entry, kStackSize> stack;
  int sp = 0;
  const std::vector<TriangleBvh::Node>& nodes = bvh_.nodes();
  const float root_d2 = box_distance2(p, nodes[0].lo, nodes[0].hi);
  if (root_d2 >= best_d2) return false;
  stack[sp++] = {0, root_d2};
  const LeafTriangle* best_tri = nullptr;
  TriangleHit best_hit{Vec3f::Zero(), kFaceInterior};
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.d2 >= best_d2) continue;  // the bound shrank since the push
    const TriangleBvh::Node& node = nodes[e.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const LeafTriangle& t = tris_[i];
        // Cheap reject: the plane distance is a lower bound.
        const float plane = t.normal.dot(p - t.a);
        if (plane * plane >= best_d2) continue;
        const TriangleHit h = closest_on_triangle(p, t.a, t.b, t.c, t.degenerate);
        const float d2 = (h.point - p).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best_hit = h;
          best_tri = &t;
        }
      }
      continue;
    }
    const std::uint32_t l = e.node + 1, r = node.first;
    const float dl = box_distance2(p, nodes[l].lo, nodes[l].hi);
    const float dr = box_distance2(p, nodes[r].lo, nodes[r].hi);
    HAIRFAB_DCHECK(sp + 2 <= kStackSize);
    // Push the farther child first so the nearer one is searched first.
    if (dl <= dr) {
      if (dr < best_d2) stack[sp++] = {r, dr};
      if (dl < best_d2) stack[sp++] = {l, dl};
    } else {
      if (dl < best_d2) stack[sp++] = {l, dl};
      if (dr < best_d2) stack[sp++] = {r, dr};
    }
  }
  if (!best_tri) return false;
  const std::uint32_t f = best_tri->face;
  best.point = best_hit.point;
  best.distance = std::sqrt(best_d2);
  best.face = f;
  const Face& t = faces_[f];
  switch (best_hit.feature) {
    case kV0:
      best.normal = vertex_normals_[t[0]];
      break;
    case kV1:
      best.normal = vertex_normals_[t[1]];
      break;
    case kV2:
      best.normal = vertex_normals_[t[2]];
      break;
    case kE01:
      best.normal = edge_normals_[3 * f + 0];
      break;
    case kE12:
      best.normal = edge_normals_[3 * f + 1];
      break;
    case kE20:
      best.normal = edge_normals_[3 * f + 2];
      break;
    default:
      best.normal = face_normals_[f];
      break;
  }
  if (best.normal.isZero()) {
    // Isolated degenerate geometry has no defined normal: point away from it.
    const Vec3f d = p - best.point;
    const float n = d.norm();
    best.normal = n > 0 ? Vec3f(d / n) : Vec3f::Zero();
  }
  return true;
}

MeshDistance::Closest MeshDistance::closest(const Vec3f& p) const {
  float best_d2 = std::numeric_limits<float>::infinity();
  Closest c;
  const bool found = query(p, best_d2, c);
  HAIRFAB_CHECK_MSG(found || !p.allFinite(), "closest point query found no face");
  if (!found) {
    c.distance = std::numeric_limits<float>::quiet_NaN();
    c.point = Vec3f::Constant(std::numeric_limits<float>::quiet_NaN());
  }
  return c;
}

std::optional<MeshDistance::Closest> MeshDistance::closest_within(const Vec3f& p,
                                                                  float max_distance) const {
  if (!(max_distance >= 0)) return std::nullopt;
  // Slightly enlarge so a surface exactly at max_distance is found.
  float best_d2 = std::nextafter(max_distance * max_distance, std::numeric_limits<float>::max());
  Closest c;
  if (!query(p, best_d2, c)) return std::nullopt;
  return c;
}

float MeshDistance::signed_distance(const Vec3f& p) const {
  const Closest c = closest(p);
  // Baerentzen & Aanaes: sign of (p - c) . n_pseudo of the closest feature.
  const float side = (p - c.point).dot(c.normal);
  return side < 0 ? -c.distance : c.distance;
}

bool MeshDistance::inside(const Vec3f& p) const {
  return signed_distance(p) < 0;
}

}  // namespace hairfab
