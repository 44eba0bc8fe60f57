// One partial depth map (Luo et al. 2012 sec. 3): the depth of the
// reference view's hair pixels from the orientation fields of its group.
//
//   1. the data term C^(l) of every pyramid level as a plane sweep over the
//      reference's depth labels (orientation_cost.h), each level aggregated
//      by the guided filter with its own orientation field as guide
//      (cost_aggregation.h), upsampled to the finest level and summed;
//   2. E(D) = E_d(D) + lambda E_s(D) minimised by alpha-expansion
//      (alpha_expansion.h), with the seminar's smoothness
//      E_s = sum_{p, p' adjacent} w(p, p') |D(p) - D(p')| (truncated: ours,
//      so that depth edges between wisps stay sharp and the term is a
//      metric), w(p, p') = exp(-|O_p - O_p'|^2 / (2 sigma_o^2)): "Enforce
//      strong depth continuity by Gaussian of orientation distance";
//   3. sub-pixel refinement "similar to Beeler et al. 2010": each pixel's
//      matching optimum is refined to a fraction of a label by a parabola
//      through the aggregated cost at its label and the two beside it (its
//      curvature the pixel's confidence), then blended with its neighbours'
//      depths, weighted by w(p, p'), for a few Jacobi rounds
//      (d = (w_m d_m + w_s mean_w(d_q)) / (w_m + w_s); Beeler's photometric
//      and surface consistency, with the orientation weight in place of his
//      intensity one).
#pragma once

#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/mvs/alpha_expansion.h"
#include "hairfab/mvs/cost_aggregation.h"
#include "hairfab/mvs/orientation_cost.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct SmoothnessOptions {
  double lambda = 0.3;
  double sigma_o = 0.5;
  double truncation = 4;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("lambda", s.lambda, {.min = 0, .max = 100, .help = "weight of the smoothness term",
                           .ref = "ours: the seminar gives none"});
    v("sigma_o", s.sigma_o, {.min = 0, .max = 10, .min_exclusive = true,
                             .help = "orientation distance scale of w(p, p')",
                             .ref = "Luo et al. 2012 sec. 3 (value ours)"});
    v("truncation", s.truncation, {.min = 1, .max = 1e6, .unit = "labels",
                                   .help = "truncation of |D(p) - D(p')|", .ref = "ours"});
  }
};

struct RefinementOptions {
  bool enabled = true;
  int iterations = 10;
  double surface_weight = 1.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("enabled", s.enabled, {.help = "sub-pixel refinement (off: the norefine ablation)",
                             .ref = "Luo et al. 2012 sec. 3 after Beeler et al. 2010"});
    v("iterations", s.iterations, {.min = 0, .max = 1000, .help = "Jacobi rounds of the blend",
                                   .ref = "ours"});
    v("surface_weight", s.surface_weight, {.min = 0, .max = 1000,
                                           .help = "weight of the neighbours' depths against the match's (median curvature = 1)",
                                           .ref = "ours"});
  }
};

struct PartialDepthOptions {
  int labels = 128;
  double hull_penalty = 4;
  OrientationCostOptions cost;
  AggregationOptions aggregation;
  SmoothnessOptions smoothness;
  AlphaExpansionOptions expansion;
  RefinementOptions refinement;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("labels", s.labels, {.min = 2, .max = 1024, .help = "depth labels of the plane sweep",
                           .ref = "ours: 128 (2 mm steps over a 25 cm hull)", .flag = "labels"});
    v("hull_penalty", s.hull_penalty,
      {.min = 0, .max = 100, .help = "data cost added to depths outside a pixel's visual-hull interval (0 = off)",
       .ref = "ours: the hull bounds the sweep per pixel; 4 = two levels' worth of the worst orientation cost"});
    v("cost", s.cost);
    v("aggregation", s.aggregation);
    v("smoothness", s.smoothness);
    v("expansion", s.expansion);
    v("refinement", s.refinement);
  }
};

// A view's orientation pyramid: level 0 full size, then halved.
struct ViewPyramid {
  std::vector<OrientationView> levels;  // complex fields and scaled cameras
  std::vector<Image> masks;             // per level, 1 channel {0, 1}
};

struct PartialDepth {
  Image depth;  // 1 channel, camera z, 0 = none
  Image cost;   // 1 channel, the summed aggregated data cost at the chosen depth (0 = none)
  double near = 0, far = 0;
  double energy = 0;
  double sweep_seconds = 0, expansion_seconds = 0, refine_seconds = 0;
};

// The depth map of `reference` from `neighbours` over [near, far].
// `hull` (optional): per level-0 pixel the camera-z interval where the masks'
// visual hull lets hair be (hull_ray_interval; (0, 0) = unknown); depths
// outside it cost hull_penalty more. Throws InvalidArgument for bad options
// or pyramids, or without neighbours.
PartialDepth partial_depth(const ViewPyramid& reference, const std::vector<const ViewPyramid*>& neighbours,
                           double near, double far, const PartialDepthOptions& options = {},
                           const std::vector<std::pair<double, double>>* hull = nullptr);

// w(p, p') of the smoothness term for the edges to the right and below
// (0 across the image border), from a complex orientation image.
void orientation_edge_weights(const Image& complex_field, double sigma_o, std::vector<float>& right,
                              std::vector<float>& down);

}  // namespace hairfab
