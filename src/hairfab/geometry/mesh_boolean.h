// Boolean union of two closed solids (CGAL corefinement,
// Polygon_mesh_processing::corefine_and_compute_union): merges the hair and
// the head into one printable solid (hairfab printable --merge-head).
#pragma once

#include "hairfab/core/trimesh.h"

namespace hairfab {

// Union of two closed, outward-oriented, self-intersection-free triangle
// meshes; the result is closed (one shell per connected part of the union).
// When both units are known and differ, `b` is scaled into `a`'s unit.
// Throws InvalidData naming which input ("first"/"second") is not a closed
// solid and why (open, non-manifold, degenerate faces, self-intersecting,
// inward oriented), when the union would be non-manifold (the solids touch
// at an edge or vertex only) or when CGAL's corefinement fails. Attributes
// dropped; unit of `a`.
TriMesh mesh_union(const TriMesh& a, const TriMesh& b);

}  // namespace hairfab
