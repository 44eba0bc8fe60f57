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
#include <optional>
#include <string>
#include <vector>

#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct PrintabilityOptions {
  // A face whose area is at most degenerate_area x (bbox diagonal)^2 is
  // degenerate (as is any face with a repeated vertex index).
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
  double print_height_mm = 0.0;  // 0 = no thickness check
  // Minimum printable wall thickness; 0.8 mm is the common minimum of resin
  // (SLA) and FDM print services for supported walls.
  double min_wall_mm = 0.8;
  // The mesh passes when at most this fraction of its area is thinner than
  // min_wall_mm (strand tips taper: a small fraction is normal).
  double max_thin_fraction = 0.05;
  // Require a single shell (edge-connected face component): a part that
  // floats apart from the rest, such as a flyaway lock, falls off the print.
  bool single_shell = false;
  // At most this many lines of each kind of problem in the report's
  // `problems` list (counts are always complete).
  std::size_t max_reported = 20;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("degenerate_area", s.degenerate_area,
      {.min = 0, .help = "a face of area <= this x (bbox diagonal)^2 is degenerate"});
    v("check_self_intersections", s.check_self_intersections,
      {.help = "run the (slowest) self-intersection test", .flag = "no-self-intersections"});
    v("print_height_mm", s.print_height_mm,
      {.min = 0, .unit = "mm", .help = "print height (y extent): checks the wall thickness at that size (0 = no check)",
       .flag = "height"});
    v("min_wall_mm", s.min_wall_mm,
      {.min = 0, .min_exclusive = true, .unit = "mm", .help = "minimum printable wall thickness",
       .ref = "common minimum of resin and FDM print services", .flag = "min-wall"});
    v("max_thin_fraction", s.max_thin_fraction,
      {.min = 0, .max = 1, .help = "largest accepted area fraction thinner than the minimum wall",
       .flag = "max-thin"});
    v("single_shell", s.single_shell,
      {.help = "fail a mesh of more than one shell (a floating piece falls off the print)",
       .flag = "single-shell"});
    v("max_reported", s.max_reported, {.help = "at most this many problem lines of each kind"});
  }
  // Throws InvalidArgument naming the field.
  void validate(const std::string& path = "printability") const;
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
  bool single_shell_required = false;  // PrintabilityOptions::single_shell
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
  // counts only when it was checked, the shell count only when one shell
  // was required.
  bool printable() const;

  // JSON (hairfab check --json, the printable report): `printable` first;
  // the thickness results are null when the thickness was not checked;
  // self_intersecting_faces is left out (up to 100k indices).
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    const bool printable = s.printable();
    v("printable", printable);
    v("closed", s.closed);
    v("edge_manifold", s.edge_manifold);
    v("vertex_manifold", s.vertex_manifold);
    v("oriented", s.oriented);
    v("positive_volume", s.positive_volume);
    v("no_self_intersections", s.no_self_intersections);
    v("no_degenerate_faces", s.no_degenerate_faces);
    v("shells", s.shells);
    v("single_shell_required", s.single_shell_required);
    v("volume", s.volume);
    v("area", s.area);
    v("boundary_edges", s.boundary_edges);
    v("non_manifold_edges", s.non_manifold_edges);
    v("non_manifold_vertices", s.non_manifold_vertices);
    v("inconsistent_edges", s.inconsistent_edges);
    v("degenerate_faces", s.degenerate_faces);
    v("self_intersecting_pairs", s.self_intersecting_pairs);
    v("thickness_checked", s.thickness_checked);
    auto if_checked = [&](double x) { return s.thickness_checked ? std::optional<double>(x) : std::nullopt; };
    const std::optional<bool> thick_enough =
        s.thickness_checked ? std::optional<bool>(s.thick_enough) : std::nullopt;
    const std::optional<double> thin_fraction = if_checked(s.thin_fraction);
    const std::optional<double> unmeasured_fraction = if_checked(s.unmeasured_fraction);
    const std::optional<double> min_thickness_mm = if_checked(s.min_thickness_mm);
    const std::optional<double> mm_per_unit = if_checked(s.mm_per_unit);
    v("thick_enough", thick_enough);
    v("thin_fraction", thin_fraction);
    v("unmeasured_fraction", unmeasured_fraction);
    v("min_thickness_mm", min_thickness_mm, {.unit = "mm"});
    v("mm_per_unit", mm_per_unit);
    v("problems", s.problems);
  }
};

// The faces check_printability counts as degenerate: a repeated vertex
// index, or an area (in double precision) of at most degenerate_area x the
// squared bounding-box diagonal. Indices must be in range.
std::vector<std::uint32_t> degenerate_faces(const TriMesh& mesh,
                                            double degenerate_area = PrintabilityOptions{}.degenerate_area);

// Throws InvalidArgument for bad options and InvalidData for an invalid mesh
// (out-of-range indices, non-finite positions).
PrintabilityReport check_printability(const TriMesh& mesh,
                                      const PrintabilityOptions& options = {});

}  // namespace hairfab
