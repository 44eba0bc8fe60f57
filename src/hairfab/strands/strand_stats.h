// Strand statistics: counts, length and segment distributions, curvature.
//
// Discrete curvature at an interior point p_i (hairutil's "stats" command):
//   kappa_i = theta_i / ((|p_i - p_{i-1}| + |p_{i+1} - p_i|) / 2)   [1/unit]
// where theta_i is the turning angle (radians) between the two adjacent
// segments. Points touching a zero-length segment have no defined angle and
// are skipped.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/core/strands.h"

namespace hairfab {

// Summary of a sample. Percentiles interpolate linearly between order
// statistics (NumPy's default). All zero when count is 0.
struct Distribution {
  std::size_t count = 0;
  double min = 0, max = 0, mean = 0, median = 0;
  double std = 0;  // population standard deviation
  double p5 = 0, p95 = 0;
};

// Summarises values (reordered in place). O(n): selection, not sorting.
Distribution summarize(std::span<double> values);

// Per-strand measures, in the strands' unit (angles in degrees).
struct StrandMeasures {
  std::size_t num_points = 0;
  std::size_t num_segments = 0;   // num_points - 1 (0 for empty strands)
  double length = 0;              // polyline arc length
  double min_segment_length = 0;  // 0 when the strand has no segment
  double max_segment_length = 0;
  std::size_t num_zero_length_segments = 0;
  std::size_t num_curvature_points = 0;  // interior points with a defined angle
  double mean_curvature = 0;             // 1/unit, over those points (0 if none)
  double max_curvature = 0;              // 1/unit
  double mean_turning_angle = 0;         // degrees, over those points
  double max_turning_angle = 0;          // degrees
  double turning_angle_sum = 0;          // degrees
};

// Measures one strand (points root first).
StrandMeasures measure_strand(std::span<const Vec3f> points);
// measure_strand for every strand, in parallel; #S entries.
std::vector<StrandMeasures> measure_strands(const Strands& strands);

struct StrandStats {
  std::size_t num_strands = 0;
  std::size_t num_points = 0;
  std::size_t num_segments = 0;
  std::size_t min_points_per_strand = 0;
  std::size_t max_points_per_strand = 0;
  double mean_points_per_strand = 0;
  Distribution strand_length;   // over strands with at least one segment
  Distribution segment_length;  // over all segments
  double total_length = 0;      // sum of strand lengths
  Vec3f bbox_min = Vec3f::Zero(), bbox_max = Vec3f::Zero();  // of all finite points
  double mean_curvature = 0;               // 1/unit, over all interior points with a defined angle
  double max_curvature = 0;                // 1/unit
  Distribution mean_turning_angle;         // per-strand mean turning angle, degrees
  std::size_t num_degenerate_strands = 0;  // fewer than 2 points
  std::size_t num_zero_length_segments = 0;
  std::size_t num_non_finite_points = 0;  // NaN/Inf points (ignored by the measures)
  bool has_thickness = false, has_transparency = false, has_colors = false, has_root_uv = false;
  LengthUnit unit = LengthUnit::kUnknown;
};

// All statistics in one parallel pass; deterministic for any thread count.
// Non-finite points are counted and skipped (segments touching them are not
// measured).
StrandStats compute_strand_stats(const Strands& strands);

// Multi-line human-readable table. Lengths are shown in `display` (converted
// from stats.unit when both are known; otherwise in the strands' own unit).
std::string format_strand_stats(const StrandStats& stats,
                                LengthUnit display = LengthUnit::kUnknown);

// Flat (name, value) list for JSON output, e.g. ("strand_length.mean", 12.3).
// Lengths in the strands' unit, curvature in 1/unit, angles in degrees,
// booleans as 0/1.
std::vector<std::pair<std::string, double>> strand_stats_fields(const StrandStats& stats);

}  // namespace hairfab
