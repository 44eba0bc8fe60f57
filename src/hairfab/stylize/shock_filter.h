// Directional sharpening: the shock filter of Echevarria et al. 2014 section
// 6.1 (Osher & Rudin 1990; the min/max approximation of Kyprianidis & Kang
// 2011). Along the gradient direction O_g through each pixel, over a radius
// r, the pixel takes the sample of largest value (dilation) where the
// Laplacian of Gaussian of the value channel is negative (the bright side
// of an edge, a bright strand) and of smallest value (erosion) where it is
// positive: edges between locks become sharp ruptures and flow-like
// patterns are enhanced. The paper: the LoG over HSV's value, r = sigma_g =
// 3. The chosen sample's channels are copied together (its color, not a mix
// of maxima of different channels).
#pragma once

#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct ShockOptions {
  double sigma_g = 3.0;  // LoG standard deviation, pixels
  double radius = 3.0;   // half-length of the min/max segment, pixels

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sigma_g", s.sigma_g, {.min = 0.3, .max = 50, .unit = "px", .help = "shock filter: LoG standard deviation",
                             .ref = "Echevarria et al. 2014 section 6.1: sigma_g = 3"});
    v("radius", s.radius, {.min = 0, .max = 50, .unit = "px", .help = "shock filter: min/max radius along the gradient (0 = off)",
                           .ref = "Echevarria et al. 2014 section 6.1: r = 3", .flag = "shock-radius"});
  }
};

// The filtered image. value_channel: the channel whose LoG and extrema
// decide (V of HSV); tensor: structure_tensor() of the image; mask
// (optional, 1 channel): only hair pixels change and only hair pixels are
// sampled. Throws InvalidArgument on size mismatches, a channel out of
// range and bad options.
Image shock_filter(const Image& image, int value_channel, const Image& tensor, const ShockOptions& options = {},
                   const Image* mask = nullptr);

}  // namespace hairfab
