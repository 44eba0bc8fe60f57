// Triangle meshes in PLY.
//
// Read (vertex element):
//   x y z                       positions, float or double (any numeric type)
//   nx ny nz                    normals, optional
//   red green blue [alpha]      colors: uchar/ushort scaled to [0, 1], or float
//                               in [0, 1]; alpha is dropped
//   dx dy dz  (or tx ty tz)     hair direction field (hairfab), optional
//   hair_mask                   optional
//   any other numeric scalar    kept in TriMesh::scalars under its name (as
//                               float), e.g. Bangs_head.ply's "s" and "t"
// Read (face element): list property vertex_indices (or vertex_index), any
// integer count and index types; polygons are fan-triangulated (v0, vi, vi+1).
// Other elements (edges, tristrips, materials) are ignored.
//
// Written: binary little endian (or ascii), vertex x y z [nx ny nz]
// [red green blue as uchar] [dx dy dz] [hair_mask] [scalars, float], face
// "list uchar int vertex_indices". Colors are QUANTIZED to uchar
// (round(c * 255)), the common convention of MeshLab, Blender and trimesh;
// every float attribute round-trips exactly (raw bits in binary, shortest
// exact decimal in ascii). The length unit is kept as "comment hairfab unit=mm".
#pragma once

#include <span>
#include <string>

#include "hairfab/core/trimesh.h"

namespace hairfab::io {

// Parses a PLY mesh held in `bytes`; `source` names it in errors. Throws
// IoError (source, byte offset or line, reason): malformed or truncated
// file, no vertex element or x/y/z, NaN/Inf positions, face with fewer than
// 3 corners or an index outside [0, #V).
TriMesh parse_ply_mesh(std::span<const char> bytes, const std::string& source);

// The bytes of a PLY mesh (binary little endian unless ascii). Throws
// InvalidData when the mesh does not validate or a scalar's name is not a
// single word or collides with a standard property.
std::string serialize_ply_mesh(const TriMesh& mesh, bool ascii);

// True when the header declares a "face" element with at least one row (the
// file is a mesh rather than strands). Reads only the header; throws
// IoError when it is malformed.
bool ply_has_faces(std::span<const char> bytes, const std::string& source);

}  // namespace hairfab::io
