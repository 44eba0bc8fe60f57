// The hair fibre scattering model of Marschner, Jensen, Cammarano, Worley and
// Hanrahan, "Light Scattering from Human Hair Fibers", ACM TOG 22(3) (SIGGRAPH
// 2003), as Bonneel, Paris, van de Panne, Durand and Drettakis, "Single Photo
// Estimation of Hair Appearance", EGSR 2009, section 3.1 use it: the R, TT and
// TRT lobes
//   S(wo, wi) = sum_p M_p(theta_h) N_p(eta'(theta_d), phi) / cos^2(theta_d)   (Marschner eq. 3)
// with M_p a unit-area Gaussian of width beta_p about the cuticle shift alpha_p
// (section 4.1), N_p the azimuthal term of the smooth dielectric cylinder
// solved with the cubic approximation of phi(p, h) (section 4.2, eq. 10), an
// elliptical cross-section approximated by the effective index eta* for TRT
// (section 4.3, eccentricity) and the TRT caustic replaced by a Gaussian glint
// of power k_G and width w_c that fades out over Delta eta' when eta' >= 2
// (section 4.3 / the algorithm of section 5).
//
// Conventions (see hair_bsdf.h): theta_h = (theta_i + theta_o) / 2,
// theta_d = (theta_o - theta_i) / 2, phi = phi_o - phi_i, both directions
// pointing away from the hit (Marschner's omega_r = wo, omega_i = wi).
// eval(wo, wi) = S(wo, wi) cos(theta_i): Marschner's L_o = D integral S L_i
// cos(theta_i) dwi with the fibre width D absorbed in the hit (the renderer's
// ray-curve hit already accounts for the projected width).
//
// Eccentricity: eta*(phi_h) uses phi_h = (phi_o + phi_i) / 2 measured from
// the local z axis, i.e. the cross-section's axes are taken along the frame's
// z and y (eta* = eta*_1 at phi_h = 0); the caller's frame fixes the ellipse.
//
// Unit of sigma_a: per unit fibre radius (an internal crossing at refracted
// azimuth gamma_t has length 2 cos(gamma_t) / cos(theta_t) in radii, as in
// pbrt's HairBxDF). Marschner's printed T = exp(-2 sigma_a (1 + cos 2 gamma_t))
// is not that chord length; we use the chord.
//
// The far-field model does not depend on the offset h across the fibre: the
// constructor takes it for interface parity with ChiangBsdf and ignores it.
//
// Energy: Marschner's M_p is a unit-area Gaussian in theta_h, and since
// d theta_i = 2 d theta_h it integrates to 2 over theta_i: as published, a
// non-absorbing fibre scatters about twice the light it receives (albedo
// 1.63-1.96 for sigma_a = 0, theta_o in [-60, 60] deg; d'Eon et al. 2011
// make the same observation). A path tracer then diverges on light hair,
// every bounce doubling the throughput, so by default M_p is halved
// (unit_longitudinal: a unit density in theta_i; albedo 0.82-0.98, the
// rest is the model's missing energy, Chiang et al.'s residual lobe).
// Bonneel et al. compare images after an exposure fit (their s), which a
// global factor of 2 does not change. Callers wanting exact energy
// conservation use ChiangBsdf.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "hairfab/render/hair_bsdf.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct MarschnerOptions {
  // Absorption coefficient sigma_a per unit fibre radius. Default: a medium
  // brown (pbrt-v3's default eumelanin concentration 1.3 times (0.419,
  // 0.697, 1.37)).
  Rgb sigma_a = Rgb(0.545f, 0.906f, 1.781f);
  // Cuticle tilt alpha; the lobe shifts are alpha_R = alpha, alpha_TT =
  // -alpha/2, alpha_TRT = -3 alpha/2 (Marschner section 4.1, Table 1).
  float cuticle_angle_deg = -3.f;
  // Longitudinal widths (Gaussian standard deviations in theta_h); the
  // defaults are the middle of Marschner's range.
  float beta_r_deg = 7.5f;
  float beta_tt_deg = 3.75f;
  float beta_trt_deg = 15.f;
  float eta = 1.55f;
  // Eccentricity a (minor / major axis) of the elliptical cross-section; 1 =
  // circular. Below sqrt(1/2) the effective index eta*_1 = 2 (eta - 1) a^2 -
  // eta + 2 drops to 1 or below, whatever eta, and the model breaks down.
  float eccentricity = 0.9f;
  float caustic_power = 0.4f;
  float caustic_width_deg = 1.5f;
  float caustic_fade = 0.3f;
  float caustic_limit = 0.5f;
  // M_p as a unit density in theta_i (half the published Gaussian in
  // theta_h), see the energy note above; false = Marschner as published.
  bool unit_longitudinal = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sigma_a", s.sigma_a,
      {.min = 0,
       .help = "absorption per unit fibre radius (A_r, A_g, A_b)",
       .ref = "Marschner et al. 2003 sec. 4.2; Bonneel et al. 2009 sec. 3.2"});
    v("cuticle_angle_deg", s.cuticle_angle_deg,
      {.min = -20,
       .max = 20,
       .unit = "deg",
       .help = "cuticle tilt alpha",
       .ref = "Marschner Table 1; Bonneel sec. 3.1: -3"});
    v("beta_r_deg", s.beta_r_deg,
      {.min = 0,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "longitudinal width of R",
       .ref = "Marschner Table 1: 5-10"});
    v("beta_tt_deg", s.beta_tt_deg,
      {.min = 0,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "longitudinal width of TT",
       .ref = "Marschner Table 1: beta_R / 2"});
    v("beta_trt_deg", s.beta_trt_deg,
      {.min = 0,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "longitudinal width of TRT",
       .ref = "Marschner Table 1: 2 beta_R"});
    v("eta", s.eta,
      {.min = 1,
       .min_exclusive = true,
       .help = "index of refraction of the fibre",
       .ref = "Marschner Table 1; Bonneel 1.55"});
    v("eccentricity", s.eccentricity,
      {.min = 0.70710678118654752,
       .max = 1,
       .min_exclusive = true,
       .help = "minor / major axis of the cross-section, above sqrt(1/2)",
       .ref = "Marschner sec. 4.3; Bonneel 0.9"});
    v("caustic_power", s.caustic_power,
      {.min = 0,
       .help = "k_G, the glint's scale factor",
       .ref = "Marschner Table 1: 0.5-5; Bonneel 0.4"});
    v("caustic_width_deg", s.caustic_width_deg,
      {.min = 0,
       .max = 90,
       .min_exclusive = true,
       .max_exclusive = true,
       .unit = "deg",
       .help = "w_c, azimuthal width of the glint",
       .ref = "Marschner Table 1: 10-25; Bonneel 1.5"});
    v("caustic_fade", s.caustic_fade,
      {.min = 0,
       .min_exclusive = true,
       .help = "Delta eta', the caustic fade range once eta' >= 2",
       .ref = "Marschner Table 1: 0.2-0.4; Bonneel 0.3"});
    v("caustic_limit", s.caustic_limit,
      {.min = 0,
       .max = 1,
       .min_exclusive = true,
       .help = "Delta h_M, the largest h-interval the glint gathers",
       .ref = "Marschner Table 1: 0.5"});
    v("unit_longitudinal", s.unit_longitudinal,
      {.help = "M_p as a unit density in theta_i; false: Marschner as published"});
  }
  void validate() const;
};

// eval(wo, wi) split into what the absorption and the lobe widths change and
// what they do not (eq. 3-9): for one pair of directions, per channel,
//   eval = scale * sum_p M_p(theta_h - alpha_p; beta_p) * sum_k weight_pk exp(-kappa_pk sigma_a)
// with scale = cos(theta_i) / cos^2(theta_d) (halved with unit_longitudinal)
// and one term per azimuthal root (A's Fresnel factors over |2 dphi/dh|,
// kappa the chord lengths over cos(theta_t)) plus the TRT glint. eval()
// itself goes through it; the dual scattering tables of many materials
// (an appearance database, Bonneel et al. 2009 sec. 4.2) keep the terms of
// their quadrature directions and redo only the sums.
struct MarschnerTerm {
  float weight = 0;
  float kappa = 0;
};
struct MarschnerTerms {
  // R has 1 root, TT and TRT at most 3 per 2 pi offset (3 offsets), plus the glint.
  static constexpr int kMaxTerms = 20;
  float theta_h = 0;
  float scale = 0;
  int count = 0;
  std::uint8_t end[3] = {};  // lobe p's terms: [p ? end[p - 1] : 0, end[p])
  MarschnerTerm term[kMaxTerms];
};

class MarschnerBsdf final : public HairBsdf {
 public:
  enum class Lobe { kR = 0, kTT = 1, kTRT = 2 };

  // Validates the options (InvalidArgument). h is unused (see above).
  explicit MarschnerBsdf(const MarschnerOptions& options, float h = 0.f);

  Rgb eval(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override;
  // Draws the lobe with u[0] (in proportion to a cheap estimate of its
  // attenuation at h = 0, with a floor), theta_i with u[1] from the lobe's
  // Gaussian M_p (truncated to [-pi/2, pi/2]) and phi with u[2] (R: density
  // cos(phi/2)/4, TT: |sin(phi/2)|/4, TRT: uniform). u[3] is unused.
  HairBsdfSample sample(const Eigen::Vector3f& wo, const Eigen::Vector4f& u) const override;
  // The exact density of sample(): the lobe mixture.
  float pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const override;

  // One lobe's term of eval() (same convention, cos(theta_i) folded in).
  Rgb eval_lobe(Lobe lobe, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const;

  const MarschnerOptions& options() const { return options_; }

  // The terms of (wo, wi) (depend on every option but sigma_a and beta_*).
  void terms(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi, MarschnerTerms* out) const;
  // eval(wo, wi) from the terms of (wo, wi) made by any MarschnerBsdf whose
  // options are same_terms() as this one's: the same float operations as
  // eval(wo, wi), so the same value.
  Rgb eval(const MarschnerTerms& terms) const;
  // Whether a and b differ at most in sigma_a and the lobe widths.
  static bool same_terms(const MarschnerOptions& a, const MarschnerOptions& b);

 private:
  struct Angles;
  void lobe_terms(int p, const Angles& a, MarschnerTerms& out) const;
  Rgb eval_lobe_terms(int p, const MarschnerTerms& terms) const;
  void lobe_probabilities(float sin_theta_o, float probabilities[3]) const;

  MarschnerOptions options_;
  // Derived in the constructor, radians.
  float shift_[3];  // alpha_p
  float width_[3];  // beta_p
  float caustic_width_;
  float eta_star_1_, eta_star_2_;  // Marschner section 4.3
};

}  // namespace hairfab
