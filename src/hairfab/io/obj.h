// Wavefront OBJ: triangle meshes (`f` records) and hair strands as polylines
// (`l` records), e.g. sintel_head.obj and wig_head.obj (Blender exports).
//
// Records read:
//   v x y z [w]             vertex (w ignored)
//   v x y z r g b           vertex with color (the common extension; kept only
//                           when every vertex has one)
//   vn x y z                normal; a mesh gets per-vertex normals when every
//                           face corner names one (the first seen per vertex wins)
//   vt u [v [w]]            texture coordinate (indices checked, values ignored)
//   f a b c ...             face: v, v/vt, v//vn or v/vt/vn corners, 1-based or
//                           negative (relative) indices; polygons fan-triangulated
//   l a b ...               polyline of >= 2 vertices (v or v/vt corners)
//   # hairfab unit=cm       the length unit (written by hairfab)
// Everything else (o, g, s, usemtl, mtllib, p, comments) is ignored. Indices
// must refer to vertices defined earlier in the file (as the spec says), so
// every error names its line.
//
// Written: "v" lines with the shortest decimal that reads back to the same
// float (std::to_chars: at most 9 significant digits), so text round trips
// are exact; colors as "v x y z r g b"; mesh normals as "vn" referenced by
// "f a//a ..."; strands as one "l" record per strand. Mesh directions,
// hair mask and scalars, and strand thickness/transparency/root UVs have no
// OBJ form and are dropped.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"

namespace hairfab::io {

// Strands from the `l` records: each record is one strand whose points are
// copies of the referenced vertices (vertices used by no record are
// ignored). A record that starts at the vertex where the previous one ended
// continues that strand, so exporters that write one `l` per segment (as
// Blender does for curves turned into edges) give whole strands. Throws
// IoError (source, line, reason) on malformed records, indices out of range,
// NaN/Inf coordinates, or vertices without any `l` record. A file of `v`
// lines only (a point list) is read when points_per_strand > 0: consecutive
// groups of that many vertices form the strands (IoError naming the vertex
// count when it is not a multiple; a file with `f` records stays an error).
Strands parse_obj_strands(std::span<const char> bytes, const std::string& source,
                          std::size_t points_per_strand = 0);

// "v" lines then one "l" per strand. Throws InvalidData when the strands do
// not validate or a strand has fewer than 2 points (an OBJ polyline needs 2).
std::string serialize_obj_strands(const Strands& strands);

// A triangle mesh from the v/vn/f records (see above). Throws IoError
// (source, line, reason) on malformed records, faces with fewer than 3
// corners, indices out of range, NaN/Inf coordinates.
TriMesh parse_obj_mesh(std::span<const char> bytes, const std::string& source);

// "v" (+ colors), "vn" when the mesh has normals, "f" records. Throws
// InvalidData when the mesh does not validate.
std::string serialize_obj_mesh(const TriMesh& mesh);

// True when some line is an `f` record (the file is a mesh, not strands).
bool obj_has_faces(std::span<const char> bytes);

}  // namespace hairfab::io
