// Printability checks; see printability.h for the rules.
#include "hairfab/geometry/printability.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/self_intersections.h"
#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

struct Tri {
  std::array<Vec3d, 3> p;
  Vec3d n;  // unit normal
};

void add_problems(std::vector<std::string>& problems, const std::string& what,
                  const std::vector<std::uint32_t>& items, std::size_t max_reported) {
  for (std::size_t i = 0; i < items.size() && i < max_reported; ++i)
    problems.push_back(what + " " + std::to_string(items[i]));
}

template <typename... Args>
std::string printf_string(const char* fmt, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// Wall thickness at print size (see PrintabilityOptions::print_height_mm):
// one inward ray per non-degenerate face, from its centroid, skipping the
// face itself; the first hit is the opposite wall. Rays are cast in mesh
// units (Embree is single precision) and scaled to millimetres.
void check_thickness(const TriMesh& mesh, const std::vector<Tri>& tris,
                     const std::vector<char>& degenerate, const PrintabilityOptions& options,
                     PrintabilityReport& r) {
  r.thickness_checked = true;
  const auto [lo, hi] = mesh.bounds();
  const double height = static_cast<double>(hi.y()) - static_cast<double>(lo.y());
  if (mesh.faces.empty() || !(height > 0.0)) {
    r.thick_enough = false;
    r.thin_fraction = 1.0;
    if (!mesh.faces.empty())
      r.problems.push_back(printf_string(
          "mesh has zero height (y extent): cannot scale it to %g mm", options.print_height_mm));
    return;
  }
  const double scale = options.print_height_mm / height;
  r.mm_per_unit = scale;

  const std::size_t nf = mesh.faces.size();
  // Thickness in mm per face; NaN: degenerate (not measured), +inf: no hit.
  std::vector<double> thickness(nf, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> area(nf, 0.0);
  const RayCaster caster(mesh);
  const float t_min = static_cast<float>(1e-6 * (hi - lo).cast<double>().norm());
  parallel_for(0, nf, [&](std::size_t f) {
    if (degenerate[f]) return;
    const Tri& t = tris[f];
    area[f] = 0.5 * (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).norm();
    const Vec3d c = (t.p[0] + t.p[1] + t.p[2]) / 3.0;
    const auto hit = caster.intersect(c.cast<float>(), (-t.n).cast<float>(), t_min,
                                      std::numeric_limits<float>::infinity(),
                                      static_cast<std::uint32_t>(f));
    thickness[f] = hit ? static_cast<double>(hit->distance) * scale
                       : std::numeric_limits<double>::infinity();
  }, 256);

  double total = 0.0, thin = 0.0, unmeasured = 0.0;
  double thinnest = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < nf; ++f) {
    if (std::isnan(thickness[f])) continue;
    total += area[f];
    if (std::isinf(thickness[f])) {
      unmeasured += area[f];
      thin += area[f];
      continue;
    }
    thinnest = std::min(thinnest, thickness[f]);
    if (thickness[f] < options.min_wall_mm) thin += area[f];
  }
  r.thin_fraction = total > 0.0 ? thin / total : 1.0;
  r.unmeasured_fraction = total > 0.0 ? unmeasured / total : 0.0;
  r.min_thickness_mm = std::isfinite(thinnest) ? thinnest : 0.0;
  r.thick_enough = total > 0.0 && r.thin_fraction <= options.max_thin_fraction;
  if (!r.thick_enough)
    r.problems.push_back(printf_string(
        "%.1f%% of the surface is thinner than %g mm at %g mm height (thinnest %.3g mm)",
        100.0 * r.thin_fraction, options.min_wall_mm, options.print_height_mm,
        r.min_thickness_mm));
  if (unmeasured > 0.0)
    r.problems.push_back(printf_string(
        "%.1f%% of the surface has no wall behind it (inward rays escape: open or inside-out "
        "parts), counted as thin",
        100.0 * r.unmeasured_fraction));
}

}  // namespace

void PrintabilityOptions::validate(const std::string& path) const { validate_fields(*this, path); }

bool PrintabilityReport::printable() const {
  return closed && edge_manifold && vertex_manifold && oriented && positive_volume &&
         no_self_intersections && no_degenerate_faces && shells > 0 &&
         (!single_shell_required || shells == 1) && (!thickness_checked || thick_enough);
}

std::vector<std::uint32_t> degenerate_faces(const TriMesh& mesh, double degenerate_area) {
  const auto [lo, hi] = mesh.bounds();
  const double diag = (hi - lo).cast<double>().norm();
  const double area_tol = degenerate_area * diag * diag;
  std::vector<char> degenerate(mesh.faces.size(), 0);
  parallel_for(0, mesh.faces.size(), [&](std::size_t f) {
    const Face& face = mesh.faces[f];
    const Vec3d a = mesh.positions[face[0]].cast<double>(), b = mesh.positions[face[1]].cast<double>(),
                c = mesh.positions[face[2]].cast<double>();
    const double a2 = (b - a).cross(c - a).norm();
    degenerate[f] = face[0] == face[1] || face[1] == face[2] || face[0] == face[2] || 0.5 * a2 <= area_tol ||
                    a2 == 0.0;
  });
  std::vector<std::uint32_t> out;
  for (std::size_t f = 0; f < degenerate.size(); ++f)
    if (degenerate[f]) out.push_back(static_cast<std::uint32_t>(f));
  return out;
}

PrintabilityReport check_printability(const TriMesh& mesh, const PrintabilityOptions& options) {
  options.validate();
  mesh.validate();
  PrintabilityReport r;
  const std::size_t max_rep = options.max_reported;
  const MeshTopology topo(mesh);

  r.boundary_edges = topo.num_boundary_edges();
  const std::vector<std::uint32_t> nm_edges = topo.non_manifold_edges();
  const std::vector<std::uint32_t> nm_vertices = topo.non_manifold_vertices();
  r.non_manifold_edges = nm_edges.size();
  r.non_manifold_vertices = nm_vertices.size();
  r.inconsistent_edges = topo.num_inconsistently_oriented_edges();
  topo.face_components(&r.shells);
  r.single_shell_required = options.single_shell;
  r.volume = mesh.signed_volume();
  r.area = mesh.area();

  r.closed = r.boundary_edges == 0;
  r.edge_manifold = r.non_manifold_edges == 0;
  r.vertex_manifold = r.non_manifold_vertices == 0;
  r.oriented = r.inconsistent_edges == 0;
  r.positive_volume = r.volume > 0.0;

  if (mesh.faces.empty()) r.problems.push_back("mesh has no faces");
  if (options.single_shell && r.shells > 1)
    r.problems.push_back(std::to_string(r.shells) +
                         " shells, one required (a floating piece falls off the print)");
  if (!r.closed)
    r.problems.push_back(std::to_string(r.boundary_edges) + " boundary edges (mesh not closed)");
  add_problems(r.problems, "non-manifold edge", nm_edges, max_rep);
  add_problems(r.problems, "non-manifold vertex", nm_vertices, max_rep);
  if (!r.oriented)
    r.problems.push_back(std::to_string(r.inconsistent_edges) +
                         " inconsistently oriented edges");
  if (!r.positive_volume)
    r.problems.push_back("signed volume " + std::to_string(r.volume) +
                         " is not positive (inside out or open)");

  // Geometry in double.
  const std::size_t nf = mesh.faces.size();
  std::vector<Tri> tris(nf);
  parallel_for(0, nf, [&](std::size_t f) {
    const Face& face = mesh.faces[f];
    Tri& t = tris[f];
    for (int k = 0; k < 3; ++k) t.p[k] = mesh.positions[face[k]].cast<double>();
    const Vec3d n = (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]);
    const double a2 = n.norm();
    t.n = a2 > 0 ? Vec3d(n / a2) : Vec3d::Zero();
  });
  const std::vector<std::uint32_t> degenerate_list = degenerate_faces(mesh, options.degenerate_area);
  std::vector<char> degenerate(nf, 0);  // per face, for the tests below
  for (const std::uint32_t f : degenerate_list) degenerate[f] = 1;
  r.degenerate_faces = degenerate_list.size();
  r.no_degenerate_faces = degenerate_list.empty();
  add_problems(r.problems, "degenerate face", degenerate_list, max_rep);

  r.no_self_intersections = true;
  if (options.check_self_intersections && nf > 1) {
    // The one definition (geometry/self_intersections.h); faces degenerate
    // by the area rule above are reported as such and left out.
    const SelfIntersections si = self_intersections(mesh, degenerate, max_rep);
    r.self_intersecting_pairs = si.count;
    r.no_self_intersections = !si.any();
    r.self_intersecting_faces.assign(
        si.faces.begin(),
        si.faces.begin() + std::min(si.faces.size(), kMaxListedIntersectingFaces));
    if (!r.no_self_intersections)
      r.problems.push_back(std::to_string(r.self_intersecting_pairs) +
                           " self-intersecting face pairs");
    for (const auto& [fa, fb] : si.pairs)
      r.problems.push_back("faces " + std::to_string(fa) + " and " + std::to_string(fb) +
                           " intersect");
  }

  r.thick_enough = true;  // unless checked
  if (options.print_height_mm > 0.0) check_thickness(mesh, tris, degenerate, options, r);
  return r;
}

}  // namespace hairfab
