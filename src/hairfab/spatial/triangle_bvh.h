// TriangleBvh: the one triangle bounding-volume hierarchy of the library,
// an axis-aligned box tree over triangles (or over any item boxes). It
// serves MeshDistance's closest-point descent and the self-intersection
// broad phase (geometry/self_intersections.h: every pair of triangles whose
// boxes overlap).
//
// Built top-down by binned surface-area-heuristic splits (Wald, "On fast
// construction of SAH-based bounding volume hierarchies", 2007: 16 bins on
// the widest centroid axis), with median splits below depth 48 so the
// depth stays logarithmic on any input. Nodes are stored depth-first: the
// left child of an inner node directly follows it.
//
// A built TriangleBvh is immutable; queries are const and thread-safe.
// Boxes are closed (touching boxes overlap) and in float; coordinates are in
// the caller's unit.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab {

class TriangleBvh {
 public:
  struct Node {
    Vec3f lo = Vec3f::Zero(), hi = Vec3f::Zero();  // bounds of the subtree
    std::uint32_t first = 0;  // leaf: first slot of order(); inner: right child
    std::uint32_t count = 0;  // leaf: number of items; inner: 0
  };
  // Deepest possible descent (SAH levels, then median splits of at most
  // 2^32 items): the size a traversal stack needs.
  static constexpr int kMaxDepth = 48 + 33;

  TriangleBvh() = default;
  // Over the triangles faces[i] of `positions` (item i = face i); indices
  // must be valid. max_leaf_size in [1, 64].
  TriangleBvh(std::span<const Vec3f> positions, std::span<const Face> faces, int max_leaf_size = 8);
  // Over item boxes [lo[i], hi[i]] (#items each; lo <= hi).
  TriangleBvh(std::vector<Vec3f> lo, std::vector<Vec3f> hi, int max_leaf_size = 8);

  // Calls f(item) for every item whose box overlaps the closed box
  // [lo, hi], in a deterministic order.
  template <typename F>
  void overlapping(const Vec3f& lo, const Vec3f& hi, F&& f) const {
    if (nodes_.empty()) return;
    std::array<std::uint32_t, kMaxDepth + 2> stack;
    int sp = 0;
    stack[sp++] = 0;
    while (sp > 0) {
      const std::uint32_t id = stack[--sp];
      const Node& n = nodes_[id];
      if (!overlaps(n.lo, n.hi, lo, hi)) continue;
      if (n.count > 0) {
        for (std::uint32_t s = n.first; s < n.first + n.count; ++s)
          if (overlaps(lo_[s], hi_[s], lo, hi)) f(order_[s]);
        continue;
      }
      stack[sp++] = n.first;  // right child
      stack[sp++] = id + 1;   // left child
    }
  }

  // The nodes (node 0 is the root; empty when there are no items).
  const std::vector<Node>& nodes() const { return nodes_; }
  // Items in leaf order: a leaf holds order()[first, first + count).
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::size_t size() const { return order_.size(); }

 private:
  static bool overlaps(const Vec3f& alo, const Vec3f& ahi, const Vec3f& blo, const Vec3f& bhi) {
    return alo.x() <= bhi.x() && blo.x() <= ahi.x() && alo.y() <= bhi.y() && blo.y() <= ahi.y() &&
           alo.z() <= bhi.z() && blo.z() <= ahi.z();
  }
  void build(int max_leaf_size);

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<Vec3f> lo_, hi_;  // item boxes: by item while building, then by slot
};

}  // namespace hairfab
