// STL (stereolithography) triangle soups, ascii and binary.
//
// Binary: 80-byte header, uint32 triangle count n, then n records of 50 bytes
// (float normal[3], float vertex[3][3], uint16 attribute), little endian.
// Ascii: "solid name" / "facet normal nx ny nz" / "outer loop" / 3 x "vertex
// x y z" / "endloop" / "endfacet" ... "endsolid name".
//
// Detection: a file is binary exactly when its size is 84 + 50 n for the n
// stored at byte 80. Many binary exporters start the header with "solid" too,
// so the first word alone cannot decide; an ascii file whose size happens to
// match would need bytes 80..83 to spell exactly its facet count.
//
// STL stores every triangle with its own three corners; parse_stl merges
// corners with exactly the same position (bit-identical coordinates, -0 and
// +0 treated as equal) so that the mesh is indexed and its topology usable.
// Vertices are numbered in order of first appearance. Facet normals and the
// attribute word are ignored (TriMesh has per-vertex normals only). STL has
// no unit field; slicers assume millimetres.
#pragma once

#include <span>
#include <string>

#include "hairfab/core/trimesh.h"

namespace hairfab::io {

// Throws IoError naming `source` and the byte offset (binary) or line
// (ascii): truncated or oversized binary files, malformed ascii records,
// NaN/Inf coordinates.
TriMesh parse_stl(std::span<const char> bytes, const std::string& source);

// Binary (the default elsewhere) or ascii STL of the mesh's faces. Facet
// normals are the unit face normals (0 0 0 for degenerate triangles).
// Coordinates round-trip exactly (raw floats in binary, the shortest exact
// decimal in ascii). Throws InvalidData when the mesh does not validate or
// has more than 2^32 - 1 faces (binary).
std::string serialize_stl(const TriMesh& mesh, bool ascii);

}  // namespace hairfab::io
