// Dense 2D hair orientation from a bank of oriented filters (Paris et al.
// 2004, "Capture of hair geometry from multiple images", section 3; Luo et
// al. 2012, "Multi-view hair capture using orientation fields", section 2):
// the first stage of multi-view hair stereo.
//
//   K_theta(u, v) = [G(u; s) - G(u; r s)] G(v; s_v),   theta = k pi / N, k < N
//
// u across the strand, v along it (a difference of Gaussians across, an
// elongated Gaussian along: Paris 2004's oriented DoG), G unit-area 1D
// Gaussians, s = sigma_across_px, r = dog_ratio, s_v = sigma_along_px. Per
// pixel, with F_theta = |K_theta * I|:
//   Theta = argmax_theta F_theta, refined below the bin width by the vertex
//           of the parabola through the responses of bins k-1, k, k+1
//           (cyclic: bin N-1 neighbours bin 0);
//   F     = max_theta F_theta (the kernel is scaled so that F is the
//           amplitude of an aligned sinusoid at the DoG's peak frequency);
//   confidence: Paris 2004's variance of the responses around the maximum,
//           V = 1/N sum_theta d(theta, Theta)^2 (F_theta - F)^2, with the
//           squared angular distance d^2 taken as sin^2(theta - Theta) (the
//           same to second order; it makes V a combination of six running
//           moments of F_theta, so one pass over the bank suffices). V / (F^2
//           / 2) is in [0, 1] (1: only Theta responds; 0: every orientation
//           responds alike); it is divided by its value for an ideal
//           sinusoidal grating at the DoG's peak frequency (which the finite
//           angular selectivity of the bank keeps below 1) and clamped, so a
//           clean stripe pattern gets ~1 and a flat or isotropic patch ~0.
//           Pixels whose F is at most min_response times the grey range of
//           the (masked) image, or 1e-5 of its largest grey value (the float
//           DFT's round-off), get 0: a flat image has confidence 0, no NaN.
// The orientation field of Luo 2012 is O = exp(2 i Theta) (Theta and
// Theta + pi the same); orientation_complex gives it weighted by confidence.
//
// The bank runs in the frequency domain: the grey image, padded with
// mirrored borders (no wrap-around) to a fast DFT size, is transformed once;
// each K_theta's spectrum is the closed form
//   K^(f) = [exp(-2 pi^2 s^2 f_u^2) - exp(-2 pi^2 r^2 s^2 f_u^2)] exp(-2 pi^2 s_v^2 f_v^2)
// (real: the kernel is even), so a response is one spectrum product and one
// inverse DFT. The orientations are split among the threads (parallel_for),
// each keeping a running argmax, its neighbours' responses and the moments
// per pixel; the parts are merged at the end.
//
// Angles follow the synthetic capture's orientation maps (render/
// synthetic_capture.h) and orient/structure_tensor.h: an undirected angle in
// [0, pi), counter-clockwise from the image's +x as seen on screen (towards
// the image top, i.e. -y in pixel rows): a vertical strand is pi/2, one from
// lower left to upper right pi/4.
//
// Multi-resolution (Luo 2012 sec. 2): level l of orientation_pyramid is the
// image shrunk by 2^l by area averaging (width ceil(w / 2^l)), the mask
// likewise (a coarse pixel is in the mask when more than half its area is),
// and each level gets its own field with the same filters in its own pixels,
// so coarser levels see wider strands and groups of strands.
#pragma once

#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct OrientationFieldOptions {
  int orientations = 180;
  int levels = 3;
  // Across the strand: the narrow Gaussian of the DoG. Hair at
  // 648x432..1296x864 is strands and wisps 1-3 px wide: a DoG of sigmas 0.7
  // and 1.4 px responds most to a period of 4.6 px, and the pyramid's
  // coarser levels cover structures 2 and 4 times wider. (On a synthetic
  // tpose32 capture at 648x432, 0.7 / 8 px beat 1 / 4 px: 17.9 against
  // 21.7 degrees median error.)
  double sigma_across_px = 0.7;
  // Along the strand: 8 px (aspect ~11) gives an angular half-width (at half
  // maximum) of the response of ~6 degrees at the peak frequency (selective enough for the
  // parabola to place the maximum to a fraction of a degree) and averages
  // the per-pixel noise of fine hair over ~2 x 16 px of strand.
  double sigma_along_px = 8.0;
  double dog_ratio = 2.0;
  double min_response = 1e-3;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("orientations", s.orientations,
      {.min = 2, .max = 3600, .help = "Number of filter orientations N (theta = k pi / N)",
       .ref = "Luo et al. 2012 sec. 2: 180 oriented DoG", .flag = "orientations"});
    v("levels", s.levels,
      {.min = 1, .max = 16, .help = "Levels of the orientation pyramid (each halves the size)",
       .ref = "Luo et al. 2012 sec. 2: a 3-level pyramid", .flag = "levels"});
    v("sigma_across_px", s.sigma_across_px,
      {.min = 0, .max = 20, .min_exclusive = true, .unit = "px",
       .help = "Sigma of the DoG's narrow Gaussian across the strand",
       .ref = "ours: strands 1-3 px wide at 648x432..1296x864 (peak period 4.6 px)"});
    v("sigma_along_px", s.sigma_along_px,
      {.min = 0, .max = 50, .min_exclusive = true, .unit = "px",
       .help = "Sigma of the Gaussian along the strand",
       .ref = "ours: angular half-width ~6 deg; best of those tried on a synthetic capture"});
    v("dog_ratio", s.dog_ratio,
      {.min = 1, .max = 10, .min_exclusive = true,
       .help = "Wide over narrow sigma of the DoG across the strand",
       .ref = "ours: Paris et al. 2004's DoG, ratio 2"});
    v("min_response", s.min_response,
      {.min = 0, .max = 1,
       .help = "Responses at most this fraction of the image's grey range get confidence 0",
       .ref = "ours: keeps flat patches at confidence 0"});
  }
  void validate() const;
};

// Grey value used by the bank from a 1- or 3-channel image: a 1-channel
// image as it is, 2 channels (grey, alpha): the first, 3 or 4 channels:
// Rec. 709 luma 0.2126 R + 0.7152 G + 0.0722 B of the values as stored (the
// sRGB-encoded values of a photo or capture PNG, linear ones of an EXR; no
// transfer function is applied: the filters only need contrast).
// Throws InvalidArgument for an empty image.
Image orientation_luminance(const Image& image);

// One level: 3 channels (angle in [0, pi), confidence in [0, 1], valid
// {0, 1}); same size as the input. `mask` (optional, same size, the first
// channel > 0.5 is hair): outside it angle, confidence and valid are 0; the
// filters still see the whole image. Throws InvalidArgument for an empty
// image, a mask of another size or bad options, InvalidData naming the
// first NaN or infinite pixel.
Image orientation_field(const Image& image, const Image* mask, const OrientationFieldOptions& options = {});

// levels[0] = full resolution, levels[l] = 2^-l (width = ceil(w / 2^l));
// options.levels entries. Throws as orientation_field, and InvalidArgument
// when the top level would be under 8 px wide or high.
std::vector<Image> orientation_pyramid(const Image& image, const Image* mask,
                                       const OrientationFieldOptions& options = {});

// O = exp(2 i Theta) weighted by confidence * valid: 2 channels
// (w cos 2 Theta, w sin 2 Theta), what averages and compares orientation
// without the pi ambiguity. Throws InvalidArgument unless 3 channels.
Image orientation_complex(const Image& field);

}  // namespace hairfab
