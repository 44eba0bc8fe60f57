// The near-field hair scattering model of Chiang, Bitterli, Tappan, Burley,
// "A Practical and Controllable Hair and Fur Model for Production Path
// Tracing" (Computer Graphics Forum 35(4), EGSR 2016), as pbrt-v4's HairBxDF
// implements it (Pharr, Jakob, Humphreys, "Physically Based Rendering", 4th
// ed., section 9.9): a rough dielectric cylinder with a pigmented interior.
//
//   eval(wo, wi) = sum_{p=0}^{p_max-1} M_p(theta_i, theta_o') A_p(theta_o, h) N_p(dphi, h)
//                + M_{p_max}(theta_i, theta_o) A_{p_max}(theta_o, h) / (2 pi)
//
// p = 0 is the surface reflection R, 1 the transmission TT, 2 TRT; the last
// term is the residual of every longer path (Chiang sec. 3), so that
// without absorption the lobe weights A_p sum to exactly 1 and the model
// conserves energy (white furnace). M_p is the longitudinal function of
// d'Eon, Francois, Hill, Letteri, Aubry, "An Energy-Conserving Hair
// Reflectance Model" (EGSR 2011), whose variance v comes from the
// perceptually uniform roughness beta_m (Chiang sec. 4's fit); N_p is a
// trimmed logistic around Marschner's exit azimuth Phi(p, h) (Chiang sec. 4
// fits its scale to beta_n); A_p are the Fresnel/absorption attenuations of
// a smooth cylinder (Marschner et al. 2003; Chiang sec. 3). theta_o' is
// theta_o rotated by the cuticle tilt alpha (-2 alpha for R, +alpha for TT,
// +4 alpha for TRT; Marschner et al. 2003).
//
// Conventions: the frame and eval()'s folded-in cosine are those of
// hair_bsdf.h, and the numbers are pbrt-v4's: for the same local vectors
// and h, eval() is pbrt's f() * |wi.z| (its `fsum`), pdf() is pbrt's PDF().
// Internally the azimuth is pbrt's atan2(w.z, w.y); hair_bsdf.h's
// phi = atan2(w.y, w.z) is its mirror image (phi -> pi/2 - phi), which
// changes only the sign of the azimuth difference, i.e. the side of the
// fibre that h > 0 names, not any integral: the surface normal at the hit
// has pbrt-azimuth phi_o - gamma_o (so the R lobe peaks at dphi = -2
// gamma_o), i.e. hair_bsdf.h-azimuth phi_o + gamma_o, h = sin(gamma_o).
//
// sigma_a is pbrt's: absorption per unit length with the fibre radius as
// the unit (one pass through the fibre centre, h = 0, theta = 0, travels a
// chord of length 2 and transmits exp(-2 sigma_a)).
//
// Importance sampling (pbrt-v4, after d'Eon, Marschner, Hanika, "Importance
// Sampling for Physically-Based Hair Fiber Models", SIGGRAPH Asia 2013
// Technical Briefs): the lobe p is drawn with probability proportional to
// the channel mean of A_p, theta_i exactly from M_p, dphi from the trimmed
// logistic (or uniformly for the residual). pdf() is the exact density of
// that procedure (up to pbrt's clamp u >= 1e-5 in the M_p inversion).
//
// Cost: eval() or pdf() is a few transcendental calls per lobe, no
// allocation; the class is final, so calls on a ChiangBsdf are not virtual.
#pragma once

#include <Eigen/Core>
#include <array>

#include "hairfab/render/hair_bsdf.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct ChiangOptions {
  float eta = 1.55f;
  float beta_m = 0.3f;
  float beta_n = 0.3f;
  float alpha_degrees = 2.f;
  // Absorption per unit length, fibre radius = 1 (pbrt's convention).
  // Default: pbrt's HairMaterial default, eumelanin concentration 1.3
  // (brown hair), = 1.3 * (0.419, 0.697, 1.37).
  Rgb sigma_a = Rgb(0.5447f, 0.9061f, 1.781f);

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("eta", s.eta,
      {.min = 1,
       .max = 10,
       .min_exclusive = true,
       .help = "index of refraction of the fibre (keratin)",
       .ref = "Chiang et al. 2016; pbrt-v4 HairMaterial: 1.55"});
    v("beta_m", s.beta_m,
      {.min = 0,
       .max = 1,
       .min_exclusive = true,
       .help = "longitudinal roughness",
       .ref = "Chiang et al. 2016 sec. 4; pbrt-v4: 0.3"});
    v("beta_n", s.beta_n,
      {.min = 0,
       .max = 1,
       .min_exclusive = true,
       .help = "azimuthal roughness",
       .ref = "Chiang et al. 2016 sec. 4; pbrt-v4: 0.3"});
    v("alpha_degrees", s.alpha_degrees,
      {.min = -30,
       .max = 30,
       .unit = "deg",
       .help = "cuticle scale tilt",
       .ref = "pbrt-v4 HairMaterial: 2"});
    v("sigma_a", s.sigma_a,
      {.min = 0,
       .help = "absorption per unit length at fibre radius 1",
       .ref = "pbrt-v4 HairMaterial: eumelanin 1.3 (Chiang et al. 2016 sec. 4.2)"});
  }
  void validate() const;
};

// Chiang et al.'s model at one hit; h = sin(gamma_o) in [-1, 1] is the
// offset across the fibre. Throws InvalidArgument for bad options or h.
class ChiangBsdf final : public HairBsdf {
 public:
  // Lobes computed explicitly (R, TT, TRT); index kMaxLobe is the residual.
  static constexpr int kMaxLobe = 3;
  using LobeColors = std::array<Rgb, kMaxLobe + 1>;
  using LobeValues = std::array<float, kMaxLobe + 1>;

  ChiangBsdf(const ChiangOptions& options, float h);

  Rgb eval(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override;
  // u[0] picks the lobe, u[1] and u[2] sample M_p, u[3] samples N_p.
  HairBsdfSample sample(const Eigen::Vector3f& wo, const Eigen::Vector4f& u) const override;
  float pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override;

  // The attenuations A_0..A_3 for light leaving along wo (Chiang sec. 3);
  // their sum is the albedo (integral of eval over wi) for this wo.
  LobeColors attenuations(const Eigen::Vector3f& wo) const;
  // The directional part of each lobe, M_p * N_p (residual: M_p / 2 pi),
  // each integrating to 1 over wi. For diagnostics and tests.
  LobeValues lobe_distributions(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const;

  float h() const { return h_; }
  const ChiangOptions& options() const { return options_; }

 private:
  struct OutgoingTerms;  // everything that depends on wo only
  OutgoingTerms outgoing_terms(const Eigen::Vector3f& wo) const;
  // Sum over lobes of M_p N_p weighted by A_p (value) and by the lobe
  // probabilities (density).
  void evaluate(const OutgoingTerms& out, float sin_theta_i, float cos_theta_i, float dphi,
                Rgb* value, float* density, LobeValues* lobes) const;

  ChiangOptions options_;
  float h_;
  float gamma_o_;                      // asin(h)
  std::array<float, kMaxLobe + 1> v_;  // longitudinal variance per lobe
  // Normalisation of M_p per lobe: 1 / (2 v sinh(1/v)) for v > 0.1, its
  // logarithm (with the exp(-1/v) of the large-argument form) otherwise.
  std::array<float, kMaxLobe + 1> mp_norm_;
  float logistic_scale_;      // s of N_p
  float logistic_trim_norm_;  // 1 / (CDF(pi) - CDF(-pi))
  // sin / cos of the cuticle tilt rotation of theta_o per explicit lobe.
  std::array<float, kMaxLobe> tilt_sin_, tilt_cos_;
};

// Building blocks, exposed for the tests.
namespace chiang_detail {

// Modified Bessel function of the first kind, order 0, and its logarithm
// (asymptotic expansion past x = 12, as pbrt).
float bessel_i0(float x);
float log_bessel_i0(float x);
// Unpolarised Fresnel reflectance of a dielectric interface, relative index
// eta, incidence cosine cos_theta_i (negative: from inside).
float fresnel_dielectric(float cos_theta_i, float eta);
// d'Eon et al. 2011's longitudinal function M_p(theta_i, theta_o; v),
// normalised so that its integral against cos(theta_i) d theta_i is 1.
float longitudinal_scattering(float cos_theta_i, float cos_theta_o, float sin_theta_i,
                              float sin_theta_o, float v);
// Chiang et al.'s fit: variance v of M_0 from beta_m,
// v = (0.726 beta_m + 0.812 beta_m^2 + 3.7 beta_m^20)^2.
float longitudinal_variance(float beta_m);
// Chiang et al.'s fit: logistic scale s of N_p from beta_n,
// s = sqrt(pi / 8) (0.265 beta_n + 1.194 beta_n^2 + 5.372 beta_n^22).
float azimuthal_logistic_scale(float beta_n);
// Logistic density of scale s, trimmed to [-pi, pi] and renormalised; and
// the inversion of its CDF for u in [0, 1].
float trimmed_logistic(float x, float s);
float sample_trimmed_logistic(float u, float s);
// Marschner's exit azimuth of lobe p: 2 p gamma_t - 2 gamma_o + p pi.
float exit_azimuth(int p, float gamma_o, float gamma_t);

}  // namespace chiang_detail

}  // namespace hairfab
