// Point lists without strand structure: a PLY with a plain vertex element, an
// OBJ with only `v` lines, an (N, 3) .npy array, as trimesh and most point
// cloud tools write reconstructed hair. They read as strands only when the
// caller says how many consecutive points form one strand (the CLI's
// --points-per-strand, StrandReadOptions::points_per_strand); without that
// the readers keep refusing such files, since guessing would silently
// produce wrong strands.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hairfab::io {

// The CSR offsets that cut num_points consecutive points into strands of
// points_per_strand points each (strand s owns points [s N, (s + 1) N)):
// num_points / N + 1 entries. Throws IoError naming `source` and the count
// when num_points is not a multiple of points_per_strand, InternalError when
// points_per_strand is 0 (callers check for "no point list" first).
std::vector<std::uint32_t> point_list_offsets(std::size_t num_points, std::size_t points_per_strand,
                                              const std::string& source);

}  // namespace hairfab::io
