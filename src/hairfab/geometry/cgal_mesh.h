// Internal (not installed API): conversions between TriMesh and CGAL's
// Surface_mesh with the Epick kernel, shared by the CGAL-based algorithms of
// the geometry and printable layers. Include only from .cpp files: CGAL
// headers are heavy.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab::detail {

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = CgalKernel::Point_3;
using CgalMesh = CGAL::Surface_mesh<CgalPoint>;

// Positions and faces only (attributes are dropped). Faces that CGAL's
// halfedge structure cannot hold (non-manifold configurations) are skipped;
// the number skipped goes to *skipped when given.
inline CgalMesh to_cgal(const TriMesh& mesh, std::size_t* skipped = nullptr) {
  CgalMesh out;
  out.reserve(mesh.num_vertices(), 3 * mesh.num_faces() / 2, mesh.num_faces());
  std::vector<CgalMesh::Vertex_index> v;
  v.reserve(mesh.num_vertices());
  for (const Vec3f& p : mesh.positions) v.push_back(out.add_vertex(CgalPoint(p.x(), p.y(), p.z())));
  std::size_t bad = 0;
  for (const Face& f : mesh.faces)
    if (out.add_face(v[f[0]], v[f[1]], v[f[2]]) == CgalMesh::null_face()) ++bad;
  if (skipped) *skipped = bad;
  return out;
}

// Rounds every point to float precision, as from_cgal will store it, so
// that checks on the CGAL mesh (degenerate faces, self-intersections) see
// the geometry the TriMesh gets. Constructed points (corefinement
// intersections, remeshing midpoints) are doubles; rounding them can
// collapse a sliver. Returns the number of points that moved.
inline std::size_t round_points_to_float(CgalMesh& mesh) {
  std::size_t moved = 0;
  for (auto v : mesh.vertices()) {
    const CgalPoint& p = mesh.point(v);
    const CgalPoint q(double(float(p.x())), double(float(p.y())), double(float(p.z())));
    if (q != p) {
      mesh.point(v) = q;
      ++moved;
    }
  }
  return moved;
}

// Positions and faces of a triangle Surface_mesh (garbage collected first);
// the unit is the caller's.
inline TriMesh from_cgal(CgalMesh mesh, LengthUnit unit) {
  mesh.collect_garbage();
  TriMesh out;
  out.unit = unit;
  out.positions.reserve(mesh.number_of_vertices());
  for (auto vi : mesh.vertices()) {
    const CgalPoint& p = mesh.point(vi);
    out.positions.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  }
  out.faces.reserve(mesh.number_of_faces());
  for (auto fi : mesh.faces()) {
    Face f{};
    int k = 0;
    for (auto vi : CGAL::vertices_around_face(mesh.halfedge(fi), mesh)) {
      if (k < 3) f[k] = std::uint32_t(vi.idx());
      ++k;
    }
    if (k == 3) out.faces.push_back(f);
  }
  return out;
}

}  // namespace hairfab::detail
