// Smoothing strands along their length (positions only; attributes and
// point counts are unchanged). The root always stays where it is.
//
//  - kLaplacian: `iterations` Jacobi steps of umbrella smoothing
//      p_i <- p_i + strength * ((p_{i-1} + p_{i+1}) / 2 - p_i),
//    i.e. explicit diffusion of the curve (Taubin 1995, "Curve and surface
//    smoothing without shrinkage", the lambda step). A free tip moves to
//    reduce its one-sided second difference p_n - 2 p_{n-1} + p_{n-2}.
//  - kGaussian: `iterations` convolutions with a Gaussian of std dev `sigma`
//    in arc length (shifted to vanish at 3 sigma, where it is cut). Fixed
//    ends use an odd reflection of the strand about the end point (which
//    keeps that point and the straight-line trend); a free tip uses the
//    renormalised one-sided kernel. The window is also cut at 256 points
//    either side, bounding the cost of very wide kernels.
//
// Laplacian smoothing shrinks curves; preserve_segment_lengths restores each
// segment's original length along its smoothed direction, from the root out.
#pragma once

#include <array>
#include <string_view>
#include <utility>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class SmoothMethod { kLaplacian, kGaussian };

template <>
struct EnumNames<SmoothMethod> {
  static constexpr std::array<std::pair<SmoothMethod, std::string_view>, 2> kNames{
      {{SmoothMethod::kLaplacian, "laplacian"}, {SmoothMethod::kGaussian, "gaussian"}}};
};

struct SmoothOptions {
  SmoothMethod method = SmoothMethod::kLaplacian;
  int iterations = 10;
  double strength = 0.5;
  double sigma = 0;
  bool fix_tip = false;
  bool preserve_segment_lengths = false;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method, {.help = "which filter", .flag = "method"});
    v("iterations", s.iterations,
      {.min = 0, .max = 10000, .help = "number of passes", .flag = "iterations"});
    v("strength", s.strength,
      {.min = 0,
       .max = 1,
       .min_exclusive = true,
       .help = "laplacian: step size lambda",
       .ref = "Taubin 1995, the lambda step",
       .flag = "strength"});
    v("sigma", s.sigma,
      {.min = 0,
       .help =
           "gaussian: std dev in the strands' unit; 0 = twice each strand's mean segment length",
       .flag = "sigma"});
    v("fix_tip", s.fix_tip,
      {.help = "keep the last point of each strand fixed too", .flag = "fix-tip"});
    v("preserve_segment_lengths", s.preserve_segment_lengths,
      {.help = "restore the original segment lengths after smoothing (moves the tip)",
       .flag = "preserve-lengths"});
  }
  // The ranges above; preserve_segment_lengths excludes fix_tip.
  void validate() const;
};

// Smooths every strand with at least 3 points (in parallel; deterministic).
// Strands with non-finite points are left unchanged.
Strands smooth_strands(const Strands& strands, const SmoothOptions& options = {});

}  // namespace hairfab
