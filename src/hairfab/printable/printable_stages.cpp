// The stages of make_printable; see printable_stages.h.
#include "hairfab/printable/printable_stages.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/mesh_boolean.h"
#include "hairfab/geometry/mesh_wrap.h"
#include "hairfab/printable/direction_field.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/strands/filter.h"
#include "hairfab/util/parallel.h"

namespace hairfab::printable_stages {

namespace {

// Edge-length scales of the remeshing attempts: the target, then two
// near it (a fold is a local accident of one remeshing; another edge
// length rarely folds at the same place, and faces stay within 10 % of
// the request), then 20 % shorter edges (thin parts that fold at every
// length near the target).
constexpr double kEdgeScales[] = {1.0, 0.97, 1.03, 0.8};
// The wrap's thickness retry multiplies the offset by this.
constexpr double kThinRetryOffsetScale = 1.5;

double y_extent(const std::vector<Vec3f>& points) {
  if (points.empty()) return 0;
  float lo = points[0].y(), hi = lo;
  for (const Vec3f& p : points) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  return double(hi) - double(lo);
}

PrintabilityReport check_topology(const TriMesh& mesh) { return check_printability(mesh, PrintabilityOptions{}); }

// Defects of a remeshed surface that repair_remeshed handles (thickness
// alone is not one: repair cannot thicken).
bool has_remesh_defects(const PrintabilityReport& c) {
  return !(c.closed && c.edge_manifold && c.vertex_manifold && c.oriented && c.positive_volume &&
           c.no_self_intersections && c.no_degenerate_faces);
}

std::int64_t count(std::size_t n) { return static_cast<std::int64_t>(n); }

// Closed, manifold and oriented, and only some (listed) faces cross: the
// remesher folded a thin part.
bool only_folds(const PrintabilityReport& c) {
  return c.closed && c.edge_manifold && c.vertex_manifold && c.oriented && c.no_degenerate_faces &&
         !c.self_intersecting_faces.empty() && c.self_intersecting_faces.size() < kMaxListedIntersectingFaces;
}

}  // namespace

PrintableOptions resolve_options(const PrintableOptions& options) {
  options.validate();
  PrintableOptions resolved = options;
  resolved.wrap.offset_mm = options.wrap.offset_for_wall(options.min_wall_mm);
  return resolved;
}

Strands prepare_input(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                      PrintableReport& r) {
  r.method = options.method;
  strands.validate({.allow_empty_strands = true});  // NaN/Inf -> InvalidData naming the point
  r.input_strands = strands.num_strands();
  r.input_points = strands.num_points();
  // Strands the reconstructions can use: at least two points and a nonzero
  // extent (single points and zero-length strands carry no direction).
  const std::vector<bool> keep = strands_with_extent(strands);
  const std::size_t kept = std::count(keep.begin(), keep.end(), true);
  Strands used = strands.select(keep);
  r.used_strands = used.num_strands();
  if (used.empty())
    throw InvalidData(strands.empty() ? "printable: the hairstyle has no strands"
                                      : "printable: none of the " + std::to_string(strands.num_strands()) +
                                            " strands has two distinct points");
  if (kept < strands.num_strands())
    r.run.add_event("input.dropped_strands", {{"count", count(strands.num_strands() - kept)}});
  if (head) head->validate();
  if (options.merge_head && !head) throw InvalidArgument("merge_head", "needs a head mesh");

  // Print scale: the figure's height (hair, plus the head when they are
  // printed as one) is print_height_mm.
  std::vector<Vec3f> extent_points = used.points;
  if (options.merge_head)
    extent_points.insert(extent_points.end(), head->positions.begin(), head->positions.end());
  const double height = y_extent(extent_points);
  if (!(height > 0))
    throw InvalidData("printable: the hairstyle has no height (y extent 0): nothing to scale to " +
                      std::to_string(options.print_height_mm) + " mm");
  r.mm_per_unit = options.print_height_mm / height;
  return used;
}

TriMesh reconstruct(const Strands& used, const TriMesh* head, const PrintableOptions& options,
                    PrintableReport& r) {
  TriMesh mesh;
  switch (options.method) {
    case PrintableMethod::kChen: {
      ChenStats stats;
      mesh = reconstruct_chen(used, head, options.chen, &stats, &r.run);
      r.chen = stats;
      break;
    }
    case PrintableMethod::kWrap: {
      ScopedStage stage(&r.run, "wrap");
      mesh = alpha_wrap_strands(used, r.mm_per_unit, options.wrap);
      break;
    }
    case PrintableMethod::kVoxel: {
      ScopedStage stage(&r.run, "voxel");
      mesh = voxel_baseline(used, options.voxel);
      break;
    }
    case PrintableMethod::kSdf: {
      ScopedStage stage(&r.run, "sdf");
      mesh = sdf_baseline(used, options.sdf);
      break;
    }
  }
  r.reconstructed_faces = mesh.num_faces();
  if (mesh.num_faces() == 0)
    throw NotPrintableError(std::string(method_name(options.method)) + ": the reconstruction is empty");
  return mesh;
}

TriMesh repair(const TriMesh& reconstructed, const PrintableOptions& options, PrintableReport& r) {
  ScopedStage stage(&r.run, "repair");
  return repair_mesh(reconstructed, options.repair, &r.repair);
}

bool has_topology_defects(const PrintabilityReport& c) {
  // Near-degenerate slivers alone are left to the remeshing, which
  // collapses them.
  return !(c.closed && c.edge_manifold && c.vertex_manifold && c.oriented && c.positive_volume &&
           c.no_self_intersections && c.shells > 0);
}

std::string_view first_defect(const PrintabilityReport& c) {
  if (c.shells == 0) return "no_faces";
  if (!c.closed) return "open";
  if (!c.edge_manifold || !c.vertex_manifold) return "non_manifold";
  if (!c.oriented) return "not_oriented";
  if (!c.positive_volume) return "negative_volume";
  if (!c.no_self_intersections) return "self_intersections";
  if (!c.no_degenerate_faces) return "degenerate_faces";
  if (c.thickness_checked && !c.thick_enough) return "thin_walls";
  return "none";
}

std::string join_problems(const PrintabilityReport& check) {
  std::string out;
  for (std::size_t i = 0; i < check.problems.size() && i < 5; ++i) out += (i ? "; " : "") + check.problems[i];
  return out.empty() ? "no faces" : out;
}

TriMesh rewrap(const TriMesh& reconstructed, TriMesh repaired, const PrintableOptions& options,
               PrintableReport& r) {
  const PrintabilityReport c = check_topology(repaired);
  if (!has_topology_defects(c)) return repaired;
  // Local repair was not enough (reconstructions can leave non-manifold,
  // self-intersecting parts; cutting those apart leaves open pieces that
  // repair drops): wrap the reconstruction as it came, which gives a
  // watertight manifold surface by construction. alpha = 2 x the
  // remeshing edge keeps the detail the remeshing would keep anyway;
  // offset = edge / 4.
  ScopedStage stage(&r.run, "rewrap");
  const double edge = edge_length_for_faces(reconstructed.area(), options.remeshing.target_faces);
  r.run.add_event("repair.defects_left", {{"problems", join_problems(c)}});
  r.run.add_event("rewrap.applied",
                  {{"alpha", 2 * edge}, {"offset", edge / 4}, {"reason", std::string(first_defect(c))}});
  return wrap_mesh(reconstructed, 2 * edge, edge / 4);
}

TriMesh merge_head(const TriMesh& hair, const TriMesh& head, PrintableReport& r) {
  ScopedStage stage(&r.run, "merge_head");
  return mesh_union(hair, head);
}

namespace {

// Each face's shell, each shell's area, and the largest shell.
struct Shells {
  std::size_t count = 0;
  std::vector<std::uint32_t> of_face;
  std::vector<double> area;
  std::uint32_t largest = 0;
  double total = 0;
  // The fraction of the area outside the largest shell.
  double area_apart() const { return count > 1 && total > 0 ? 1.0 - area[largest] / total : 0.0; }
};

Shells shells_of(const TriMesh& mesh) {
  Shells s;
  s.of_face = MeshTopology(mesh).face_components(&s.count);
  s.area.assign(s.count, 0.0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    s.area[s.of_face[f]] += 0.5 * double(mesh.face_normal(f).norm());
  if (s.count > 0)
    s.largest = std::uint32_t(std::max_element(s.area.begin(), s.area.end()) - s.area.begin());
  for (double a : s.area) s.total += a;
  return s;
}

}  // namespace

double area_outside_largest_shell(const TriMesh& mesh) { return shells_of(mesh).area_apart(); }

bool join_retry(PrintableOptions& options, double area_apart, int tries_so_far, PrintableReport& r) {
  if (options.method != PrintableMethod::kWrap || tries_so_far >= kMaxJoinRetries) return false;
  options.wrap.alpha_mm *= 2;
  r.options = options;
  r.run.add_event("wrap.join_retry", {{"alpha_mm", options.wrap.alpha_mm}, {"area_apart", area_apart}});
  return true;
}

TriMesh keep_largest_shell(TriMesh mesh, PrintableReport& r) {
  const Shells s = shells_of(mesh);
  r.run.set_counter("dropped_shells", 0);
  if (s.count <= 1) return mesh;
  // The kept faces, on their own vertices (in the old order).
  std::vector<std::uint32_t> remap(mesh.num_vertices(), std::uint32_t(-1));
  TriMesh kept;
  kept.unit = mesh.unit;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (s.of_face[f] != s.largest) continue;
    for (const std::uint32_t v : mesh.faces[f]) remap[v] = 0;  // used; numbered below
    kept.faces.push_back(mesh.faces[f]);
  }
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
    if (remap[v] != std::uint32_t(-1)) remap[v] = next++, kept.positions.push_back(mesh.positions[v]);
  for (Face& face : kept.faces)
    for (std::uint32_t& v : face) v = remap[v];
  r.run.set_counter("dropped_shells", count(s.count - 1));
  r.run.add_event("shells.dropped", {{"count", count(s.count - 1)},
                                     {"faces", count(mesh.num_faces() - kept.num_faces())},
                                     {"area_fraction", s.area_apart()}});
  return kept;
}

PrintabilityReport final_check(const TriMesh& mesh, const PrintableOptions& options, double mm_per_unit) {
  PrintabilityOptions po;
  po.single_shell = options.single_shell;
  if (options.check_thickness) {
    po.print_height_mm = mm_per_unit * y_extent(mesh.positions);
    po.min_wall_mm = options.min_wall_mm;
    po.max_thin_fraction = options.max_thin_fraction;
  }
  return check_printability(mesh, po);
}

CheckedMesh repair_remeshed(CheckedMesh remeshed, int attempt, const PrintableOptions& options,
                            double mm_per_unit, PrintableReport& r, bool full_repair) {
  const PrintabilityReport& c = remeshed.check;
  if (!has_remesh_defects(c)) return remeshed;
  // Folds only (the remesher keeps the surface closed and manifold): the
  // local fix first, the full repair when that is not enough.
  if (only_folds(c)) {
    // Rounds on what is left, each over a wider neighbourhood (2, 4, 8
    // rings): a fold across a thin lock often needs more than its own
    // faces smoothed, and fixing one fold can leave a neighbour crossing.
    CheckedMesh current{remeshed.mesh, c};
    for (const int rings : {2, 4, 8}) {
      std::optional<TriMesh> fixed =
          remove_self_intersections_near(current.mesh, current.check.self_intersecting_faces, rings);
      if (!fixed) break;
      PrintabilityReport fc = final_check(*fixed, options, mm_per_unit);
      if (fc.printable()) {
        r.run.add_event("remesh.folds_removed", {{"attempt", std::int64_t{attempt}},
                                                 {"pairs", count(c.self_intersecting_pairs)}});
        return {std::move(*fixed), std::move(fc)};
      }
      // Sound but too thin: the full repair cannot thicken it (on sparse
      // hair it cost 10-40 s per attempt for nothing); a finer attempt may.
      if (!has_remesh_defects(fc)) return {std::move(*fixed), std::move(fc)};
      if (!only_folds(fc)) break;
      current = {std::move(*fixed), std::move(fc)};
    }
  }
  if (!full_repair) return remeshed;
  r.run.add_event("remesh.repaired", {{"attempt", std::int64_t{attempt}}, {"problems", join_problems(c)}});
  TriMesh repaired = repair_mesh(remeshed.mesh, options.repair);
  PrintabilityReport rc = final_check(repaired, options, mm_per_unit);
  return {std::move(repaired), std::move(rc)};
}

RemeshResult remesh(TriMesh mesh, const PrintableOptions& options, double mm_per_unit, PrintableReport& r) {
  if (!options.remesh) return {std::move(mesh), std::nullopt};
  RemeshOptions remeshing = options.remeshing;
  if (options.remesh_edge_mm > 0) remeshing.target_edge_length = options.remesh_edge_mm / mm_per_unit;
  const double edge = remeshing.target_edge_length > 0 ? remeshing.target_edge_length
                                                       : edge_length_for_faces(mesh.area(), remeshing.target_faces);
  // Remeshing can fold thin parts onto each other or flatten features
  // thinner than its edge length. The local fix usually resolves a few
  // folded pairs; when the result still fails the final check, the next
  // edge length of kEdgeScales is tried (the last attempt with the full
  // repair), and then the surface is kept as it was.
  int attempt = 0;
  for (const double scale : kEdgeScales) {
    ++attempt;
    r.run.add_counter("remesh_attempts", 1);
    remeshing.target_edge_length = edge * scale;
    TriMesh remeshed;
    try {
      ScopedStage stage(&r.run, "remesh");
      remeshed = remesh_isotropic(mesh, remeshing);
    } catch (const InvalidData& e) {
      r.run.add_event("remesh.failed", {{"attempt", std::int64_t{attempt}},
                                        {"edge", edge * scale},
                                        {"error", std::string(e.what())}});
      continue;
    }
    ScopedStage stage(&r.run, "remesh_check");
    PrintabilityReport c = final_check(remeshed, options, mm_per_unit);
    // The full repair (~2-4 s on 100k faces, and it rarely succeeds where
    // the local fix failed) only on the last attempt.
    const bool last = attempt == int(std::size(kEdgeScales));
    CheckedMesh result =
        repair_remeshed({std::move(remeshed), std::move(c)}, attempt, options, mm_per_unit, r, last);
    if (result.check.printable()) {
      r.run.add_event("remesh.applied", {{"attempt", std::int64_t{attempt}},
                                         {"edge", edge * scale},
                                         {"faces", count(result.mesh.num_faces())}});
      return {std::move(result.mesh), std::move(result.check)};
    }
    r.run.add_event("remesh.defects_left",
                    {{"attempt", std::int64_t{attempt}}, {"problems", join_problems(result.check)}});
  }
  r.run.add_event("remesh.kept_original");
  // The surface before remeshing may have its own defects (a union with
  // the head can leave a degenerate face): repaired as attempt 0.
  ScopedStage stage(&r.run, "remesh_check");
  PrintabilityReport c = final_check(mesh, options, mm_per_unit);
  CheckedMesh original = repair_remeshed({std::move(mesh), std::move(c)}, 0, options, mm_per_unit, r, true);
  return {std::move(original.mesh), std::move(original.check)};
}

void direction_field(TriMesh& mesh, const StrandPointIndex& used, const TriMesh* hair_surface,
                     const PrintableOptions& options, double mm_per_unit, PrintableReport& r) {
  ScopedStage stage(&r.run, "direction_field");
  embed_direction_field(mesh, used, mm_per_unit, options.direction_field);
  mesh.compute_vertex_normals();
  if (!hair_surface) return;
  // Vertices on the hair's surface are hair, the rest is head. Remeshing
  // keeps vertices on the surface up to its projection error.
  const MeshDistance to_hair(*hair_surface);
  const auto [lo, hi] = hair_surface->bounds();
  const float eps = 1e-3f * (hi - lo).norm();
  mesh.hair_mask.resize(mesh.num_vertices());
  parallel_for(0, mesh.num_vertices(), [&](std::size_t v) {
    mesh.hair_mask[v] = to_hair.closest(mesh.positions[v]).distance <= eps ? 1.f : 0.f;
  });
}

void check(const TriMesh& mesh, std::optional<PrintabilityReport> checked, const PrintableOptions& options,
           PrintableReport& r) {
  if (checked) {
    r.check = std::move(*checked);
  } else {
    ScopedStage stage(&r.run, "check");
    r.check = final_check(mesh, options, r.mm_per_unit);
  }
  r.run.set_counter("output_faces", count(mesh.num_faces()));
  r.run.set_counter("output_vertices", count(mesh.num_vertices()));
  if (!r.check.printable())
    throw NotPrintableError(std::string(method_name(options.method)) +
                            ": the result is not printable after repair: " + join_problems(r.check));
}

void metrics(const TriMesh& mesh, const Strands& used, const StrandPointIndex& used_index,
             const PrintableOptions& options, PrintableReport& r) {
  if (!options.measure) return;
  ScopedStage stage(&r.run, "metrics");
  FidelityOptions fidelity = options.fidelity;
  // Covered: within the printable wall of the surface at print size.
  if (!(fidelity.coverage_distance > 0)) fidelity.coverage_distance = options.min_wall_mm / r.mm_per_unit;
  r.fidelity = measure_fidelity(mesh, used, used_index, fidelity);
  r.run.set_metric("mean_distance_mm", r.fidelity->mean_distance * r.mm_per_unit);
  r.run.set_metric("std_distance_mm", r.fidelity->std_distance * r.mm_per_unit);
  r.run.set_metric("hausdorff_mm", r.fidelity->hausdorff * r.mm_per_unit);
  r.run.set_metric("mean_reverse_mm", r.fidelity->mean_reverse * r.mm_per_unit);
  r.run.set_metric("covered_fraction", r.fidelity->covered_fraction);
}

std::optional<PrintableOptions> thin_retry_options(const PrintableOptions& options, const PrintableReport& failed) {
  // Sparse hair wraps into tubes whose triangular cross-sections (chords
  // of the offset circle at alpha's resolution) and remeshing can leave
  // thinner than the wall.
  const PrintabilityReport& c = failed.check;
  const bool too_thin = options.method == PrintableMethod::kWrap && options.wrap_thin_retry &&
                        c.thickness_checked && !c.thick_enough && c.closed && c.no_self_intersections;
  if (!too_thin) return std::nullopt;
  PrintableOptions thicker = options;
  thicker.wrap.offset_mm = kThinRetryOffsetScale * options.wrap.offset_for_wall(options.min_wall_mm);
  return thicker;
}

}  // namespace hairfab::printable_stages
