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

#include <cstddef>

#include "hairfab/core/strands.h"

namespace hairfab {

enum class ResampleMode { kSegmentLength, kPointCount };
enum class ResampleSpacing { kArcLength, kChord };

struct ResampleOptions {
  ResampleMode mode = ResampleMode::kSegmentLength;  // what the target below is
  double segment_length = 0.1;   // kSegmentLength: target segment length in strand units, > 0
  std::size_t min_segments = 1;  // kSegmentLength: at least this many segments per strand, >= 1
  std::size_t num_points = 32;   // kPointCount: points per strand, in [2, max_points_per_strand]
  ResampleSpacing spacing = ResampleSpacing::kArcLength;  // where the new points go
  std::size_t max_points_per_strand = 100000;             // cap bounding memory, in [2, 2^24]
  std::size_t max_total_points = 200000000;  // the result may not exceed this (memory), >= 1

  void validate() const;
};

// Resamples every strand (in parallel; deterministic). Throws
// InvalidArgument for bad options or when the result would exceed
// max_total_points (or 2^32 - 1) points.
Strands resample(const Strands& strands, const ResampleOptions& options = {});

}  // namespace hairfab
