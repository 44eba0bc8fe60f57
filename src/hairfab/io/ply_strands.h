// Strands in PLY, in the layout of the hairutil tool (kenshi84/hairutil,
// written with hapPLY), e.g. Bangs_100_ascii.ply / Bangs_100_binary.ply:
//
//   element vertex #P   float x y z
//                       [uchar red green blue]   per-point color, optional
//                       [float thickness]        per-point diameter, optional
//                       [float transparency]     optional (hairfab extension)
//   element strand #S   ushort nsegs             points of the strand - 1
//                       [float root_u root_v]    optional (hairfab extension)
//   element edge #P-#S  int vertex1 vertex2      consecutive points of a strand
//
// Reading also accepts: float/double colors in [0, 1] and ushort colors;
// "radius" instead of "thickness" (doubled into a diameter); hairutil's uchar
// "alpha" as transparency (alpha / 255, hairutil's own mapping); any numeric
// type for x y z; files without a strand element, whose strands are then
// rebuilt from the edge element (chains of vertex1 -> vertex2).
//
// Writing: the layout above (binary little endian or ascii), so hairutil and
// hapPLY read our files. Colors are QUANTIZED to uchar (round(c * 255)); all
// other floats round-trip exactly (raw bits in binary, shortest exact decimal
// in ascii). nsegs is written as uint instead of ushort when a strand has
// more than 65536 points (hairutil cannot read that). The length unit is kept
// in a comment "hairfab unit=cm".
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "hairfab/core/strands.h"

namespace hairfab::io {

// Parses a PLY strand file held in `bytes`; `source` names it in errors.
// Throws IoError (source, byte offset or line, reason) on malformed input:
// bad header, truncated data, nsegs not summing to the vertex count, edge
// indices out of range or branching, NaN/Inf coordinates. A file with a
// vertex element but no strand or edge element (a point list, as trimesh
// writes) is read when points_per_strand > 0: consecutive groups of that many
// vertices form the strands (IoError naming the vertex count when it is not a
// multiple; a file with a face element, a mesh, stays an error).
Strands parse_ply_strands(std::span<const char> bytes, const std::string& source,
                          std::size_t points_per_strand = 0);

// The bytes of a PLY strand file (binary little endian unless ascii).
// Throws InvalidData when the strands do not validate or a strand is empty
// (nsegs cannot express zero points).
std::string serialize_ply_strands(const Strands& strands, bool ascii);

}  // namespace hairfab::io
