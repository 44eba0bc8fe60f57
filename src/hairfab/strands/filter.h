// Filtering strands by a per-strand measure (hairutil's "filter" command):
// keep the strands whose key lies in [min, max] (or drop them, with invert).
// Measures come from measure_strand() (strand_stats.h): lengths in strand
// units, curvature in 1/unit, angles in degrees.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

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

template <>
struct EnumNames<FilterKey> {
  static constexpr std::array<std::pair<FilterKey, std::string_view>, 9> kNames{{
      {FilterKey::kLength, "length"},
      {FilterKey::kNumPoints, "num_points"},
      {FilterKey::kNumSegments, "num_segments"},
      {FilterKey::kMeanCurvature, "mean_curvature"},
      {FilterKey::kMaxCurvature, "max_curvature"},
      {FilterKey::kMaxTurningAngle, "max_turning_angle"},
      {FilterKey::kTurningAngleSum, "turning_angle_sum"},
      {FilterKey::kMinSegmentLength, "min_segment_length"},
      {FilterKey::kMaxSegmentLength, "max_segment_length"},
  }};
};

// The names above ("length", "num_points", ...); parse_filter_key is nullopt
// for any other name.
std::string_view filter_key_name(FilterKey key);
std::optional<FilterKey> parse_filter_key(std::string_view name);

struct FilterOptions {
  FilterKey key = FilterKey::kLength;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool invert = false;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("key", s.key, {.help = "the per-strand measure compared", .flag = "key"});
    v("min", s.min,
      {.allow_infinite = true, .help = "inclusive lower bound (-inf: none)", .flag = "min"});
    v("max", s.max,
      {.allow_infinite = true, .help = "inclusive upper bound (inf: none)", .flag = "max"});
    v("invert", s.invert, {.help = "drop the strands in range instead", .flag = "invert"});
  }
  // Numbers (infinite bounds allowed) with min <= max.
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

// Per strand: whether it has two distinct points. The others (single
// points, zero-length strands) carry no direction for clustering,
// calibration, alpha shapes or a surface; the printable reconstructions
// drop them.
std::vector<bool> strands_with_extent(const Strands& strands);

}  // namespace hairfab
