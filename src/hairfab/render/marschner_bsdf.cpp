// Marschner et al. 2003, "Light Scattering from Human Hair Fibers" (R, TT, TRT
// with eccentricity and the TRT caustic), with Bonneel et al. 2009's fixed
// parameters as defaults; plus a lobe-mixture importance sampler. See
// marschner_bsdf.h for the conventions.
#include "hairfab/render/marschner_bsdf.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr double kPiD = 3.14159265358979323846;
constexpr float kDegToRad = kPi / 180.f;
constexpr float kInvSqrt2Pi = 0.3989422804014327f;
// Smallest |dphi/dh| (guards the caustic singularity of N_p, where the
// caustic factors of N_TRT multiply it by zero anyway).
constexpr float kMinDphiDh = 1e-5f;
// Below this truncated Gaussian mass a lobe's theta_i is drawn uniformly
// instead (the lobe lies outside [-pi/2, pi/2] and its M_p is negligible).
constexpr double kMinTruncatedMass = 1e-6;
// Lobe probabilities are A_p(h = 0) + this floor, so no lobe is ever left out
// of the mixture (unbiasedness).
constexpr float kLobeProbabilityFloor = 0.02f;

float clamp_unit(float x) {
  return std::clamp(x, -1.f, 1.f);
}
float safe_sqrt(float x) {
  return std::sqrt(std::max(x, 0.f));
}

// Into [-pi, pi]; wrap(-x) == -wrap(x) exactly, which keeps eval reciprocal.
float wrap_pi(float x) {
  return x - 2.f * kPi * std::round(x / (2.f * kPi));
}

// Unit-area Gaussian g(width; x) (Marschner eq. 5's g).
float gaussian(float width, float x) {
  return kInvSqrt2Pi / width * std::exp(-0.5f * x * x / (width * width));
}

float smoothstep(float lo, float hi, float x) {
  float t = std::clamp((x - lo) / (hi - lo), 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}

// Bravais indices for the 2D problem in the normal plane (Marschner eqs. 1-2,
// appendix B): eta' for the perpendicular polarisation and the geometry,
// eta'' for the parallel polarisation.
struct Refraction {
  float eta_perp;
  float eta_par;
};

Refraction bravais(float eta, float sin_theta, float cos_theta) {
  float root = std::sqrt(std::max(eta * eta - sin_theta * sin_theta, 1e-12f));
  float cos_clamped = std::max(cos_theta, 1e-4f);
  return {root / cos_clamped, eta * eta * cos_clamped / root};
}

// Fresnel reflectance from index 1 into relative index n at incidence
// sin_i, one polarisation each (s: perpendicular, p: parallel).
float fresnel_s(float n, float sin_i) {
  float sin_t = sin_i / n;
  if (std::abs(sin_t) >= 1.f) return 1.f;
  float cos_i = safe_sqrt(1.f - sin_i * sin_i);
  float cos_t = safe_sqrt(1.f - sin_t * sin_t);
  float r = (cos_i - n * cos_t) / std::max(cos_i + n * cos_t, 1e-12f);
  return std::min(r * r, 1.f);
}

float fresnel_p(float n, float sin_i) {
  float sin_t = sin_i / n;
  if (std::abs(sin_t) >= 1.f) return 1.f;
  float cos_i = safe_sqrt(1.f - sin_i * sin_i);
  float cos_t = safe_sqrt(1.f - sin_t * sin_t);
  float r = (n * cos_i - cos_t) / std::max(n * cos_i + cos_t, 1e-12f);
  return std::min(r * r, 1.f);
}

// Marschner's F(eta', eta'', gamma) (appendix B): the unpolarised average.
float fresnel(float eta_perp, float eta_par, float sin_gamma) {
  return 0.5f * (fresnel_s(eta_perp, sin_gamma) + fresnel_p(eta_par, sin_gamma));
}

// A(p, h) (Marschner eqs. 6-9): A(0, h) = F(eta', eta'', gamma_i);
// A(p, h) = (1 - F(gamma_i)) (1 - F'(gamma_t)) F'(gamma_t)^(p-1) T^p with F'
// the internal reflectance (indices 1/eta', 1/eta'') and T the transmittance
// of one internal chord, exp(-sigma_a' 2 cos(gamma_t)), sigma_a' = sigma_a /
// cos(theta_t) (eq. 8 with the chord length, see the header).
// As a MarschnerTerm: weight = the Fresnel factors, kappa = 2 p cos(gamma_t) /
// cos(theta_t) (the chord lengths over which sigma_a acts), so that
// A(p, h) = weight exp(-kappa sigma_a).
MarschnerTerm attenuation_term(int p, float h, const Refraction& r, float inv_cos_theta_t) {
  float f_external = fresnel(r.eta_perp, r.eta_par, h);
  if (p == 0) return {f_external, 0.f};
  float sin_gamma_t = h / r.eta_perp;
  float cos_gamma_t = safe_sqrt(1.f - sin_gamma_t * sin_gamma_t);
  float f_internal = fresnel(1.f / r.eta_perp, 1.f / r.eta_par, sin_gamma_t);
  float through = (1.f - f_external) * (1.f - f_internal);
  if (p == 2) through *= f_internal;
  return {through, 2.f * cos_gamma_t * static_cast<float>(p) * inv_cos_theta_t};
}

Rgb absorb(const MarschnerTerm& t, const Rgb& sigma_a) {
  if (t.kappa == 0.f) return Rgb::Constant(t.weight);
  return t.weight * (-t.kappa * sigma_a).array().exp();
}

// The cubic approximation of the exit azimuth (Marschner eq. 10):
//   phi(p, gamma_i) ~= c1 gamma_i - c3 gamma_i^3 + p pi,
//   c1 = 6 p c / pi - 2, c3 = 8 p c / pi^3, c = asin(1 / eta').
struct ExitCubic {
  float c1;
  float c3;
  float deflection(float gamma) const { return c1 * gamma - c3 * gamma * gamma * gamma; }
  // dphi/dh = dphi/dgamma / cos(gamma), h = sin(gamma).
  float dphi_dh(float gamma) const {
    return (c1 - 3.f * c3 * gamma * gamma) / std::max(std::cos(gamma), 1e-6f);
  }
};

ExitCubic exit_cubic(int p, float eta_perp) {
  float c = std::asin(std::min(1.f / eta_perp, 1.f));
  return {6.f * p * c / kPi - 2.f, 8.f * p * c / (kPi * kPi * kPi)};
}

// Real roots of gamma^3 + P gamma + Q = 0 in [-pi/2, pi/2] (Cardano /
// trigonometric form; double precision, the near-caustic roots need it).
int depressed_cubic_roots(double P, double Q, float roots[3]) {
  double candidates[3];
  int count = 0;
  double discriminant = 0.25 * Q * Q + P * P * P / 27.0;
  if (discriminant > 0.0) {
    double s = std::sqrt(discriminant);
    candidates[count++] = std::cbrt(-0.5 * Q + s) + std::cbrt(-0.5 * Q - s);
  } else {  // three real roots (P < 0)
    double rho = std::sqrt(-P / 3.0);
    double arg = std::clamp(1.5 * Q / P * std::sqrt(-3.0 / P), -1.0, 1.0);
    double angle = std::acos(arg) / 3.0;
    for (int k = 0; k < 3; ++k)
      candidates[count++] = 2.0 * rho * std::cos(angle - 2.0 * kPiD * k / 3.0);
  }
  int kept = 0;
  for (int i = 0; i < count; ++i)
    if (std::abs(candidates[i]) <= 0.5 * kPiD) roots[kept++] = static_cast<float>(candidates[i]);
  return kept;
}

// N_p(p, phi) without the caustic treatment (Marschner eq. 4):
//   sum over the roots gamma_i of phi(p, gamma_i) = phi (mod 2 pi) of
//   A(p, h) / |2 dphi/dh|,
// appended to `out` as terms (A's Fresnel factors over |2 dphi/dh|, its kappa).
// phi in [0, pi] (N_p is even in phi).
void azimuthal_roots(int p, float phi, const Refraction& r, float inv_cos_theta_t,
                     MarschnerTerms& out) {
  const auto push = [&](MarschnerTerm t) {
    if (out.count == MarschnerTerms::kMaxTerms)
      throw InternalError("Marschner: more azimuthal roots than MarschnerTerms holds");
    out.term[out.count++] = t;
  };
  if (p == 0) {
    // The cubic is exact for R: phi = -2 gamma_i, |2 dphi/dh| = 4 / cos(gamma_i).
    float gamma = -0.5f * phi;
    MarschnerTerm t = attenuation_term(0, std::sin(gamma), r, inv_cos_theta_t);
    t.weight *= 0.25f * std::max(std::cos(gamma), 0.f);
    push(t);
    return;
  }
  ExitCubic cubic = exit_cubic(p, r.eta_perp);
  // Largest |deflection| over gamma in [-pi/2, pi/2]: targets beyond it have
  // no root.
  float gamma_max = std::min(safe_sqrt(cubic.c1 / (3.f * cubic.c3)), 0.5f * kPi);
  float reach =
      std::max(std::abs(cubic.deflection(gamma_max)), std::abs(cubic.deflection(0.5f * kPi))) +
      1e-6f;
  float base = wrap_pi(phi - p * kPi);
  for (float offset : {0.f, -2.f * kPi, 2.f * kPi}) {
    float target = base + offset;  // deflection wanted: c1 g - c3 g^3 = target
    if (std::abs(target) > reach) continue;
    float roots[3];
    int n = depressed_cubic_roots(-static_cast<double>(cubic.c1) / cubic.c3,
                                  static_cast<double>(target) / cubic.c3, roots);
    for (int i = 0; i < n; ++i) {
      float h = std::sin(roots[i]);
      float dphi_dh = std::max(std::abs(cubic.dphi_dh(roots[i])), kMinDphiDh);
      MarschnerTerm t = attenuation_term(p, h, r, inv_cos_theta_t);
      t.weight /= 2.f * dphi_dh;
      push(t);
    }
  }
}

// Truncated Gaussian mass on [-pi/2, pi/2] of N(mean, stddev); symmetric in
// mean. Phi(z) = erfc(-z / sqrt 2) / 2.
double normal_cdf(double z) {
  return 0.5 * std::erfc(-z * 0.70710678118654752440);
}

double truncated_mass(double mean, double stddev) {
  double m = std::abs(mean);
  return normal_cdf((0.5 * kPiD - m) / stddev) - normal_cdf((-0.5 * kPiD - m) / stddev);
}

// Inverse standard normal CDF: Acklam's rational approximation refined by
// one Halley step (relative error ~1e-15 over (0, 1)).
double inverse_normal_cdf(double q) {
  static constexpr double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                  -2.759285104469687e+02, 1.383577518672690e+02,
                                  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                  -1.556989798598866e+02, 6.680131188771972e+01,
                                  -1.328068155288572e+01};
  static constexpr double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                  -2.400758277161838e+00, -2.549732539343734e+00,
                                  4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                  2.445134137142996e+00, 3.754408661907416e+00};
  q = std::clamp(q, 1e-300, 1.0 - 1e-16);
  constexpr double kLow = 0.02425;
  double x;
  if (q < kLow) {
    double t = std::sqrt(-2.0 * std::log(q));
    x = (((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) /
        ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1.0);
  } else if (q <= 1.0 - kLow) {
    double t = q - 0.5;
    double r = t * t;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * t /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    double t = std::sqrt(-2.0 * std::log(1.0 - q));
    x = -(((((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]) * t + c[5]) /
        ((((d[0] * t + d[1]) * t + d[2]) * t + d[3]) * t + 1.0);
  }
  double e = normal_cdf(x) - q;
  double u = e * std::sqrt(2.0 * kPiD) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

// Density of the lobe's theta_i: M_p's Gaussian in theta_h = (theta_i +
// theta_o) / 2 is, in theta_i, N(2 alpha_p - theta_o, 2 beta_p), truncated
// to [-pi/2, pi/2] (uniform when its mass there is negligible).
float theta_density(float shift, float width, float theta_o, float theta_i) {
  double mean = 2.0 * shift - theta_o;
  double stddev = 2.0 * width;
  double mass = truncated_mass(mean, stddev);
  if (mass < kMinTruncatedMass) return 1.f / kPi;
  double z = (theta_i - mean) / stddev;
  return static_cast<float>(std::exp(-0.5 * z * z) / (stddev * std::sqrt(2.0 * kPiD) * mass));
}

float sample_theta(float shift, float width, float theta_o, float u) {
  double mean = 2.0 * shift - theta_o;
  double stddev = 2.0 * width;
  double mass = truncated_mass(mean, stddev);
  if (mass < kMinTruncatedMass) return kPi * (u - 0.5f);
  // Draw about |mean| (then mirror) so the CDF differences never cancel.
  double m = std::abs(mean);
  double lo = normal_cdf((-0.5 * kPiD - m) / stddev);
  double hi = normal_cdf((0.5 * kPiD - m) / stddev);
  double theta = m + stddev * inverse_normal_cdf(lo + u * (hi - lo));
  theta = std::clamp(theta, -0.5 * kPiD, 0.5 * kPiD);
  return static_cast<float>(mean < 0.0 ? -theta : theta);
}

// Azimuthal densities of the sampler, phi = |phi_o - phi_i| in [0, pi]
// (each integrates to 1 over phi in [-pi, pi]).
float phi_density(int p, float phi) {
  if (p == 0) return 0.25f * std::max(std::cos(0.5f * phi), 0.f);  // R: backward
  if (p == 1) return 0.25f * std::max(std::sin(0.5f * phi), 0.f);  // TT: forward
  return 0.5f / kPi;                                               // TRT: uniform
}

float sample_phi(int p, float u) {
  float psi = 2.f * std::asin(clamp_unit(2.f * u - 1.f));
  if (p == 0) return psi;
  if (p == 1) return psi + kPi;
  return kPi * (2.f * u - 1.f);
}

float mean(const Rgb& c) {
  return (c[0] + c[1] + c[2]) / 3.f;
}

}  // namespace

void MarschnerOptions::validate() const {
  validate_fields(*this, "marschner");
}

struct MarschnerBsdf::Angles {
  float theta_h;      // (theta_i + theta_o) / 2
  float sin_theta_d;  // theta_d = (theta_o - theta_i) / 2
  float cos_theta_d;
  float phi;    // |phi_o - phi_i| wrapped into [0, pi]
  float phi_h;  // (phi_o + phi_i) / 2, for the eccentricity
  float cos_theta_i;
};

namespace {

template <typename Angles>
Angles make_angles(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) {
  float theta_o = std::asin(clamp_unit(wo.x()));
  float theta_i = std::asin(clamp_unit(wi.x()));
  float theta_d = 0.5f * (theta_o - theta_i);
  float phi_o = std::atan2(wo.y(), wo.z());
  float phi_i = std::atan2(wi.y(), wi.z());
  Angles a;
  a.theta_h = 0.5f * (theta_i + theta_o);
  a.sin_theta_d = std::sin(theta_d);
  // |theta_d| <= pi/2; the clamp keeps 1 / cos^2(theta_d) finite when wo = -wi
  // along the tangent.
  a.cos_theta_d = std::max(std::cos(theta_d), 1e-4f);
  a.phi = std::abs(wrap_pi(phi_o - phi_i));
  a.phi_h = 0.5f * (phi_o + phi_i);
  a.cos_theta_i = safe_sqrt(1.f - clamp_unit(wi.x()) * clamp_unit(wi.x()));
  return a;
}

}  // namespace

MarschnerBsdf::MarschnerBsdf(const MarschnerOptions& options, float /*h: unused*/)
    : options_(options) {
  options_.validate();
  float alpha = options_.cuticle_angle_deg * kDegToRad;
  shift_[0] = alpha;          // alpha_R
  shift_[1] = -0.5f * alpha;  // alpha_TT
  shift_[2] = -1.5f * alpha;  // alpha_TRT
  width_[0] = options_.beta_r_deg * kDegToRad;
  width_[1] = options_.beta_tt_deg * kDegToRad;
  width_[2] = options_.beta_trt_deg * kDegToRad;
  caustic_width_ = options_.caustic_width_deg * kDegToRad;
  // Marschner section 4.3: eta*_1 = 2 (eta - 1) a^2 - eta + 2,
  // eta*_2 = 2 (eta - 1) a^-2 - eta + 2.
  float a2 = options_.eccentricity * options_.eccentricity;
  eta_star_1_ = 2.f * (options_.eta - 1.f) * a2 - options_.eta + 2.f;
  eta_star_2_ = 2.f * (options_.eta - 1.f) / a2 - options_.eta + 2.f;
}

// The terms of N_p(eta'(theta_d), phi) of eq. 3 for lobe p, appended to out.
void MarschnerBsdf::lobe_terms(int p, const Angles& a, MarschnerTerms& out) const {
  const float eta = options_.eta;
  // Eccentricity (section 4.3), TRT only: eta*(phi_h) = ((eta*_1 + eta*_2) +
  // cos(2 phi_h) (eta*_1 - eta*_2)) / 2, phi_h measured from the local z axis
  // (the cross-section's axes are taken along the frame's z and y).
  float eta_2d = eta;
  if (p == 2)
    eta_2d = 0.5f *
             ((eta_star_1_ + eta_star_2_) + std::cos(2.f * a.phi_h) * (eta_star_1_ - eta_star_2_));
  Refraction r = bravais(eta_2d, a.sin_theta_d, a.cos_theta_d);
  // sigma_a' = sigma_a / cos(theta_t), sin(theta_t) = sin(theta_d) / eta.
  float cos_theta_t = safe_sqrt(1.f - a.sin_theta_d * a.sin_theta_d / (eta * eta));
  const float inv_cos_theta_t = 1.f / std::max(cos_theta_t, 1e-4f);
  const int first = out.count;
  azimuthal_roots(p, a.phi, r, inv_cos_theta_t, out);
  if (p == 2) {
    // The TRT caustic (section 4.3, the algorithm of section 5). For
    // eta' < 2 the cubic has dphi/dh = 0 at gamma_c = sqrt(c1 / (3 c3)): its
    // 1/|dphi/dh| singularity is cut out with Gaussian notches of width w_c
    // at +-phi_c and replaced by glints of power k_G gathering the
    // h-interval Delta h = min(Delta h_M, 2 sqrt(2 w_c / |d2phi/dh2(h_c)|)).
    // For eta' >= 2 the two glints have merged at phi = 0 and fade out as
    // t = 1 - smoothstep(2, 2 + Delta eta', eta').
    float h_c = 0.f, phi_c = 0.f, delta_h = options_.caustic_limit, t = 1.f;
    if (r.eta_perp < 2.f) {
      ExitCubic cubic = exit_cubic(2, r.eta_perp);
      float gamma_c = std::min(safe_sqrt(cubic.c1 / (3.f * cubic.c3)), 0.5f * kPi);
      h_c = std::sin(gamma_c);
      phi_c = std::abs(wrap_pi(cubic.deflection(gamma_c)));
      float cos_c = std::max(std::cos(gamma_c), 1e-6f);
      // d2phi/dh2 at dphi/dgamma = 0: (d2phi/dgamma2) / cos^2(gamma).
      float curvature = std::abs(-6.f * cubic.c3 * gamma_c) / (cos_c * cos_c);
      if (curvature > 0.f)
        delta_h = std::min(delta_h, 2.f * std::sqrt(2.f * caustic_width_ / curvature));
    } else {
      t = 1.f - smoothstep(2.f, 2.f + options_.caustic_fade, r.eta_perp);
    }
    float x_minus = wrap_pi(a.phi - phi_c);
    float x_plus = wrap_pi(a.phi + phi_c);
    float w2 = 2.f * caustic_width_ * caustic_width_;
    float notch = (1.f - t * std::exp(-x_minus * x_minus / w2)) *
                  (1.f - t * std::exp(-x_plus * x_plus / w2));
    float glint = t * options_.caustic_power * delta_h *
                  (gaussian(caustic_width_, x_minus) + gaussian(caustic_width_, x_plus));
    for (int k = first; k < out.count; ++k) out.term[k].weight *= notch;
    if (glint != 0.f) {
      if (out.count == MarschnerTerms::kMaxTerms)
        throw InternalError("Marschner: more azimuthal terms than MarschnerTerms holds");
      MarschnerTerm g = attenuation_term(2, h_c, r, inv_cos_theta_t);
      g.weight *= glint;
      out.term[out.count++] = g;
    }
  }
  out.end[p] = std::uint8_t(out.count);
}

void MarschnerBsdf::terms(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi,
                          MarschnerTerms* out) const {
  const Angles a = make_angles<Angles>(wo, wi);
  out->count = 0;
  out->theta_h = a.theta_h;
  // eval = S cos(theta_i), S = sum_p M_p N_p / cos^2(theta_d) (eq. 3).
  out->scale = a.cos_theta_i / (a.cos_theta_d * a.cos_theta_d);
  if (options_.unit_longitudinal) out->scale *= 0.5f;  // a unit density in theta_i (see the header)
  for (int p = 0; p < 3; ++p) lobe_terms(p, a, *out);
}

Rgb MarschnerBsdf::eval_lobe_terms(int p, const MarschnerTerms& t) const {
  float m = gaussian(width_[p], t.theta_h - shift_[p]);  // M_p, eq. 5
  if (m == 0.f) return Rgb::Zero();
  Rgb n = Rgb::Zero();
  for (int k = p == 0 ? 0 : t.end[p - 1]; k < t.end[p]; ++k) n += absorb(t.term[k], options_.sigma_a);
  return (t.scale * m) * n;
}

Rgb MarschnerBsdf::eval(const MarschnerTerms& t) const {
  return eval_lobe_terms(0, t) + eval_lobe_terms(1, t) + eval_lobe_terms(2, t);
}

bool MarschnerBsdf::same_terms(const MarschnerOptions& a, const MarschnerOptions& b) {
  return a.cuticle_angle_deg == b.cuticle_angle_deg && a.eta == b.eta &&
         a.eccentricity == b.eccentricity && a.caustic_power == b.caustic_power &&
         a.caustic_width_deg == b.caustic_width_deg && a.caustic_fade == b.caustic_fade &&
         a.caustic_limit == b.caustic_limit && a.unit_longitudinal == b.unit_longitudinal;
}

Rgb MarschnerBsdf::eval(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  MarschnerTerms t;
  terms(wo, wi, &t);
  return eval(t);
}

Rgb MarschnerBsdf::eval_lobe(Lobe lobe, const Eigen::Vector3f& wo,
                             const Eigen::Vector3f& wi) const {
  MarschnerTerms t;
  terms(wo, wi, &t);
  return eval_lobe_terms(static_cast<int>(lobe), t);
}

// A cheap per-lobe weight: the mean over channels of A_p(h = 0) at
// eta'(theta_o), plus a floor; normalised.
void MarschnerBsdf::lobe_probabilities(float sin_theta_o, float probabilities[3]) const {
  float cos_theta_o = safe_sqrt(1.f - sin_theta_o * sin_theta_o);
  Refraction r = bravais(options_.eta, sin_theta_o, cos_theta_o);
  float eta = options_.eta;
  float cos_theta_t = safe_sqrt(1.f - sin_theta_o * sin_theta_o / (eta * eta));
  const float inv_cos_theta_t = 1.f / std::max(cos_theta_t, 1e-4f);
  float total = 0.f;
  for (int p = 0; p < 3; ++p) {
    probabilities[p] =
        mean(absorb(attenuation_term(p, 0.f, r, inv_cos_theta_t), options_.sigma_a)) +
        kLobeProbabilityFloor;
    total += probabilities[p];
  }
  for (int p = 0; p < 3; ++p) probabilities[p] /= total;
}

HairBsdfSample MarschnerBsdf::sample(const Eigen::Vector3f& wo, const Eigen::Vector4f& u) const {
  float sin_theta_o = clamp_unit(wo.x());
  float theta_o = std::asin(sin_theta_o);
  float probabilities[3];
  lobe_probabilities(sin_theta_o, probabilities);
  int p = u[0] < probabilities[0] ? 0 : (u[0] < probabilities[0] + probabilities[1] ? 1 : 2);
  float theta_i = sample_theta(shift_[p], width_[p], theta_o, u[1]);
  float phi_i = std::atan2(wo.y(), wo.z()) - sample_phi(p, u[2]);  // phi = phi_o - phi_i
  float cos_theta_i = std::cos(theta_i);
  HairBsdfSample s;
  s.wi = Eigen::Vector3f(std::sin(theta_i), cos_theta_i * std::sin(phi_i),
                         cos_theta_i * std::cos(phi_i));
  s.pdf = pdf(wo, s.wi);
  if (!(s.pdf > 0.f) || !std::isfinite(s.pdf)) {
    s.pdf = 0.f;
    return s;  // weight stays zero
  }
  s.weight = eval(wo, s.wi) / s.pdf;
  return s;
}

float MarschnerBsdf::pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  float sin_theta_i = clamp_unit(wi.x());
  float cos_theta_i = safe_sqrt(1.f - sin_theta_i * sin_theta_i);
  if (cos_theta_i < 1e-6f) return 0.f;
  float sin_theta_o = clamp_unit(wo.x());
  float theta_o = std::asin(sin_theta_o);
  float theta_i = std::asin(sin_theta_i);
  float phi = std::abs(wrap_pi(std::atan2(wo.y(), wo.z()) - std::atan2(wi.y(), wi.z())));
  float probabilities[3];
  lobe_probabilities(sin_theta_o, probabilities);
  float density = 0.f;  // in (theta_i, phi); dwi = cos(theta_i) dtheta_i dphi
  for (int p = 0; p < 3; ++p)
    density += probabilities[p] * theta_density(shift_[p], width_[p], theta_o, theta_i) *
               phi_density(p, phi);
  return density / cos_theta_i;
}

}  // namespace hairfab
