// Filtering strands by a per-strand measure (hairutil's "filter" command):
// keep the strands whose key lies in [min, max] (or drop them, with invert).
// Measures come from measure_strand() (strand_stats.h): lengths in strand
// units, curvature in 1/unit, angles in degrees.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "hairfab/core/strands.h"

namespace hairfab {

enum class FilterKey {
  kLength,            // arc length
  kNumPoints,         // points in the strand
  kNumSegments,       // points - 1
  kMeanCurvature,     // mean discrete curvature, 1/unit
  kMaxCurvature,      // max discrete curvature, 1/unit
  kMaxTurningAngle,   // max turning angle between consecutive segments, degrees
  kTurningAngleSum,   // total turning, degrees
  kMinSegmentLength,  // shortest segment
  kMaxSegmentLength,  // longest segment
};

// "length", "num_points", "num_segments", "mean_curvature", "max_curvature",
// "max_turning_angle", "turning_angle_sum", "min_segment_length",
// "max_segment_length".
std::string_view filter_key_name(FilterKey key);
std::optional<FilterKey> parse_filter_key(std::string_view name);

struct FilterOptions {
  FilterKey key = FilterKey::kLength;                     // the measure compared
  double min = -std::numeric_limits<double>::infinity();  // inclusive lower bound
  double max = std::numeric_limits<double>::infinity();   // inclusive upper bound, >= min
  bool invert = false;                                    // drop the strands in range instead

  void validate() const;
};

struct FilterResult {
  Strands strands;                  // the kept strands, original order, attributes follow
  std::vector<std::uint32_t> kept;  // indices of kept input strands, ascending
  std::size_t num_kept = 0;
  std::size_t num_dropped = 0;
};

// Value of `key` for every strand (#S, in parallel).
std::vector<double> strand_key_values(const Strands& strands, FilterKey key);

FilterResult filter_strands(const Strands& strands, const FilterOptions& options);

}  // namespace hairfab
