// Directional smoothing along the hair: line integral convolution (Cabral &
// Leedom 1993) following the tangents of the structure tensor, as in
// Echevarria et al. 2014 section 6.1 (eqs. 3-4), on an image. The mesh
// version rolls the same steps across one-rings (section 6.2).
//
//   sigma~_t = sigma_t / 4 (1 + (|O_g| - |O_t|) / (|O_g| + |O_t|))^2     (3)
//   I'(x0) = 1/w [G(0) I(x0) + sum_{k=1..l} G(d_k) (I(x_k+) + I(x_k-))]  (4)
//
// |O_g| = lambda1 and |O_t| = lambda2, so the fraction in (3) is the
// anisotropy A and sigma~_t runs from sigma_t / 4 (isotropic patches) to
// sigma_t (straight strands). l = ceil(2 sigma~_t) steps of step_px each
// way, traced by second-order Runge-Kutta (midpoint) through the tensor
// field, which the paper found best; d_k = k step_px is the arc length.
// Channels are filtered independently (eq. 4 per HSV channel); samples are
// bilinear. A trace stops at the image border or, with a mask, where the
// mask is 0 (hair is not smoothed with the background).
#pragma once

#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct LicOptions {
  double sigma_t = 10.0;  // pixels (eq. 3)
  // Eq. 3's adaptation to the local anisotropy; off: sigma~_t = sigma_t.
  bool adapt_to_anisotropy = true;
  double step_px = 1.0;  // Runge-Kutta step (arc length per sample)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sigma_t", s.sigma_t, {.min = 0, .max = 200, .unit = "px", .help = "smoothing along the tangents, standard deviation",
                             .ref = "Echevarria et al. 2014 eq. 3: sigma_t = 10", .flag = "sigma-t"});
    v("adapt_to_anisotropy", s.adapt_to_anisotropy,
      {.help = "scale sigma_t by (1 + anisotropy)^2 / 4 (eq. 3)", .ref = "Echevarria et al. 2014 eq. 3"});
    v("step_px", s.step_px, {.min = 0.1, .max = 10, .unit = "px", .help = "integration step along the flow (RK2)"});
  }
};

// The filtered image (same size and channels). tensor: structure_tensor()
// of the image (or of another one: the guide); mask (optional, 1 channel,
// same size): samples only where mask > 0.5, pixels outside left as they
// are. Throws InvalidArgument on size mismatches and bad options.
Image line_integral_convolution(const Image& image, const Image& tensor, const LicOptions& options = {},
                                const Image* mask = nullptr);

}  // namespace hairfab
