// Echevarria et al. 2014's feature-preserving stylization filter (section
// 6.1, after Kyprianidis & Kang 2011) on one photograph: `hairfab
// stylize-image`. It is the 2D test bed of the mesh pipeline's building
// blocks and useful alone (a stylized reference of the hair).
//
// Per iteration (the paper uses two to three, section 6.4):
//   1. the smoothed structure tensor of the current image (sigma_d = 4),
//   2. line integral convolution along the tangents (eqs. 3-4, sigma_t = 10),
//   3. the shock filter along the gradients (LoG of V, r = sigma_g = 3),
// in HSV, each channel filtered on its own (eq. 4 "to each HSV channel
// independently"). Ours, where the paper is silent: hue is an angle and is
// undefined for grays, so hue and saturation are filtered together as the
// chroma point (S cos 2 pi H, S sin 2 pi H) and read back with atan2 and the
// radius (a plain average of hues 0.95 and 0.05 would be cyan, 0.5, instead
// of red; an unweighted angle average of brown hair and the blue backdrop
// seen through it came out magenta, where the chroma average is a dark
// grayish brown, as a blur in RGB would give); the
// final antialiasing step the paper mentions is one more LIC pass with
// sigma_t = antialias_sigma_px and no anisotropy adaptation (Kyprianidis &
// Kang's final flow-guided smoothing). With a mask only hair pixels change
// and only hair pixels are sampled.
#pragma once

#include "hairfab/core/image.h"
#include "hairfab/orient/structure_tensor.h"
#include "hairfab/stylize/line_integral_convolution.h"
#include "hairfab/stylize/shock_filter.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/report.h"

namespace hairfab {

struct StylizeImageOptions {
  StructureTensorOptions tensor;
  LicOptions lic;
  ShockOptions shock;
  int iterations = 3;
  double antialias_sigma_px = 1.5;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("tensor", s.tensor);
    v("lic", s.lic);
    v("shock", s.shock);
    v("iterations", s.iterations, {.min = 1, .max = 20, .help = "smoothing + shock iterations (more = more stylized)",
                                   .ref = "Echevarria et al. 2014 section 6.4: two to three", .flag = "iterations"});
    v("antialias_sigma_px", s.antialias_sigma_px,
      {.min = 0, .max = 20, .unit = "px", .help = "final flow-guided antialiasing (0 = none)",
       .ref = "ours, after Kyprianidis & Kang 2011"});
  }
};

// The stylized image: RGB (the first three channels of `rgb`; a 1-channel
// image is gray, an alpha channel is kept as it is), values as given (an
// 8-bit photo's [0, 1]). mask: optional 1-channel hair mask of the same size
// (> 0.5 = hair). report (optional): stages "tensor", "lic", "shock" per
// iteration and "antialias". Throws InvalidArgument for an empty image, a
// bad mask or bad options.
Image stylize_image(const Image& rgb, const StylizeImageOptions& options = {}, const Image* mask = nullptr,
                    Report* report = nullptr);

}  // namespace hairfab
