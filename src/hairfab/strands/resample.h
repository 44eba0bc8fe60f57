// Resampling strands to uniform spacing.
//
// Two targets: a segment length (the point count per strand follows from its
// length) or a fixed number of points per strand. Two spacings:
//  - kArcLength: output point i sits at arc length i L / n along the input
//    polyline (segment lengths equal up to the chord/arc difference at input
//    corners).
//  - kChord: all output segments have exactly the same Euclidean length; the
//    spacing is solved per strand (regula falsi on a compass walk) so the last
//    point lands on the tip.
// Both keep the root and the tip exactly. thickness, transparency and colors
// are interpolated linearly at the same curve parameter as the points;
// root_uv is copied. Strands with fewer than 2 points, zero length or
// non-finite points are copied unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class ResampleMode { kSegmentLength, kPointCount };
enum class ResampleSpacing { kArcLength, kChord };

template <>
struct EnumNames<ResampleMode> {
  static constexpr std::array<std::pair<ResampleMode, std::string_view>, 2> kNames{
      {{ResampleMode::kSegmentLength, "segment_length"},
       {ResampleMode::kPointCount, "point_count"}}};
};
template <>
struct EnumNames<ResampleSpacing> {
  static constexpr std::array<std::pair<ResampleSpacing, std::string_view>, 2> kNames{
      {{ResampleSpacing::kArcLength, "arc_length"}, {ResampleSpacing::kChord, "chord"}}};
};

struct ResampleOptions {
  ResampleMode mode = ResampleMode::kSegmentLength;
  double segment_length = 0.1;
  std::size_t min_segments = 1;
  std::size_t num_points = 32;
  ResampleSpacing spacing = ResampleSpacing::kArcLength;
  std::size_t max_points_per_strand = 100000;
  std::size_t max_total_points = 200000000;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("mode", s.mode, {.help = "what the target is: a segment length or a point count per strand"});
    v("segment_length", s.segment_length,
      {.min = 0,
       .min_exclusive = true,
       .help = "target segment length in the strands' unit",
       .flag = "segment-length"});
    v("min_segments", s.min_segments,
      {.min = 1,
       .help = "with a segment length: at least this many segments per strand",
       .flag = "min-segments"});
    v("num_points", s.num_points,
      {.min = 2, .help = "with a point count: points per strand", .flag = "points"});
    v("spacing", s.spacing, {.help = "where the new points go: equal arc length or equal chords"});
    v("max_points_per_strand", s.max_points_per_strand,
      {.min = 2, .max = 16777216, .help = "cap on the points of one strand (bounds memory)"});
    v("max_total_points", s.max_total_points,
      {.min = 1, .help = "the result may not exceed this many points (bounds memory)"});
  }
  // The ranges above, and min_segments < max_points_per_strand (segment
  // length) or num_points <= max_points_per_strand (point count).
  void validate() const;
};

// Resamples every strand (in parallel; deterministic). Throws
// InvalidArgument for bad options or when the result would exceed
// max_total_points (or 2^32 - 1) points.
Strands resample(const Strands& strands, const ResampleOptions& options = {});

}  // namespace hairfab
