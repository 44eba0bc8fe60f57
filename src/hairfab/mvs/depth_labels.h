// The depth labels of plane-sweep stereo (Luo et al. 2012 sec. 3: the MRF's
// labels are depths of the reference view): `count` fronto-parallel planes of
// the reference camera between `near` and `far` (camera z, the capture's
// unit), spaced uniformly in inverse depth, so that consecutive planes move a
// point's projection into a neighbour view by about the same number of pixels
// at every depth (Collins 1996; the usual plane-sweep spacing; ours: the
// seminar does not say).
#pragma once

#include <vector>

namespace hairfab {

// Label i of `count` (i = 0: near, count - 1: far). Throws InvalidArgument
// unless 0 < near < far, both finite, and count >= 2.
std::vector<double> inverse_depth_labels(double near, double far, int count);

// The (fractional) label of depth z on those labels: the inverse of
// inverse_depth_labels, for sub-pixel refinement; not clamped.
double depth_to_label(double z, double near, double far, int count);
double label_to_depth(double label, double near, double far, int count);

}  // namespace hairfab
