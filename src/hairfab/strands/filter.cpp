#include "hairfab/strands/filter.h"

#include <array>
#include <cmath>
#include <utility>

#include "hairfab/strands/strand_stats.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

double key_value(const StrandMeasures& m, FilterKey key) {
  switch (key) {
    case FilterKey::kLength:
      return m.length;
    case FilterKey::kNumPoints:
      return static_cast<double>(m.num_points);
    case FilterKey::kNumSegments:
      return static_cast<double>(m.num_segments);
    case FilterKey::kMeanCurvature:
      return m.mean_curvature;
    case FilterKey::kMaxCurvature:
      return m.max_curvature;
    case FilterKey::kMaxTurningAngle:
      return m.max_turning_angle;
    case FilterKey::kTurningAngleSum:
      return m.turning_angle_sum;
    case FilterKey::kMinSegmentLength:
      return m.min_segment_length;
    case FilterKey::kMaxSegmentLength:
      return m.max_segment_length;
  }
  return 0;
}

}  // namespace

std::string_view filter_key_name(FilterKey key) {
  return enum_name(key);
}

std::optional<FilterKey> parse_filter_key(std::string_view name) {
  return parse_enum<FilterKey>(name);
}

void FilterOptions::validate() const {
  validate_fields(*this, "filter");
  if (min > max)
    throw InvalidArgument("filter.max",
                          "must be >= filter.min (" + detail::format_number(min) + "), got " +
                              detail::format_number(max),
                          InvalidArgument::kSentence);
}

std::vector<double> strand_key_values(const Strands& strands, FilterKey key) {
  std::vector<double> v(strands.num_strands());
  parallel_for(0, v.size(),
               [&](std::size_t s) { v[s] = key_value(measure_strand(strands.strand(s)), key); });
  return v;
}

FilterResult filter_strands(const Strands& strands, const FilterOptions& options) {
  options.validate();
  const std::vector<double> v = strand_key_values(strands, options.key);
  FilterResult r;
  std::vector<bool> keep(v.size());
  for (std::size_t s = 0; s < v.size(); ++s) {
    const bool in_range = v[s] >= options.min && v[s] <= options.max;
    keep[s] = in_range != options.invert;
    if (keep[s]) r.kept.push_back(static_cast<std::uint32_t>(s));
  }
  r.num_kept = r.kept.size();
  r.num_dropped = v.size() - r.num_kept;
  r.strands = strands.select(keep);
  return r;
}

std::vector<bool> strands_with_extent(const Strands& strands) {
  std::vector<bool> keep(strands.num_strands(), false);
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto p = strands.strand(s);
    for (std::size_t i = 1; i < p.size() && !keep[s]; ++i) keep[s] = p[i] != p[0];
  }
  return keep;
}

}  // namespace hairfab
