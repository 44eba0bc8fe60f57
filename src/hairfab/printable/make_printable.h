// make_printable: strand-level hair -> a closed, 2-manifold, printable
// triangle mesh with a per-vertex direction field (Chen et al., and the
// methods hairfab compares it with).
//
// Stages (printable_stages.h, one function each, run in this order):
// input (drop unusable strands, print scale) -> reconstruct (method `chen`:
// Chen et al. section 4; `wrap`: alpha wrapping with an offset; `voxel`,
// `sdf`: the baselines of Chen et al. Fig. 9) -> repair -> re-wrap (alpha
// wrap of the reconstruction, only when repair leaves non-manifold or
// self-intersecting parts) -> optional union with the head -> one solid
// (single_shell: pieces apart from the largest shell joined by a wrap with
// a larger alpha, or dropped) -> isotropic remeshing to the target face
// count (Chen et al. section 4.2; folds removed locally or repaired, retried
// at other edge lengths, or skipped when it breaks the surface) -> direction field (Chen et al. section 5) -> printability
// check at print size -> fidelity metrics. The output is never returned
// unless it passes check_printability: the pipeline repairs, and otherwise
// throws NotPrintableError with the failed checks. `wrap` results that fail
// only the thickness check run again with a 1.5x offset, up to twice (1.5x,
// then 2.25x: sparse hair); the earlier runs' stages are then kept with the
// prefixes "first_" and "second_" ("first_wrap", ...), their events before
// each "wrap.thin_retry" event.
//
// Print size: the bounding-box height (y extent) of the hairstyle, or of
// hair and head together with merge_head, is print_height_mm; thickness is
// checked and the wrap's alpha/offset are chosen at that scale.
//
// Events (PrintableReport::run.events; codes are stable, tests and callers
// branch on them, never on text; fields in braces, lengths in mesh units
// unless the name says mm):
//   input.dropped_strands {count}          strands with < 2 distinct points left out
//   repair.defects_left {problems}         repair left topology defects (a re-wrap follows)
//   rewrap.applied {alpha, offset, reason} the reconstruction was re-wrapped; reason: open,
//                                          non_manifold, not_oriented, negative_volume,
//                                          self_intersections or no_faces
//   remesh.failed {attempt, edge, error}   the remesher refused the surface
//   remesh.folds_removed {attempt, pairs}  folded face pairs fixed locally
//   remesh.repaired {attempt, problems}    the remeshed surface needed the full repair
//   remesh.defects_left {attempt, problems} attempt rejected (a finer one may follow)
//   remesh.applied {attempt, edge, faces}  the remeshed surface was kept
//   remesh.kept_original                   every attempt failed: the surface before remeshing
//                                          (repaired as attempt 0 when it has defects)
//   wrap.thin_retry {offset_mm, thin_fraction} wrap failed only thickness: run again thicker
//   wrap.join_retry {alpha_mm, area_apart} single_shell: pieces apart from the largest shell
//                                          hold > 1 % of the surface: wrapped again with 2x alpha
//                                          (up to 3 times) to join them before any is dropped
//   shells.dropped {count, faces, area_fraction} single_shell: shells other than the largest
//                                          were dropped (area_fraction: of the whole surface)
// Counters: remesh_attempts, output_faces, output_vertices, dropped_shells. Metrics (with
// measure): mean_distance_mm, std_distance_mm, hausdorff_mm at print size.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/geometry/mesh_repair.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/geometry/remesh.h"
#include "hairfab/printable/alpha_wrap.h"
#include "hairfab/printable/chen.h"
#include "hairfab/printable/direction_field.h"
#include "hairfab/printable/metrics.h"
#include "hairfab/printable/sdf_baseline.h"
#include "hairfab/printable/voxel_baseline.h"
#include "hairfab/util/error.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/report.h"

namespace hairfab {

enum class PrintableMethod { kChen, kWrap, kVoxel, kSdf };

template <>
struct EnumNames<PrintableMethod> {
  static constexpr std::array<std::pair<PrintableMethod, std::string_view>, 4> kNames{
      {{PrintableMethod::kChen, "chen"},
       {PrintableMethod::kWrap, "wrap"},
       {PrintableMethod::kVoxel, "voxel"},
       {PrintableMethod::kSdf, "sdf"}}};
};

// "chen", "wrap", "voxel", "sdf" (EnumNames<PrintableMethod>).
inline std::string_view method_name(PrintableMethod method) { return enum_name(method); }
inline std::optional<PrintableMethod> parse_method(std::string_view name) {
  return parse_enum<PrintableMethod>(name);
}

struct PrintableOptions {
  PrintableMethod method = PrintableMethod::kWrap;
  ChenOptions chen;
  WrapOptions wrap;
  VoxelOptions voxel;
  SdfOptions sdf;
  // Remeshing of every method's surface (Chen et al.: ~100k faces; 20k-500k).
  bool remesh = true;
  RemeshOptions remeshing;
  // Target edge length in mm at print size; > 0 overrides
  // remeshing.target_faces / target_edge_length.
  double remesh_edge_mm = 0.0;
  MeshRepairOptions repair;
  // Print size (see above) and the thickness criteria of the final check.
  double print_height_mm = 200.0;  // Chen et al.'s sculptures are ~20 cm high
  double min_wall_mm = 0.8;
  double max_thin_fraction = 0.05;
  bool check_thickness = true;
  // wrap: when the result fails only the thickness check (sparse hair,
  // tubes), wrap again with a 1.5x offset, up to twice, before failing.
  bool wrap_thin_retry = true;
  // Union of hair and head into one solid (needs a closed head mesh).
  bool merge_head = false;
  // One solid: shells other than the largest (a flyaway lock that floats
  // apart from the rest falls off the print) are joined to it (wrap: a
  // larger alpha, wrap.join_retry) or dropped before remeshing and counted,
  // and the final check fails a mesh of several shells.
  bool single_shell = true;
  // The mesh's per-vertex hair directions (Chen et al. section 5).
  DirectionFieldOptions direction_field;
  // Compute FidelityMetrics against the input strands.
  bool measure = true;
  FidelityOptions fidelity{.max_strand_points = 100'000};

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method, {.help = "chen (Chen et al.), wrap (alpha wrap), voxel or sdf (baselines)",
                           .ref = "Chen et al.; baselines of Fig. 9", .flag = "method"});
    v("chen", s.chen);
    v("wrap", s.wrap);
    v("voxel", s.voxel);
    v("sdf", s.sdf);
    v("remesh", s.remesh, {.help = "remesh isotropically (off: keep the reconstruction's own triangles)",
                           .flag = "no-remesh"});
    v("remeshing", s.remeshing);
    v("remesh_edge_mm", s.remesh_edge_mm,
      {.min = 0, .unit = "mm", .help = "target edge length at print size instead of a face count (0 = use the faces)",
       .flag = "edge"});
    v("repair", s.repair);
    v("print_height_mm", s.print_height_mm,
      {.min = 0, .min_exclusive = true, .unit = "mm",
       .help = "print height of the hairstyle (y extent; of hair and head with merge_head)",
       .ref = "Chen et al. sec. 5: ~20 cm sculptures", .flag = "height"});
    v("min_wall_mm", s.min_wall_mm,
      {.min = 0, .min_exclusive = true, .unit = "mm", .help = "thinnest printable wall at print size",
       .ref = "common minimum of resin and FDM print services", .flag = "min-wall"});
    v("max_thin_fraction", s.max_thin_fraction,
      {.min = 0, .max = 1, .help = "largest area fraction allowed below the minimum wall", .flag = "max-thin"});
    v("check_thickness", s.check_thickness, {.help = "check the wall thickness at print size", .flag = "no-thickness"});
    v("wrap_thin_retry", s.wrap_thin_retry,
      {.help = "wrap: wrap again with a 1.5x offset (up to twice) when only the thickness check fails"});
    v("merge_head", s.merge_head, {.help = "unite hair and (closed) head into one solid", .flag = "merge-head"});
    v("single_shell", s.single_shell,
      {.help = "one solid: floating pieces are joined (wrap) or dropped and one shell is required "
               "(--multiple-shells: keep every shell)",
       .flag = "multiple-shells"});
    v("direction_field", s.direction_field);
    v("measure", s.measure, {.help = "compute the fidelity metrics against the strands"});
    v("fidelity", s.fidelity);
  }
  // Throws InvalidArgument naming the field by its dotted path (nested
  // options included): the declared ranges plus the nested cross-field rules.
  void validate() const;
};

struct PrintableReport {
  PrintableMethod method = PrintableMethod::kWrap;
  std::size_t input_strands = 0;
  std::size_t input_points = 0;
  std::size_t used_strands = 0;       // after dropping unusable strands
  std::optional<ChenStats> chen;      // method chen
  double mm_per_unit = 0;             // print scale
  std::size_t reconstructed_faces = 0;  // before repair/remeshing
  MeshRepairReport repair;
  PrintabilityReport check;           // of the returned mesh
  std::optional<FidelityMetrics> fidelity;
  // Stage timings (in the order they ran), counters, metrics and events
  // (codes above).
  Report run;
  double total_seconds = 0;
  // The options as run: "auto" values resolved (the wrap offset), the
  // thicker offset after a wrap.thin_retry.
  PrintableOptions options;

  // JSON (hairfab printable --report): the run's stages, counters, metrics
  // and events appear at the top level.
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method);
    v("input_strands", s.input_strands);
    v("input_points", s.input_points);
    v("used_strands", s.used_strands);
    v("mm_per_unit", s.mm_per_unit);
    v("chen", s.chen);
    v("reconstructed_faces", s.reconstructed_faces);
    v("repair", s.repair);
    v("check", s.check);
    v("fidelity", s.fidelity);
    Report::run_fields(s.run, v);
    v("total_seconds", s.total_seconds, {.unit = "s"});
    v("options", s.options);
  }
};

// The output did not pass check_printability, even after repair.
class NotPrintableError : public Error {
 public:
  explicit NotPrintableError(const std::string& what) : Error(what) {}
};

// strands: any unit (the output keeps the strands' frame and unit). head:
// the head mesh in the same frame and unit, or null (chen uses it for the
// scalp offset; merge_head unites it). *report (when given) is filled also
// when an exception is thrown after reconstruction began. Throws
// InvalidArgument (options), InvalidData (unusable strands: empty, NaN, all
// degenerate; open head with merge_head) and NotPrintableError.
TriMesh make_printable(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                       PrintableReport* report = nullptr);

}  // namespace hairfab
