// Bonneel et al. 2009's appearance parameters; see appearance_params.h.
#include "hairfab/appearance/appearance_params.h"

#include <algorithm>
#include <cmath>

#include "hairfab/render/melanin.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {

void AppearanceParams::validate(const std::string& what) const { validate_fields(*this, what); }

float AppearanceParams::eumelanin() const {
  return -std::log(std::max(eumelanin_hat, kMinMelaninHat));
}
float AppearanceParams::pheomelanin() const {
  return -std::log(std::max(pheomelanin_hat, kMinMelaninHat));
}

void AppearanceRanges::validate(const std::string& what) const {
  validate_fields(*this, what);
  if (lobe_min_deg > lobe_max_deg)
    throw InvalidArgument(what + ".lobe_min_deg", "must not exceed lobe_max_deg");
  if (noise_min > noise_max)
    throw InvalidArgument(what + ".noise_min", "must not exceed noise_max");
}

AppearanceParams sample_appearance_params(Rng& rng, const AppearanceRanges& ranges, float noise) {
  AppearanceParams p;
  p.eumelanin_hat = float(rng.uniform());
  p.pheomelanin_hat = float(rng.uniform());
  p.alpha_r_deg = float(rng.uniform(ranges.lobe_min_deg, ranges.lobe_max_deg));
  p.alpha_tt_deg = float(rng.uniform(ranges.lobe_min_deg, ranges.lobe_max_deg));
  p.alpha_trt_deg = float(rng.uniform(ranges.lobe_min_deg, ranges.lobe_max_deg));
  p.noise = noise;
  return p;
}

HairRenderOptions appearance_render_options(const AppearanceParams& params,
                                            HairRenderOptions base) {
  base.model = HairScatteringModel::kMarschner;
  // Sec. 4.2: A_c = -ln(m_hat1^p_c m_hat2^q_c) = p_c (-ln m_hat1) + q_c (-ln m_hat2).
  base.marschner.sigma_a = bonneel_absorption(params.eumelanin(), params.pheomelanin());
  base.marschner.beta_r_deg = params.alpha_r_deg;
  base.marschner.beta_tt_deg = params.alpha_tt_deg;
  base.marschner.beta_trt_deg = params.alpha_trt_deg;
  return base;
}

Rgb fibre_transmittance(const AppearanceParams& params) {
  return (-bonneel_absorption(params.eumelanin(), params.pheomelanin())).array().exp();
}

std::string appearance_render_flags(const AppearanceParams& params, float illumination_scale) {
  using detail::format_float;
  return "--model marschner --melanin " + format_float(params.eumelanin()) + "," +
         format_float(params.pheomelanin()) + " --lobes " + format_float(params.alpha_r_deg) +
         "," + format_float(params.alpha_tt_deg) + "," + format_float(params.alpha_trt_deg) +
         " --noise " + format_float(params.noise) + " --exposure " +
         format_float(illumination_scale);
}

}  // namespace hairfab
