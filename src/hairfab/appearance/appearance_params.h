// The hair appearance parameters of Bonneel, Paris, van de Panne, Durand,
// Drettakis, "Single Photo Estimation of Hair Appearance" (EGSR 2009):
// P = {m_hat1, m_hat2, alpha_R, alpha_TT, alpha_TRT, N_g} (sec. 3.3), how a
// database samples them (sec. 4.2), and the render options they stand for.
//
// Melanin: sec. 4.2 samples m_hat_i ~ U[0, 1] and sets the Marschner
// absorptions A_c = -ln(m_hat1^{p_c} m_hat2^{q_c}) with (p, q) the
// eumelanin / pheomelanin rows of sec. 3.2's linear model, so
// A = bonneel_absorption(-ln m_hat1, -ln m_hat2) (render/melanin.h). The
// concentrations reported (eumelanin, pheomelanin) are therefore
// -ln m_hat = k m in the units `hairfab render --melanin` takes; the paper's
// own m = -ln(m_hat) / k (k = 6.3) only rescales them.
//
// Lobe widths: the paper's alpha_R, alpha_TT, alpha_TRT are the longitudinal
// widths of Marschner's lobes (beta in Marschner et al. 2003's notation:
// MarschnerOptions::beta_*_deg). Every other Marschner parameter stays at
// Bonneel's fixed values (sec. 3.1), which are MarschnerOptions' defaults.
#pragma once

#include <cstdint>
#include <string>

#include "hairfab/render/hair_renderer.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/rng.h"

namespace hairfab {

// m_hat below this is taken as this: m_hat = 0 is an infinite absorption.
// exp(-9.2): A_r >= 9.2 per fibre radius, a transmission below 1e-8 through
// one fibre, indistinguishable from black.
inline constexpr float kMinMelaninHat = 1e-4f;

struct AppearanceParams {
  float eumelanin_hat = 0.5f;    // m_hat1 = exp(-k m1), in [0, 1]
  float pheomelanin_hat = 0.5f;  // m_hat2 = exp(-k m2), in [0, 1]
  float alpha_r_deg = 8.f;       // longitudinal width of R
  float alpha_tt_deg = 8.f;      // ... of TT
  float alpha_trt_deg = 8.f;     // ... of TRT
  float noise = 0.65f;           // N_g of eq. 1

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("eumelanin_hat", s.eumelanin_hat,
      {.min = 0, .max = 1, .help = "m_hat1 = exp(-k m1)", .ref = "Bonneel et al. 2009 sec. 3.2"});
    v("pheomelanin_hat", s.pheomelanin_hat,
      {.min = 0, .max = 1, .help = "m_hat2 = exp(-k m2)", .ref = "Bonneel et al. 2009 sec. 3.2"});
    v("alpha_r_deg", s.alpha_r_deg,
      {.min = 0, .max = 90, .min_exclusive = true, .max_exclusive = true, .unit = "deg",
       .help = "width of the R lobe", .ref = "Bonneel et al. 2009 sec. 3.1"});
    v("alpha_tt_deg", s.alpha_tt_deg,
      {.min = 0, .max = 90, .min_exclusive = true, .max_exclusive = true, .unit = "deg",
       .help = "width of the TT lobe", .ref = "Bonneel et al. 2009 sec. 3.1"});
    v("alpha_trt_deg", s.alpha_trt_deg,
      {.min = 0, .max = 90, .min_exclusive = true, .max_exclusive = true, .unit = "deg",
       .help = "width of the TRT lobe", .ref = "Bonneel et al. 2009 sec. 3.1"});
    v("noise", s.noise,
      {.min = 0, .help = "geometric noise amplitude N_g", .ref = "Bonneel et al. 2009 eq. 1"});
  }
  // The ranges above; throws InvalidArgument naming `what`.field.
  void validate(const std::string& what = "appearance") const;

  // -ln max(m_hat, kMinMelaninHat): the concentrations of `render --melanin`.
  float eumelanin() const;
  float pheomelanin() const;
};

// Sec. 4.2's sampling ranges.
struct AppearanceRanges {
  float lobe_min_deg = 2.f;
  float lobe_max_deg = 20.f;
  float noise_min = 0.3f;
  float noise_max = 1.f;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("lobe_min_deg", s.lobe_min_deg,
      {.min = 0, .max = 90, .min_exclusive = true, .unit = "deg",
       .help = "alpha_R, alpha_TT, alpha_TRT ~ U[lobe_min_deg, lobe_max_deg]",
       .ref = "Bonneel et al. 2009 sec. 4.2: U[2, 20] deg"});
    v("lobe_max_deg", s.lobe_max_deg,
      {.min = 0, .max = 90, .max_exclusive = true, .unit = "deg",
       .help = "upper end of the lobe widths' range",
       .ref = "Bonneel et al. 2009 sec. 4.2"});
    v("noise_min", s.noise_min,
      {.min = 0, .help = "N_g ~ U[noise_min, noise_max]",
       .ref = "Bonneel et al. 2009 sec. 4.2: U[0.3, 1]"});
    v("noise_max", s.noise_max,
      {.min = 0, .help = "upper end of the noise range", .ref = "Bonneel et al. 2009 sec. 4.2"});
  }
  // The ranges above and min <= max; throws InvalidArgument naming `what`.
  void validate(const std::string& what = "ranges") const;
};

// One draw of everything but the noise (which belongs to a traced geometry,
// see appearance_database.h): m_hat1, m_hat2 ~ U[0, 1] and the three lobe
// widths ~ U[lobe_min_deg, lobe_max_deg]; noise is left at `noise`.
AppearanceParams sample_appearance_params(Rng& rng, const AppearanceRanges& ranges, float noise);

// `base` with the Marschner model, the absorption of the melanins and the
// three lobe widths of `params` (the noise is geometry: apply it to the
// strands, strands/geometric_noise.h).
HairRenderOptions appearance_render_options(const AppearanceParams& params,
                                            HairRenderOptions base = {});

// The colour the melanins give one fibre, exp(-A) per channel: what a photo
// shows of them (dark hair has no defined pheomelanin, this colour is
// defined); the evaluation's and the tests' melanin error.
Rgb fibre_transmittance(const AppearanceParams& params);

// The `hairfab render` flags that draw `params`: "--model marschner
// --melanin E,P --lobes R,TT,TRT --noise N --exposure S".
std::string appearance_render_flags(const AppearanceParams& params, float illumination_scale);

}  // namespace hairfab
