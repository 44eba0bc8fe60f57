// Alpha wrapping of a triangle mesh (CGAL 3D alpha wrapping with an offset,
// Portaneri et al., ACM TOG 41(4), 2022): the last-resort repair of a
// surface that local repair could not make printable (a reconstruction with
// non-manifold or self-intersecting parts). The result is watertight,
// 2-manifold, free of self-intersections and outward oriented by
// construction; it follows the input within about offset, and gaps or
// cavities narrower than about alpha are closed.
#pragma once

#include "hairfab/core/trimesh.h"

namespace hairfab {

// alpha, offset in mesh units, both finite and > 0; alpha >= offset is
// usual. The input may be any triangle soup (non-manifold, open,
// self-intersecting). Throws InvalidArgument for bad parameters and
// InvalidData for an empty or invalid mesh. Attributes are dropped; unit kept.
TriMesh wrap_mesh(const TriMesh& mesh, double alpha, double offset);

}  // namespace hairfab
