// Isotropic remeshing with CGAL (Botsch & Kobbelt 2004, as in CGAL's
// Polygon_mesh_processing::isotropic_remeshing); see remesh.h.
//
// Every property the algorithm relies on is checked here first: a valid
// edge- and vertex-manifold, consistently oriented triangle mesh without
// degenerate faces; a violation is reported as InvalidData rather than
// handed to CGAL.
//
// That is not enough: CGAL 5.5's tangential relaxation can read the edge of
// a null halfedge when every face around a moved vertex has become
// degenerate (check_normals in tangential_relaxation.h; the fuzz test hits
// it on coarsened sliver tetrahedra), and no input check rules that state
// out. So CGAL's own assertions stay on in this file (CGAL_DEBUG overrides
// NDEBUG, for the CGAL headers included here only): the out-of-range
// property access throws CGAL::Assertion_exception, reported as
// InvalidData, instead of crashing. Cost: see DISABLED_Benchmark150kTo100k.
#define CGAL_DEBUG 1

#include "hairfab/geometry/remesh.h"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/boost/graph/helpers.h>

#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/cgal_mesh.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using detail::CgalMesh;

// CGAL keeps edges within [4/5, 4/3] of its target and its output's mean
// edge is about 0.9 of it, so it is asked for this much more for the mean
// edge, and the face count, to come out near the request. Measured on
// bumpy spheres with jittered vertices (edge lengths spread as in a
// reconstruction), coarsened and refined up to 20x, 3 iterations: face
// count 0.95-1.00 of the target; but on hair surfaces (alpha wraps and
// Poisson surfaces of 2k-11k strand hairstyles, thin locks and tight
// curvature, where more edges collapse) 0.92-0.94 at 1.10, so the scale is
// 1.06 = 1.10 sqrt(0.93): hair within a few % of the request, spheres
// 1.02-1.08. Meshes whose edges all have one length (a lat-long sphere)
// can land anywhere in CGAL's band: 0.8-1.2.
constexpr double kCgalTargetScale = 1.06;
constexpr std::size_t kMaxFaces = 10'000'000;

// Faces of an equilateral triangulation with edge length l of area a.
double faces_for_edge_length(double area, double l) {
  return area / (std::sqrt(3.0) / 4.0 * l * l);
}

// Throws InvalidData unless CGAL's remeshing can take `mesh` safely.
void check_remeshable(const TriMesh& mesh) {
  mesh.validate();
  if (mesh.faces.empty()) throw InvalidData("remesh_isotropic: the mesh has no faces");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidData("remesh_isotropic: face " + std::to_string(f) +
                        " repeats a vertex (run repair_mesh first)");
  }
  const MeshTopology topo(mesh);
  const std::size_t nm_edges = topo.non_manifold_edges().size();
  const std::size_t nm_vertices = topo.non_manifold_vertices().size();
  const std::size_t flipped = topo.num_inconsistently_oriented_edges();
  if (nm_edges + nm_vertices + flipped > 0)
    throw InvalidData(
        "remesh_isotropic: the mesh is not an oriented 2-manifold (" + std::to_string(nm_edges) +
        " non-manifold edges, " + std::to_string(nm_vertices) + " non-manifold vertices, " +
        std::to_string(flipped) + " inconsistently oriented edges); run repair_mesh first");
}

}  // namespace

void RemeshOptions::validate(const std::string& path) const { validate_fields(*this, path); }

double edge_length_for_faces(double area, std::size_t faces) {
  if (!(area > 0.0) || !std::isfinite(area) || faces == 0) return 0.0;
  // An equilateral triangle of edge L has area sqrt(3)/4 L^2.
  return std::sqrt(4.0 * area / (std::sqrt(3.0) * static_cast<double>(faces)));
}

TriMesh remesh_isotropic(const TriMesh& mesh, const RemeshOptions& options) {
  options.validate();
  check_remeshable(mesh);

  const double area = mesh.area();
  if (!(area > 0.0) || !std::isfinite(area))
    throw InvalidData("remesh_isotropic: the mesh has zero (or non-finite) area");
  double length = options.target_edge_length > 0.0
                      ? options.target_edge_length
                      : edge_length_for_faces(area, options.target_faces);
  // An explicit length could ask for billions of faces: refuse rather than
  // run out of memory.
  const double expected = faces_for_edge_length(area, length);
  if (!(expected <= double(kMaxFaces)))
    throw InvalidArgument("remeshing.target_edge_length",
                          "gives about " + std::to_string(static_cast<long long>(expected)) +
                              " faces on this mesh, more than 10000000");

  std::size_t skipped = 0;
  CgalMesh cm = detail::to_cgal(mesh, &skipped);
  if (skipped > 0 || !CGAL::is_valid_polygon_mesh(cm))
    throw InvalidData("remesh_isotropic: " + std::to_string(skipped) +
                      " faces do not fit a manifold half-edge structure; run repair_mesh first");
  for (auto f : cm.faces())
    if (PMP::is_degenerate_triangle_face(f, cm))
      throw InvalidData("remesh_isotropic: face " + std::to_string(f.idx()) +
                        " is degenerate (zero area); run repair_mesh first");
  PMP::remove_isolated_vertices(cm);

  // Boundary edges are kept in place (protect_constraints): they must be
  // shorter than 4/3 of the target for CGAL, so split long ones first, as
  // CGAL's isotropic_remeshing example does.
  std::vector<CgalMesh::Edge_index> border;
  PMP::border_halfedges(cm.faces(), cm,
                        boost::make_function_output_iterator(
                            [&](CgalMesh::Halfedge_index h) { border.push_back(cm.edge(h)); }));
  if (!border.empty()) PMP::split_long_edges(border, kCgalTargetScale * length, cm);

  try {
    PMP::isotropic_remeshing(cm.faces(), kCgalTargetScale * length, cm,
                             PMP::parameters::number_of_iterations(unsigned(options.iterations))
                                 .number_of_relaxation_steps(unsigned(options.relaxation_steps))
                                 .protect_constraints(!border.empty()));
  } catch (const std::exception& e) {
    throw InvalidData(std::string("remesh_isotropic: CGAL remeshing failed (") + e.what() +
                      "); the mesh is probably too coarse or degenerate for the target");
  }

  TriMesh out = detail::from_cgal(std::move(cm), mesh.unit);
  for (const Vec3f& p : out.positions)
    if (!p.allFinite())
      throw InternalError("remesh_isotropic: CGAL produced a non-finite vertex position");
  return out;
}

}  // namespace hairfab
