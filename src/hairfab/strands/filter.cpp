#include "hairfab/strands/filter.h"

#include <array>
#include <cmath>
#include <utility>

#include "hairfab/strands/strand_stats.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr std::array<std::pair<FilterKey, std::string_view>, 9> kKeyNames{{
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
  for (const auto& [k, name] : kKeyNames)
    if (k == key) return name;
  return "unknown";
}

std::optional<FilterKey> parse_filter_key(std::string_view name) {
  for (const auto& [k, n] : kKeyNames)
    if (n == name) return k;
  return std::nullopt;
}

void FilterOptions::validate() const {
  if (std::isnan(min)) throw InvalidArgument("min", "must be a number (may be -inf)");
  if (std::isnan(max)) throw InvalidArgument("max", "must be a number (may be +inf)");
  if (min > max) throw InvalidArgument("max", "must be >= min");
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

}  // namespace hairfab
