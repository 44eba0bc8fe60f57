#include "hairfab/io/point_list.h"

#include "hairfab/util/error.h"

namespace hairfab::io {

std::vector<std::uint32_t> point_list_offsets(std::size_t num_points, std::size_t points_per_strand,
                                              const std::string& source) {
  if (points_per_strand == 0) throw InternalError("point_list_offsets: points_per_strand is 0");
  if (num_points % points_per_strand != 0)
    throw IoError(source, "the file holds " + std::to_string(num_points) +
                              " points without strand structure, not a multiple of " +
                              std::to_string(points_per_strand) + " points per strand");
  std::vector<std::uint32_t> offsets;
  offsets.reserve(num_points / points_per_strand + 1);
  for (std::size_t at = 0; at <= num_points; at += points_per_strand)
    offsets.push_back(static_cast<std::uint32_t>(at));
  return offsets;
}

}  // namespace hairfab::io
