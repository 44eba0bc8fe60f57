// Boolean union by CGAL corefinement (Polygon_mesh_processing::
// corefine_and_compute_union); see mesh_boolean.h.
//
// Corefinement requires each input to bound a volume: closed, 2-manifold,
// free of self-intersections and outward oriented. CGAL only asserts this
// in debug builds, so both inputs are checked here in that order (cheap
// topology first, then CGAL's exact self-intersection and orientation
// predicates) and a failure names the input and the reason.
#include "hairfab/geometry/mesh_boolean.h"

#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/boost/graph/helpers.h>

#include <string>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/cgal_mesh.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using detail::CgalMesh;

// The CGAL mesh of `mesh`, scaled by `scale`, or InvalidData naming `which`
// input and why it is not a closed solid.
CgalMesh to_solid(const TriMesh& mesh, const std::string& which, double scale) {
  const std::string prefix = "mesh_union: " + which + " mesh is not a closed solid: ";
  try {
    mesh.validate();
  } catch (const InvalidData& e) {
    throw InvalidData(prefix + e.what());
  }
  if (mesh.faces.empty()) throw InvalidData(prefix + "it has no faces");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidData(prefix + "face " + std::to_string(f) + " repeats a vertex");
  }
  const MeshTopology topo(mesh);
  if (const std::size_t n = topo.num_boundary_edges(); n > 0)
    throw InvalidData(prefix + "it is open (" + std::to_string(n) + " boundary edges)");
  if (const std::size_t n = topo.non_manifold_edges().size(); n > 0)
    throw InvalidData(prefix + std::to_string(n) + " non-manifold edges");
  if (const std::size_t n = topo.non_manifold_vertices().size(); n > 0)
    throw InvalidData(prefix + std::to_string(n) + " non-manifold vertices");
  if (const std::size_t n = topo.num_inconsistently_oriented_edges(); n > 0)
    throw InvalidData(prefix + std::to_string(n) + " inconsistently oriented edges");

  std::size_t skipped = 0;
  CgalMesh m = detail::to_cgal(mesh, &skipped);
  if (skipped > 0 || !CGAL::is_valid_polygon_mesh(m) || !CGAL::is_closed(m))
    throw InvalidData(prefix + "it does not form a closed half-edge mesh");
  if (scale != 1.0)
    for (auto v : m.vertices()) {
      const auto& p = m.point(v);
      m.point(v) = detail::CgalPoint(p.x() * scale, p.y() * scale, p.z() * scale);
    }
  PMP::remove_isolated_vertices(m);
  for (auto f : m.faces())
    if (PMP::is_degenerate_triangle_face(f, m))
      throw InvalidData(prefix + "face " + std::to_string(f.idx()) + " is degenerate (zero area)");
  if (PMP::does_self_intersect(m)) throw InvalidData(prefix + "it intersects itself");
  // Closed and intersection-free: bounding a volume is now about
  // orientation (outer shells outward, cavities inward). CGAL also accepts
  // an all-inward mesh (it bounds the unbounded complement), so the
  // outermost shell is checked to face outward as well.
  if (!PMP::does_bound_a_volume(m) || !PMP::is_outward_oriented(m))
    throw InvalidData(prefix + "it is inward oriented (or its shells are nested inconsistently)");
  return m;
}

}  // namespace

TriMesh mesh_union(const TriMesh& a, const TriMesh& b) {
  // Lengths of b in a's unit when both units are known.
  const double scale = (a.unit != LengthUnit::kUnknown && b.unit != LengthUnit::kUnknown)
                           ? unit_scale(b.unit, a.unit)
                           : 1.0;
  CgalMesh ma = to_solid(a, "first", 1.0);
  CgalMesh mb = to_solid(b, "second", scale);
  CgalMesh out;
  bool ok = false;
  try {
    ok = PMP::corefine_and_compute_union(ma, mb, out,
                                         PMP::parameters::throw_on_self_intersection(true),
                                         PMP::parameters::throw_on_self_intersection(true));
  } catch (const PMP::Corefinement::Self_intersection_exception&) {
    throw InvalidData("mesh_union: CGAL corefinement found a self-intersection in an input");
  } catch (const std::exception& e) {
    throw InvalidData(std::string("mesh_union: CGAL corefinement failed: ") + e.what());
  }
  if (!ok)
    throw InvalidData(
        "mesh_union: the union is not 2-manifold (the solids touch along an edge or at a "
        "vertex); move one slightly");
  // Intersection points are constructed in double; rounded to float a
  // sliver next to an intersection curve can lose its area.
  if (detail::round_points_to_float(out) > 0) {
    bool degenerate = false;
    for (auto f : out.faces()) degenerate = degenerate || PMP::is_degenerate_triangle_face(f, out);
    if (degenerate) {
      try {
        PMP::remove_degenerate_faces(out);
      } catch (const std::exception&) {
        // Left as is: check_printability reports the degenerate faces.
      }
      out.collect_garbage();
    }
  }
  return detail::from_cgal(std::move(out), a.unit);
}

}  // namespace hairfab
