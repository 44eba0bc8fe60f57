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

#include "hairfab/core/strands.h"

namespace hairfab {

enum class SmoothMethod { kLaplacian, kGaussian };

struct SmoothOptions {
  SmoothMethod method = SmoothMethod::kLaplacian;  // which filter
  int iterations = 10;                             // number of passes, in [0, 10000]
  double strength = 0.5;                           // kLaplacian: step size lambda, in (0, 1]
  double sigma = 0;  // kGaussian: std dev in strand units; 0 = 2x each strand's mean segment length
  bool fix_tip = false;  // keep the last point of each strand fixed too
  bool preserve_segment_lengths =
      false;  // restore original segment lengths (moves the tip; not with fix_tip)

  void validate() const;
};

// Smooths every strand with at least 3 points (in parallel; deterministic).
// Strands with non-finite points are left unchanged.
Strands smooth_strands(const Strands& strands, const SmoothOptions& options = {});

}  // namespace hairfab
