// USC-HairSalon strand files (.data), the format of the USC-HairSalon
// database (Hu et al. 2015, "Single-View Hair Modeling Using a Hairstyle
// Database"). Little-endian:
//
//   int32 num_strands
//   per strand: int32 num_points, then num_points x float32[3] (x, y, z)
//
// Coordinates are in centimetres. Real files contain strands with a single
// point (a root without hair) and some with none; both are kept.
#pragma once

#include <span>
#include <string>

#include "hairfab/core/strands.h"

namespace hairfab::io {

// Parses the bytes of a .data file. Returns #S strands, #P points, unit =
// kCentimeter, no attributes. `source` names the file in error messages.
// Throws IoError (source, byte offset, what was expected) on an empty input,
// a negative count, a count larger than the remaining bytes allow, NaN/Inf
// coordinates (naming the strand and point) and trailing bytes.
Strands parse_usc_data(std::span<const char> bytes, const std::string& source);

// The exact bytes of a .data file holding `strands`. Points are converted from
// strands.unit to centimetres when the unit is known (written unchanged when
// kUnknown). Attributes are dropped: the format has none. Throws InvalidData
// when a count does not fit in int32.
std::string serialize_usc_data(const Strands& strands);

}  // namespace hairfab::io
