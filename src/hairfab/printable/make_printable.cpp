#include "hairfab/printable/make_printable.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "hairfab/geometry/mesh_boolean.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/geometry/mesh_wrap.h"
#include "hairfab/printable/direction_field.h"
#include "hairfab/util/log.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/timer.h"

namespace hairfab {

std::string_view method_name(PrintableMethod method) {
  switch (method) {
    case PrintableMethod::kChen: return "chen";
    case PrintableMethod::kWrap: return "wrap";
    case PrintableMethod::kVoxel: return "voxel";
    case PrintableMethod::kSdf: return "sdf";
  }
  return "?";
}

std::optional<PrintableMethod> parse_method(std::string_view name) {
  for (PrintableMethod m : {PrintableMethod::kChen, PrintableMethod::kWrap, PrintableMethod::kVoxel,
                            PrintableMethod::kSdf})
    if (name == method_name(m)) return m;
  return std::nullopt;
}

void PrintableOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw InvalidArgument(name, "must be finite and > 0");
  };
  positive(print_height_mm, "print_height_mm");
  positive(min_wall_mm, "min_wall_mm");
  if (!(max_thin_fraction >= 0 && max_thin_fraction <= 1))
    throw InvalidArgument("max_thin_fraction", "must be in [0, 1]");
  switch (method) {
    case PrintableMethod::kChen: chen.validate(); break;
    case PrintableMethod::kWrap: wrap.validate(); break;
    case PrintableMethod::kVoxel: voxel.validate(); break;
    case PrintableMethod::kSdf: sdf.validate(); break;
  }
  if (remesh) remeshing.validate();
  if (!(remesh_edge_mm >= 0) || !std::isfinite(remesh_edge_mm))
    throw InvalidArgument("remesh_edge_mm", "must be finite and >= 0");
  repair.validate();
  if (measure) fidelity.validate();
}

namespace {

// Strands the reconstructions can use: at least two points and a nonzero
// extent (single points and zero-length strands carry no direction).
Strands usable_strands(const Strands& strands, std::size_t* dropped) {
  std::vector<bool> keep(strands.num_strands(), false);
  std::size_t n = 0;
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto p = strands.strand(s);
    for (std::size_t i = 1; i < p.size() && !keep[s]; ++i) keep[s] = p[i] != p[0];
    n += keep[s];
  }
  *dropped = strands.num_strands() - n;
  return strands.select(keep);
}

double y_extent(const std::vector<Vec3f>& points) {
  if (points.empty()) return 0;
  float lo = points[0].y(), hi = lo;
  for (const Vec3f& p : points) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  return double(hi) - double(lo);
}

PrintabilityReport check_topology(const TriMesh& mesh) {
  return check_printability(mesh, PrintabilityOptions{});
}

std::string join_problems(const PrintabilityReport& check) {
  std::string out;
  for (std::size_t i = 0; i < check.problems.size() && i < 5; ++i)
    out += (i ? "; " : "") + check.problems[i];
  return out.empty() ? "no faces" : out;
}

TriMesh reconstruct(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                    PrintableReport& r) {
  switch (options.method) {
    case PrintableMethod::kChen: {
      ChenStats stats;
      TriMesh mesh = reconstruct_chen(strands, head, options.chen, &stats, &r.stages);
      r.chen = stats;
      return mesh;
    }
    case PrintableMethod::kWrap: {
      ScopedStage stage(&r.stages, "wrap");
      return alpha_wrap_strands(strands, r.mm_per_unit, options.wrap);
    }
    case PrintableMethod::kVoxel: {
      ScopedStage stage(&r.stages, "voxel");
      return voxel_baseline(strands, options.voxel);
    }
    case PrintableMethod::kSdf: {
      ScopedStage stage(&r.stages, "sdf");
      return sdf_baseline(strands, options.sdf);
    }
  }
  throw InternalError("unknown printable method");
}

}  // namespace

namespace {

TriMesh make_printable_once(const Strands& strands, const TriMesh* head,
                            const PrintableOptions& options, PrintableReport* report);

}  // namespace

TriMesh make_printable(const Strands& strands, const TriMesh* head, const PrintableOptions& options,
                       PrintableReport* report) {
  PrintableReport local;
  PrintableReport& r = report ? *report : local;
  try {
    return make_printable_once(strands, head, options, &r);
  } catch (const NotPrintableError& e) {
    // Sparse hair wraps into tubes whose triangular cross-sections (chords
    // of the offset circle at alpha's resolution) and remeshing can leave
    // thinner than the wall: wrap once more with a 1.5x offset, which the
    // wrap's guarantee (every strand >= 1.5 offset thick) puts well above
    // the wall, before giving up.
    const bool too_thin = options.method == PrintableMethod::kWrap &&
                          options.wrap_thin_retry && r.check.thickness_checked &&
                          !r.check.thick_enough && r.check.closed && r.check.no_self_intersections;
    if (!too_thin) throw;
    PrintableOptions thicker = options;
    thicker.wrap.offset_mm *= 1.5;
    const std::string why = e.what();
    const double first_seconds = r.total_seconds;
    const auto first_stages = r.stages;
    TriMesh mesh = make_printable_once(strands, head, thicker, &r);
    r.notes.insert(r.notes.begin(), "re-wrapped with offset " +
                                        std::to_string(thicker.wrap.offset_mm) + " mm after: " + why);
    StageTimes stages;
    for (const auto& [stage, seconds] : first_stages) stages.emplace_back("first_" + stage, seconds);
    stages.insert(stages.end(), r.stages.begin(), r.stages.end());
    r.stages = std::move(stages);
    r.total_seconds += first_seconds;
    return mesh;
  }
}

namespace {

TriMesh make_printable_once(const Strands& strands, const TriMesh* head,
                            const PrintableOptions& options, PrintableReport* report) {
  const Timer total;
  options.validate();
  PrintableReport local;
  PrintableReport& r = report ? *report : local;
  r = PrintableReport{};
  r.method = options.method;
  const std::string method(method_name(options.method));

  strands.validate({.allow_empty_strands = true});  // NaN/Inf -> InvalidData naming the point
  r.input_strands = strands.num_strands();
  r.input_points = strands.num_points();
  std::size_t dropped = 0;
  const Strands used = usable_strands(strands, &dropped);
  r.used_strands = used.num_strands();
  if (used.empty())
    throw InvalidData(strands.empty() ? "printable: the hairstyle has no strands"
                                      : "printable: none of the " +
                                            std::to_string(strands.num_strands()) +
                                            " strands has two distinct points");
  if (dropped > 0)
    r.notes.push_back("dropped " + std::to_string(dropped) +
                      " strands with fewer than two distinct points");
  if (head) head->validate();
  if (options.merge_head && !head)
    throw InvalidArgument("merge_head", "needs a head mesh");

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

  TriMesh mesh = reconstruct(used, head, options, r);
  r.reconstructed_faces = mesh.num_faces();
  if (mesh.num_faces() == 0) throw NotPrintableError(method + ": the reconstruction is empty");
  const TriMesh reconstructed = mesh;
  {
    ScopedStage stage(&r.stages, "repair");
    mesh = repair_mesh(mesh, options.repair, &r.repair);
  }
  // Near-degenerate slivers alone are left to the remeshing, which
  // collapses them; anything else that repair could not fix is re-wrapped.
  if (const PrintabilityReport c = check_topology(mesh);
      !(c.closed && c.edge_manifold && c.vertex_manifold && c.oriented && c.positive_volume &&
        c.no_self_intersections && c.shells > 0)) {
    // Local repair was not enough (reconstructions can leave non-manifold,
    // self-intersecting parts; cutting those apart leaves open pieces that
    // repair drops): wrap the reconstruction as it came, which gives a
    // watertight manifold surface by construction. alpha = 2 x the
    // remeshing edge keeps the detail the remeshing would keep anyway;
    // offset = edge / 4.
    ScopedStage stage(&r.stages, "rewrap");
    const double edge = edge_length_for_faces(reconstructed.area(), options.remeshing.target_faces);
    r.notes.push_back("repair left defects (" + join_problems(c) + "); re-wrapped the surface");
    mesh = wrap_mesh(reconstructed, 2 * edge, edge / 4);
  }
  // The hair's own surface, kept to tell hair from head after the union.
  std::optional<TriMesh> hair_surface;
  if (options.merge_head) {
    ScopedStage stage(&r.stages, "merge_head");
    hair_surface = mesh;
    mesh = mesh_union(*hair_surface, *head);
  }
  // The final check's options: topology, self-intersections and, at print
  // size, wall thickness.
  auto final_check = [&](const TriMesh& m) {
    PrintabilityOptions po;
    if (options.check_thickness) {
      po.print_height_mm = r.mm_per_unit * y_extent(m.positions);
      po.min_wall_mm = options.min_wall_mm;
      po.max_thin_fraction = options.max_thin_fraction;
    }
    return check_printability(m, po);
  };
  // The final check of `mesh` once it has passed (the direction field
  // below leaves the geometry as it is).
  std::optional<PrintabilityReport> checked;
  if (options.remesh) {
    RemeshOptions remeshing = options.remeshing;
    if (options.remesh_edge_mm > 0) remeshing.target_edge_length = options.remesh_edge_mm / r.mm_per_unit;
    const double edge = remeshing.target_edge_length > 0
                            ? remeshing.target_edge_length
                            : edge_length_for_faces(mesh.area(), remeshing.target_faces);
    // Remeshing can fold thin parts onto each other or flatten features
    // thinner than its edge length. Repair usually resolves a few folded
    // pairs; when the result still fails the final check, a finer remeshing
    // (20% shorter edges) is tried, and then the surface is kept as it was.
    bool remeshed_ok = false;
    for (const double scale : {1.0, 0.8}) {
      remeshing.target_edge_length = edge * scale;
      const std::string attempt = "remeshing to edge " + std::to_string(edge * scale);
      TriMesh remeshed;
      try {
        ScopedStage stage(&r.stages, "remesh");
        remeshed = remesh_isotropic(mesh, remeshing);
      } catch (const InvalidData& e) {
        r.notes.push_back(attempt + " failed: " + e.what());
        continue;
      }
      ScopedStage stage(&r.stages, "remesh_check");
      PrintabilityReport c = final_check(remeshed);
      const bool defects = !(c.closed && c.edge_manifold && c.vertex_manifold && c.oriented &&
                             c.positive_volume && c.no_self_intersections && c.no_degenerate_faces);
      if (defects) {
        // Folds only (the remesher keeps the surface closed and manifold):
        // the local fix first, the full repair when that is not enough.
        const bool folds_only = c.closed && c.edge_manifold && c.vertex_manifold &&
                                c.oriented && c.no_degenerate_faces &&
                                !c.self_intersecting_faces.empty() &&
                                c.self_intersecting_faces.size() < kMaxListedIntersectingFaces;
        std::optional<TriMesh> fixed;
        if (folds_only) fixed = remove_self_intersections_near(remeshed, c.self_intersecting_faces);
        if (fixed) {
          PrintabilityReport fc = final_check(*fixed);
          if (fc.printable()) {
            r.notes.push_back(attempt + ": removed " + std::to_string(c.self_intersecting_pairs) +
                              " self-intersecting face pairs (folds) locally");
            remeshed = std::move(*fixed);
            c = std::move(fc);
          } else {
            fixed.reset();
          }
        }
        if (!fixed) {
          r.notes.push_back(attempt + ": repaired (" + join_problems(c) + ")");
          remeshed = repair_mesh(remeshed, options.repair);
          c = final_check(remeshed);
        }
      }
      if (c.printable()) {
        mesh = std::move(remeshed);
        checked = std::move(c);
        remeshed_ok = true;
        break;
      }
      r.notes.push_back(attempt + " left defects (" + join_problems(c) + ")");
    }
    if (!remeshed_ok) r.notes.push_back("kept the surface before remeshing");
  }
  {
    ScopedStage stage(&r.stages, "direction_field");
    embed_direction_field(mesh, used);
    mesh.compute_vertex_normals();
    if (hair_surface) {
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
  }
  mesh.unit = strands.unit;
  if (checked) {
    r.check = std::move(*checked);
  } else {
    ScopedStage stage(&r.stages, "check");
    r.check = final_check(mesh);
  }
  if (!r.check.printable()) {
    r.total_seconds = total.seconds();
    throw NotPrintableError(method + ": the result is not printable after repair: " +
                            join_problems(r.check));
  }
  if (options.measure) {
    ScopedStage stage(&r.stages, "metrics");
    r.fidelity = measure_fidelity(mesh, used, options.fidelity);
  }
  r.total_seconds = total.seconds();
  return mesh;
}

}  // namespace

}  // namespace hairfab
