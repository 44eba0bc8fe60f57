// Printability: the checks a 3D-print service runs on a triangle mesh before
// accepting it: closed, edge- and vertex-manifold, consistently oriented with
// positive enclosed volume, free of self-intersections and of degenerate
// faces; and the number of shells (edge-connected face components).
//
// Topology comes from MeshTopology. Self-intersections: a bounding-volume
// hierarchy over the triangle bounds of the non-degenerate faces, queried in
// parallel (one query per triangle, pairs i < j), then a closed
// triangle-triangle test in double precision. Two triangles intersect iff a
// point of the intersection lies on an edge of one of them, so the test
// reduces to segment-triangle tests (edges of A against B, edges of B
// against A), with a separate 2D branch for coplanar configurations. Plane
// distances are compared against a tolerance of 1e-12 x the bounding-box
// diagonal; within it a point counts as on the plane (touching counts as
// intersecting: contact between shells is a print defect too).
//
// Pairs that share mesh vertices (rules):
//   - one shared vertex v: they intersect iff the edge of A opposite v meets
//     B or the edge of B opposite v meets A (the two triangles' traces on the
//     common line both start at v; they overlap beyond v exactly then). This
//     holds in the coplanar case as well.
//   - a shared edge: they intersect only if coplanar and folded onto each
//     other (both third vertices on the same side of the edge).
//   - three shared vertices (duplicate or reversed face): intersecting.
// Vertices are shared by index, not by position: an unwelded mesh whose
// coincident vertices carry different indices reports those contacts.
// Degenerate faces are reported as such and left out of the intersection
// test.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab {

struct PrintabilityOptions {
  // A face whose area is at most degenerate_area x (bbox diagonal)^2 is
  // degenerate (as is any face with a repeated vertex index); >= 0.
  double degenerate_area = 1e-12;
  // Run the (most expensive) self-intersection test.
  bool check_self_intersections = true;
  // At most this many lines of each kind of problem in the report's
  // `problems` list (counts are always complete).
  std::size_t max_reported = 20;

  // Throws InvalidArgument naming the field.
  void validate() const;
};

struct PrintabilityReport {
  bool closed = false;                 // no boundary edges
  bool edge_manifold = false;          // no edge with more than two faces
  bool vertex_manifold = false;        // no bow-tie vertices
  bool oriented = false;               // neighbours agree on edge direction
  bool positive_volume = false;        // signed volume > 0
  bool no_self_intersections = false;  // true when the check was skipped
  bool no_degenerate_faces = false;
  std::size_t boundary_edges = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t non_manifold_vertices = 0;
  std::size_t inconsistent_edges = 0;
  std::size_t degenerate_faces = 0;
  std::size_t self_intersecting_pairs = 0;
  std::size_t shells = 0;  // edge-connected face components
  double volume = 0.0;     // signed, in mesh units^3
  double area = 0.0;
  // Human-readable, at most max_reported lines per kind of problem.
  std::vector<std::string> problems;

  // All the checks passed (and the mesh has at least one face).
  bool printable() const;
};

// Throws InvalidArgument for bad options and InvalidData for an invalid mesh
// (out-of-range indices, non-finite positions).
PrintabilityReport check_printability(const TriMesh& mesh,
                                      const PrintabilityOptions& options = {});

}  // namespace hairfab
