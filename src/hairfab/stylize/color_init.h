// Colour initialisation of a proxy mesh from its views (Echevarria et al.
// 2014 section 5): stage 2 of `hairfab stylize`.
//
// Each view image is converted to HSV (section 5: "we convert the images
// from RGB to HSV color space as a preprocessing step"), in the chroma-disc
// form (S cos 2 pi H, S sin 2 pi H, V) of core/color_space.h so that hues
// average correctly, and split into two frequency bands by a Difference of
// Gaussians: low = G_sigma * I, high = I - low (so low + high = I). Seams
// between views live in the low band, blur from averaging in the high one
// (Fig. 6 c, d), hence per vertex p:
//
//   low:  c = sum_j omega^j c^j / sum_j omega^j,  c^j = I_low^j(P^j p)   (1)
//         over the views that see p (VertexViews), each disc channel alone;
//   high: h^{j*} = I_high^{j*}(P^{j*} p), the single best view j* only (5.2);
//   contrast equalisation (5.3) of the high band's intensity (V):
//         h = xi h^{j*},  xi = l / l^{j*}                                (2)
//         l = V of c, l^{j*} = V of the best view's low band at p; when l is
//         darker than l^{j*}, 1/xi: the factor is max(l, l*) / min(l, l*)
//         >= 1 ("the goal here is to increase the contrast"), clamped to
//         max_equalization (ours: l* -> 0 would blow it up);
//   then the global boost: the whole of h (all three channels) scaled by
//         high_boost ("contrast may be boosted globally by uniformly
//         scaling h", Fig. 6 h).
//
// With a hair mask for a view, the low band is a normalised convolution
// within each side of the mask (ours): near the silhouette the hair's low
// band does not take in the backdrop, nor the face's the hair.
//
// Images are taken as given: an sRGB-encoded photo in [0, 1] gives the
// perceptual V the paper equalises (its "perceptually adjust"); linear
// renders give linear V.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/stylize/vertex_views.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct ColorBandOptions {
  // Standard deviation of the DoG's Gaussian, pixels of the view images.
  double dog_sigma_px = 10.0;
  // Global scale of the high band after equalisation (section 5.3, Fig. 6 h).
  double high_boost = 1.5;
  // Clamp of the equalisation factor of eq. 2.
  double max_equalization = 2.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("dog_sigma_px", s.dog_sigma_px,
      {.min = 0, .max = 200, .unit = "px",
       .help = "low band = Gaussian blur of this sigma, high band = image - low (0: all in the low band)",
       .ref = "ours; Echevarria et al. 2014 section 5 names a DoG without its scale. sigma_t = 10 px, the "
              "scale of the 2D filter (eq. 3), so the strands and wisps the filters work on stay in the "
              "high band and the low band varies over > ~20 px, smoother than the proxy's misalignment "
              "between views"});
    v("high_boost", s.high_boost,
      {.min = 0, .max = 10,
       .help = "global scale of the high-frequency band (contrast boost; 1 = the photos' contrast)",
       .ref = "Echevarria et al. 2014 section 5.3 (Fig. 6 h: 'to help color stylization') gives no value; "
              "ours: 1.5 gives back the contrast the smoothing along the hair takes (at 1 the stylized "
              "sharpness only equals plain averaging's, docs/stylize.md)"});
    v("max_equalization", s.max_equalization,
      {.min = 1, .max = 100,
       .help = "largest contrast equalisation factor max(l, l*) / min(l, l*) of eq. 2",
       .ref = "ours; Echevarria et al. 2014 eq. 2 is unbounded as the best view's low intensity l* -> 0; "
              "a view brighter or darker by more than 2x is a highlight or a shadow, not lighting the "
              "high band's contrast should follow"});
  }
};

// One view's two bands, 3 channels each, disc HSV, the view image's size.
struct ViewBands {
  Image low, high;
};

// rgb: 3 or more channels (RGB, extra channels such as alpha ignored), or
// 1-2 channels (gray, extra ignored). mask (optional, 1 channel, same size):
// the low band is blurred within each side of mask > 0.5 separately.
// Throws InvalidArgument: an empty image, non-finite values, a mask of the
// wrong size, bad options.
ViewBands split_view_bands(const Image& rgb, const ColorBandOptions& options = {}, const Image* mask = nullptr);

// Per-vertex colours, disc HSV, #V each; zero (and equalization 0) for
// vertices no view sees.
struct VertexColors {
  std::vector<Eigen::Vector3f> low;   // eq. 1
  std::vector<Eigen::Vector3f> high;  // the best view's, equalised (eq. 2) and boosted
  std::vector<float> equalization;    // the factor of eq. 2 applied to high's V (>= 1)
};

// views: compute_vertex_views for these cameras; bands: split_view_bands of
// each camera's image, one per camera, of its size. Samples are bilinear at
// the sample's pixel (COLMAP coordinates, so - 0.5 into index space).
// Parallel over vertices. Throws InvalidArgument: band count or sizes not
// matching the cameras, empty or non-3-channel bands, views that are not
// well formed or name a view out of range, bad options.
VertexColors initialize_vertex_colors(const VertexViews& views, std::span<const Camera> cameras,
                                      std::span<const ViewBands> bands, const ColorBandOptions& options = {});

}  // namespace hairfab
