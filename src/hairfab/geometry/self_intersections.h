// Self-intersections: the one definition of "self-intersecting" in the
// library. check_printability and repair_mesh both call it, so a mesh that
// repair leaves with no intersecting pair passes the check's test.
//
// Two faces A and B (non-degenerate) intersect when their closed triangles
// share a point beyond what their shared vertices force:
//   - no shared vertex: the closed triangles intersect. Touching counts (a
//     vertex on the other face, crossing edges, coplanar overlap): contact
//     between shells is a print defect too;
//   - one shared vertex v: the edge of A opposite v meets B, or the edge of B
//     opposite v meets A (both triangles' traces on the common line start
//     at v; they overlap beyond v exactly then);
//   - a shared edge: only when coplanar and folded onto each other (the two
//     third vertices on the same side of the edge);
//   - three shared vertices (a duplicate or reversed face): always.
// Vertices are shared by index, not by position: an unwelded mesh whose
// coincident vertices carry different indices reports those contacts.
//
// Every decision is exact: CGAL's filtered exact predicates (Epick:
// orientation, coplanar_orientation, and the Guigue-Devillers
// triangle-triangle and segment-triangle tests) on the coordinates as given.
// The rules are those of CGAL's PMP::self_intersections
// (internal::do_faces_intersect), so both give the same pairs wherever
// CGAL accepts the input; what differs is asserted in
// self_intersections_test.cpp:
//   - degenerate faces (a repeated vertex index, or three collinear points):
//     CGAL reports each as the pair (f, f) and tests it against nothing;
//     here they are left out (check_printability reports them as degenerate
//     faces; repair_mesh adds CGAL's (f, f) pairs for those it keeps);
//   - any triangle list is accepted (non-manifold edges, duplicate faces of
//     either orientation), where CGAL needs a halfedge mesh.
//
// Broad phase: TriangleBvh over float boxes rounded outward (so they contain
// the double triangles), one query per face, in parallel; a pair is tested
// once (a < b).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab {

using FacePair = std::pair<std::uint32_t, std::uint32_t>;

struct SelfIntersections {
  std::size_t count = 0;             // intersecting face pairs (complete)
  std::vector<FacePair> pairs;       // the first max_pairs of them, a < b, ordered by (a, b)
  std::vector<std::uint32_t> faces;  // every face of an intersecting pair, sorted (complete)
  bool any() const { return count > 0; }
};

// positions: #V points (any unit); faces: #F vertex-index triples (indices
// must be valid; throws InvalidData otherwise or for non-finite
// positions). skip: empty, or #F flags of faces to leave out (in addition to
// the degenerate ones, which are always left out). At most max_pairs pairs
// are listed; count and faces are complete either way.
SelfIntersections self_intersections(
    std::span<const Eigen::Vector3d> positions, std::span<const Face> faces,
    std::span<const char> skip = {},
    std::size_t max_pairs = std::numeric_limits<std::size_t>::max());
// The same on a TriMesh's float positions (exactly, in double).
SelfIntersections self_intersections(
    const TriMesh& mesh, std::span<const char> skip = {},
    std::size_t max_pairs = std::numeric_limits<std::size_t>::max());

}  // namespace hairfab
