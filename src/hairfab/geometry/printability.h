// Printability: the checks a 3D-print service runs on a triangle mesh before
// accepting it: closed, edge- and vertex-manifold, consistently oriented with
// positive enclosed volume, free of self-intersections and of degenerate
// faces; and the number of shells (edge-connected face components).
//
// Topology comes from MeshTopology. Self-intersections: the one definition
// of the library, geometry/self_intersections.h (exact predicates, the
// shared-vertex rules there, touching counts as intersecting: contact
// between shells is a print defect too), the same test repair_mesh uses.
// Degenerate faces are reported as such and left out of the intersection
// test.
#pragma once

#include <cstddef>
#include <cstdint>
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
  // Wall thickness at print size (skipped when print_height_mm is 0): the
  // mesh is scaled so that its height (y extent, +y up) is print_height_mm;
  // at every face centroid a ray is cast inward (against the face normal)
  // and the distance to the first surface hit is the local wall thickness
  // (ray-based thickness, as print services' "thin wall" analysis). Faces
  // thinner than min_wall_mm count, by area, toward thin_fraction, and so do
  // faces whose ray hits nothing (open or inside-out parts). A mesh of zero
  // height cannot be scaled: it fails the check. Rays start 1e-6 x the
  // bounding-box diagonal past the face (coincident walls are the
  // self-intersection test's business).
  double print_height_mm = 0.0;  // >= 0, 0 = no thickness check
  // Minimum printable wall thickness; 0.8 mm is the common minimum of resin
  // (SLA) and FDM print services for supported walls. > 0.
  double min_wall_mm = 0.8;
  // The mesh passes when at most this fraction of its area is thinner than
  // min_wall_mm (strand tips taper: a small fraction is normal); [0, 1].
  double max_thin_fraction = 0.05;
  // At most this many lines of each kind of problem in the report's
  // `problems` list (counts are always complete).
  std::size_t max_reported = 20;

  // Throws InvalidArgument naming the field.
  void validate() const;
};

inline constexpr std::size_t kMaxListedIntersectingFaces = 100000;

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
  // Every face of a self-intersecting pair, sorted, at most
  // kMaxListedIntersectingFaces (a local repair's starting set).
  std::vector<std::uint32_t> self_intersecting_faces;
  std::size_t shells = 0;  // edge-connected face components
  double volume = 0.0;     // signed, in mesh units^3
  double area = 0.0;
  // Thickness at print size (when PrintabilityOptions::print_height_mm > 0).
  bool thickness_checked = false;
  bool thick_enough = true;        // thin_fraction <= max_thin_fraction (true when unchecked)
  double thin_fraction = 0.0;      // area fraction thinner than min_wall_mm
  double min_thickness_mm = 0.0;   // smallest ray thickness found, in mm
  double mm_per_unit = 0.0;        // the scale used (mm per mesh unit)
  // Area fraction whose inward ray hit nothing (open or inside-out parts);
  // included in thin_fraction (a wall that cannot be measured is not
  // accepted as thick).
  double unmeasured_fraction = 0.0;
  // Human-readable, at most max_reported lines per kind of problem.
  std::vector<std::string> problems;

  // All the checks passed (and the mesh has at least one face); thickness
  // counts only when it was checked.
  bool printable() const;
};

// Throws InvalidArgument for bad options and InvalidData for an invalid mesh
// (out-of-range indices, non-finite positions).
PrintabilityReport check_printability(const TriMesh& mesh,
                                      const PrintabilityOptions& options = {});

}  // namespace hairfab
