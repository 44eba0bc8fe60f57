// cyHair strand files (.hair), Cem Yuksel's format
// (www.cemyuksel.com/research/hairmodels, cyHairFile.h). Little-endian:
//
//   128-byte header
//     char[4]   "HAIR"
//     uint32    hair count (#S)
//     uint32    point count (#P)
//     uint32    arrays present: bit0 segments, bit1 points, bit2 thickness,
//               bit3 transparency, bit4 colors
//     uint32    default segment count (used when there is no segments array)
//     float32   default thickness, default transparency, default color[3]
//     char[88]  info (free text)
//   then, in this order, each array that is present:
//     uint16[#S]     segments per hair (points = segments + 1)
//     float32[#P][3] points
//     float32[#P]    thickness
//     float32[#P]    transparency
//     float32[#P][3] color (RGB)
//
// The format carries no unit (unit = kUnknown on read, no conversion on write).
//
// Absent attribute arrays: cyHairFile's own defaults are thickness 1,
// transparency 0, color (1, 1, 1) and mean "nothing was set", so an absent
// array whose header default equals that library default leaves the attribute
// empty. A header default that differs was chosen by the author of the file
// and is filled into every point.
#pragma once

#include <span>
#include <string>

#include "hairfab/core/strands.h"

namespace hairfab::io {

// Parses the bytes of a .hair file into #S strands with #P points and the
// attributes the file carries (see above). `source` names the file in errors.
// Throws IoError (source, byte offset, what was expected) on an empty input, a
// wrong signature, unknown array bits, a missing point array, counts that the
// file size cannot hold, segments that do not add up to the point count,
// NaN/Inf points (naming strand and point), non-finite or negative attribute
// values and trailing bytes.
Strands parse_cyhair(std::span<const char> bytes, const std::string& source);

// The exact bytes of a .hair file: header with cyHairFile's defaults and empty
// info, then segments, points and each attribute array the strands have.
// Throws InvalidData for a strand with no points or more than 65536 points
// (segments are uint16) and for attribute arrays of the wrong size.
std::string serialize_cyhair(const Strands& strands);

}  // namespace hairfab::io
