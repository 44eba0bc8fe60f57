// The stages of make_printable (make_printable.h), one function each, in
// the order make_printable runs them (pbrt's split of an integrator into
// sampling, shading and lights is the model): each takes what the stage
// before produced, can be called alone, and records into the report what
// make_printable would: its time under its stage name in report.run.stages
// and what it did as events (codes listed in make_printable.h).
//
// `options` is always the resolved form (resolve_options): no "auto" left.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/printable/make_printable.h"

namespace hairfab::printable_stages {

// Validates the options (InvalidArgument naming the dotted path) and
// resolves what "auto" means: wrap.offset_mm = kWrapOffsetPerWall x
// min_wall_mm when unset.
PrintableOptions resolve_options(const PrintableOptions& options);

// Stage "input" (not timed): checks the strands (InvalidData for NaN/Inf or
// when no strand has two distinct points) and the head, drops unusable
// strands (event input.dropped_strands) and sets the print scale. Fills
// report.method, input_strands, input_points, used_strands, mm_per_unit.
// Returns the usable strands. Throws InvalidArgument for merge_head without
// a head and InvalidData for a hairstyle of zero height.
Strands prepare_input(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                      PrintableReport& report);

// Stage "reconstruct": the method's surface in the strands' frame and unit
// (timed as "wrap", "voxel", "sdf", or chen's own stages filter, calibrate,
// contour, scalp_offset, poisson). Sets report.chen (chen) and
// reconstructed_faces. Throws NotPrintableError when the surface is empty.
TriMesh reconstruct(const Strands& used, const TriMesh* head, const PrintableOptions& options,
                    PrintableReport& report);

// Stage "repair": repair_mesh with options.repair; fills report.repair.
TriMesh repair(const TriMesh& reconstructed, const PrintableOptions& options, PrintableReport& report);

// Whether a topology check (check_printability without thickness) shows
// defects that remeshing cannot be trusted with: anything but degenerate
// slivers (which the remeshing collapses).
bool has_topology_defects(const PrintabilityReport& check);

// The first failed check as a code: "no_faces", "open", "non_manifold",
// "not_oriented", "negative_volume", "self_intersections",
// "degenerate_faces", "thin_walls", or "none".
std::string_view first_defect(const PrintabilityReport& check);

// Up to five of the check's problem lines joined by "; " ("no faces" when
// there are none), for the events' `problems` field and error messages.
std::string join_problems(const PrintabilityReport& check);

// Stage "rewrap": when `repaired` has topology defects (events
// repair.defects_left, rewrap.applied), the alpha wrap of `reconstructed`
// (alpha = 2 x the remeshing edge for remeshing.target_faces, offset =
// edge / 4), watertight and manifold by construction; otherwise `repaired`
// unchanged (and nothing recorded).
TriMesh rewrap(const TriMesh& reconstructed, TriMesh repaired, const PrintableOptions& options,
               PrintableReport& report);

// Stage "merge_head": the union of the hair surface and the (closed) head.
TriMesh merge_head(const TriMesh& hair, const TriMesh& head, PrintableReport& report);

// The fraction of the surface's area outside its largest shell (0 for one
// shell).
double area_outside_largest_shell(const TriMesh& mesh);

// Pieces apart from the largest shell that hold more than this fraction of
// the surface are worth a join_retry before they are dropped.
inline constexpr double kMaxDroppedArea = 0.01;

// single_shell with method wrap: the options of the next try to join the
// pieces (alpha x 2, at most kMaxJoinRetries times), with a
// wrap.join_retry {alpha_mm, area_apart} event; false (options untouched)
// for other methods or when the tries are spent.
inline constexpr int kMaxJoinRetries = 3;
bool join_retry(PrintableOptions& options, double area_apart, int tries_so_far, PrintableReport& report);

// single_shell: the largest shell (by area) alone; the others (floating
// flyaway pieces, or hair apart from the head after merge_head) are
// dropped, with a shells.dropped event and the dropped_shells counter.
TriMesh keep_largest_shell(TriMesh mesh, PrintableReport& report);

// The final check: topology, self-intersections and, with
// options.check_thickness, the wall thickness at print size (the mesh's
// height times mm_per_unit).
PrintabilityReport final_check(const TriMesh& mesh, const PrintableOptions& options, double mm_per_unit);

struct CheckedMesh {
  TriMesh mesh;
  PrintabilityReport check;  // final_check of mesh
};

// Part of "remesh": a remeshed surface that fails the final check's
// topology (not only its thickness) is fixed, folds first: when it is
// closed, manifold and oriented and only some faces cross, CGAL's local
// self-intersection removal around them (event remesh.folds_removed) if
// that passes the final check (or leaves it sound but too thin: repair
// cannot thicken); else, with full_repair, the full repair_mesh (event
// remesh.repaired). Returns the surface and its new check; a surface
// without such defects, or one the local fix cannot mend without
// full_repair, comes back unchanged.
CheckedMesh repair_remeshed(CheckedMesh remeshed, int attempt, const PrintableOptions& options,
                            double mm_per_unit, PrintableReport& report, bool full_repair = true);

struct RemeshResult {
  TriMesh mesh;
  // The final check of `mesh` when remeshing produced it (the direction
  // field leaves the geometry alone, so check() need not run it again).
  std::optional<PrintabilityReport> check;
};

// Stage "remesh" (timed as "remesh" and "remesh_check" per attempt):
// isotropic remeshing to remesh_edge_mm, or remeshing's edge length or face
// count; a surface it breaks goes through repair_remeshed; when the result
// fails the final check, the next edge length (x 0.97, x 1.03, x 0.8) is
// tried, the full repair only on the last, and then the surface is kept as
// it was (event remesh.kept_original), through repair_remeshed as attempt 0
// when it has defects of its own. Without options.remesh: `mesh`
// unchanged, no check.
RemeshResult remesh(TriMesh mesh, const PrintableOptions& options, double mm_per_unit, PrintableReport& report);

// Stage "direction_field": the direction field from the strands
// (Chen et al. section 5; options.direction_field), vertex normals, and with hair_surface (the
// hair before a union with the head) the hair mask: 1 on the hair's
// surface, 0 on the head.
void direction_field(TriMesh& mesh, const StrandPointIndex& used, const TriMesh* hair_surface,
                     const PrintableOptions& options, double mm_per_unit, PrintableReport& report);

// Stage "check" (timed only when `checked` is empty): report.check, from
// `checked` when the remeshing already checked this geometry; throws
// NotPrintableError with the failed checks when the mesh is not printable.
// Sets the counters output_faces and output_vertices.
void check(const TriMesh& mesh, std::optional<PrintabilityReport> checked, const PrintableOptions& options,
           PrintableReport& report);

// Stage "metrics" (with options.measure): report.fidelity and the metrics
// mean_distance_mm, std_distance_mm, hausdorff_mm.
void metrics(const TriMesh& mesh, const Strands& used, const StrandPointIndex& used_index,
             const PrintableOptions& options, PrintableReport& report);

// The wrap's thickness retry: when `failed` (the report of a run that threw
// NotPrintableError) shows a wrap that is closed and free of
// self-intersections but too thin, the options for one more run with a
// 1.5x offset (the wrap's guarantee, every strand >= 1.5 offset thick, then
// puts the tubes well above the wall); otherwise nullopt.
std::optional<PrintableOptions> thin_retry_options(const PrintableOptions& options, const PrintableReport& failed);

}  // namespace hairfab::printable_stages
