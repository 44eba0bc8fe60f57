// MeshDistance: closest points, unsigned and signed distances from points to
// a triangle mesh, answered by an axis-aligned bounding-volume hierarchy.
//
// - The triangle BVH (TriangleBvh, binned SAH); queries descend nearest
//   child first and prune by box distance.
// - Exact point-triangle distance: Ericson, Real-Time Collision Detection
//   (2005), 5.1.5 "Closest point on triangle to point" (Voronoi regions).
// - Sign: angle-weighted pseudo-normals of the closest feature (face, edge or
//   vertex), Baerentzen & Aanaes, "Signed distance computation using the
//   angle weighted pseudonormal", IEEE TVCG 11(3), 2005. The sign is correct
//   for a closed, consistently oriented, edge-manifold mesh whose faces point
//   outward (TriMesh convention); on other meshes it is only a heuristic.
//
// A built MeshDistance is immutable: every query is const and thread-safe.
// Distances are in the mesh's unit.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hairfab/core/trimesh.h"
#include "hairfab/spatial/triangle_bvh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct MeshDistanceOptions {
  bool require_closed = false;
  int max_leaf_size = 8;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("require_closed", s.require_closed,
      {.help =
           "throw unless every directed edge has exactly one opposite (signed queries need it)"});
    v("max_leaf_size", s.max_leaf_size,
      {.min = 1, .max = 64, .help = "largest number of triangles in a BVH leaf"});
  }
  void validate() const;
};

class MeshDistance {
 public:
  // Result of a closest-point query.
  struct Closest {
    Vec3f point = Vec3f::Zero();   // closest point on the surface
    Vec3f normal = Vec3f::Zero();  // unit angle-weighted pseudo-normal of the closest feature
    float distance = 0.f;          // unsigned Euclidean distance to `point`
    std::uint32_t face = 0;        // index of the triangle holding `point`
  };

  // Builds the hierarchy. Throws InvalidData when the mesh fails
  // TriMesh::validate(), has no faces, or (with require_closed) is not closed
  // and oriented. The mesh is copied; it need not outlive this object.
  explicit MeshDistance(const TriMesh& mesh, const MeshDistanceOptions& options = {});

  // Closest surface point to p (exact up to float rounding). When several
  // faces are equally close, which one is reported is unspecified but
  // deterministic.
  Closest closest(const Vec3f& p) const;
  // As closest(), but only looks within max_distance (faster for short
  // ranges); nullopt when no surface point is that close.
  std::optional<Closest> closest_within(const Vec3f& p, float max_distance) const;
  // Signed distance: negative inside, positive outside (see header comment).
  float signed_distance(const Vec3f& p) const;
  // True when p is strictly inside (signed_distance < 0).
  bool inside(const Vec3f& p) const;

  // Whether every directed edge has exactly one opposite (checked at build).
  bool is_closed() const { return closed_; }
  std::size_t num_faces() const { return faces_.size(); }
  // Bounds of the mesh (min, max).
  const Vec3f& bounds_min() const { return lo_; }
  const Vec3f& bounds_max() const { return hi_; }
  LengthUnit unit() const { return unit_; }

 private:
  void compute_pseudo_normals();
  // Nearest-first BVH descent; best_d2 is the squared search radius on entry.
  bool query(const Vec3f& p, float& best_d2, Closest& best) const;

  std::vector<Vec3f> positions_;
  std::vector<Face> faces_;
  std::vector<Vec3f> face_normals_;    // #F unit
  std::vector<Vec3f> vertex_normals_;  // #V angle-weighted, unit
  std::vector<Vec3f> edge_normals_;    // 3 #F, edge k of face f (v_k -> v_k+1), unit
  // Triangles copied in leaf order, so a leaf reads contiguous memory.
  struct LeafTriangle {
    Vec3f a, b, c;
    Vec3f normal;  // unit face normal (zero when degenerate)
    std::uint32_t face = 0;
    bool degenerate = false;
  };
  TriangleBvh bvh_;
  std::vector<LeafTriangle> tris_;  // #F, in the BVH's leaf order
  Vec3f lo_ = Vec3f::Zero(), hi_ = Vec3f::Zero();
  bool closed_ = false;
  LengthUnit unit_ = LengthUnit::kUnknown;
};

}  // namespace hairfab
