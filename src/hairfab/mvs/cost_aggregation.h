// Structure-aware aggregation (Luo et al. 2012 sec. 3): "Before summing up
// data term, guided filtering is applied on each level l based on
// orientation field", with the kernel
//
//   W(p, p') = 1 / |w|^2 sum_{k: (p, p') in w_k} (1 + Re{(O_p - mu_k)* (O_p' - mu_k)} / (sigma_k^2 + eps))
//
// the guided filter of He et al. (ECCV 2010) with the complex orientation
// O = c exp(2 i theta) as its guide: evidence is gathered over the pixels of
// the same strand wisp (similar O) and not across wisps. A complex guide is
// a 2-channel real one (Re, Im); OpenCV's ximgproc guided filter uses the
// full 2x2 covariance of the guide in each window where the seminar's
// formula uses the scalar sigma_k^2 = E|O - mu_k|^2 (the covariance's trace):
// the same filter where the orientation varies along one direction, and
// sharper (the covariance version) across wisps whose O differs in both
// components. Each label's cost slice is filtered with one guide, prepared
// once per level.
#pragma once

#include "hairfab/core/image.h"
#include "hairfab/mvs/orientation_cost.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct AggregationOptions {
  bool enabled = true;
  int radius = 4;
  double epsilon = 0.01;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("enabled", s.enabled, {.help = "structure-aware aggregation of the data term (off: the noagg ablation)",
                             .ref = "Luo et al. 2012 sec. 3"});
    v("radius", s.radius, {.min = 1, .max = 64, .unit = "px", .help = "guided filter window radius",
                           .ref = "ours: 9x9 windows, about a wisp's width at 648x432"});
    v("epsilon", s.epsilon, {.min = 0, .max = 10, .min_exclusive = true,
                             .help = "structure awareness eps (O in the unit disc)",
                             .ref = "ours: 0.01, edges where O changes by more than 0.1"});
  }
};

// Filters every label slice of `volume` in place, guided by `guide` (a
// complex_orientation image of the volume's size). Inactive pixels enter
// the filter as 0, the same for every label, so they shift no minimum.
void aggregate_costs(CostVolume& volume, const Image& guide, const AggregationOptions& options = {});

// The volume resampled (bilinearly, per label) to width x height, with
// `active` as the new grid's active pixels, added into `total` (which must
// have that size and label count, or be empty: then it is created).
void accumulate_upsampled(const CostVolume& volume, int width, int height, const std::vector<std::uint8_t>& active,
                          CostVolume& total);

}  // namespace hairfab
