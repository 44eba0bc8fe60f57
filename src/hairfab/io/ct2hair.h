// CT2Hair strand files (.bin), Shen et al. 2023, "CT2Hair: High-Fidelity 3D
// Hair Modeling using Computed Tomography" (github.com/facebookresearch/
// CT2Hair, CT2Hair/datautils/datautils.py: load_bin_strands,
// save_bin_strands, save_color_strands). Little-endian:
//
//   int32 num_strands
//   per strand: int32 num_points, then per point 7 x float32:
//     x, y, z      position, millimetres (CT scans; the Bangs capture spans
//                  about 24 cm in these numbers)
//     a, b, c      the point's unit tangent (save_bin_strands, zeros when it
//                  has none) or an RGB color (save_color_strands)
//     label        always written as 0 by CT2Hair
//
// Mapping: unit = kMillimeter. The (a, b, c) triples become `colors` only
// when every value in the file lies in [0, 1] and at least one is non-zero
// (all zeros means "no tangents"; a tangent field has negative components
// somewhere). Otherwise they are dropped, like the labels; pass `extras` to
// keep them. So colors survive a round trip when they lie in [0, 1] and are
// not all black; thickness, transparency and root UVs are not stored.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "hairfab/core/strands.h"

namespace hairfab::io {

// The per-point floats of a .bin that Strands has no place for.
struct Ct2HairExtras {
  std::vector<Vec3f> vectors;  // #P (a, b, c) triples: tangents or colors
  std::vector<float> labels;   // #P seventh floats
};

// Parses the bytes of a .bin file into #S strands, #P points (strands with 0
// or 1 point are kept). `source` names the file in errors. Throws IoError
// (source, byte offset, what was expected) on an empty input, a negative
// count, a count larger than the remaining bytes allow, NaN/Inf positions
// (naming strand and point) and trailing bytes.
Strands parse_ct2hair(std::span<const char> bytes, const std::string& source,
                      Ct2HairExtras* extras = nullptr);

// The exact bytes of a .bin: positions converted from strands.unit to
// millimetres when the unit is known, then colors (or 0, 0, 0) and label 0.
// Throws InvalidData when a count does not fit in int32.
std::string serialize_ct2hair(const Strands& strands);

}  // namespace hairfab::io
