// Strands as a NumPy array file (.npy, format versions 1.0, 2.0 and 3.0 of
// numpy.lib.format): magic "\x93NUMPY", major and minor version bytes, a
// little-endian header length (uint16 for 1.x, uint32 for 2.x/3.x), a Python
// dict literal {'descr': ..., 'fortran_order': ..., 'shape': (...)} padded
// with spaces and ended by '\n', then the raw array.
//
// The array has shape (#S, #P, 3): #S strands of #P points each (all strands
// the same length), x y z innermost. No unit is stored (unit = kUnknown) and
// no attributes.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "hairfab/core/strands.h"

namespace hairfab::io {

// Parses a .npy holding a C-order '<f4' (or '<f8', converted to float) array
// of shape (#S, #P, 3) into #S strands of #P points. `source` names the file
// in errors. Throws IoError (source, byte offset, what was expected) on an
// empty input, a bad magic or version, a malformed header dict, another
// dtype, fortran_order True, another shape (#P = 0 with #S > 0 included),
// truncated data, NaN/Inf points (naming strand and point) and trailing bytes.
// An (N, 3) array (a point list, as trimesh writes) is refused unless
// points_per_strand > 0: then consecutive groups of that many points form the
// strands, and N must be a multiple of it (IoError naming N otherwise).
Strands parse_npy_strands(std::span<const char> bytes, const std::string& source,
                          std::size_t points_per_strand = 0);

// The exact bytes of a version-1.0 .npy with a '<f4' C-order array of shape
// (#S, #P, 3), header padded to 64 bytes as numpy does. No strands give shape
// (0, 0, 3). Attributes and unit are dropped. Throws InvalidData naming the
// first strand whose point count differs from strand 0's.
std::string serialize_npy_strands(const Strands& strands);

}  // namespace hairfab::io
