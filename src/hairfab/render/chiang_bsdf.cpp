// Chiang, Bitterli, Tappan, Burley, "A Practical and Controllable Hair and
// Fur Model for Production Path Tracing" (EGSR 2016), following pbrt-v4's
// HairBxDF (bxdfs.h / bxdfs.cpp) term by term; see chiang_bsdf.h.
#include "hairfab/render/chiang_bsdf.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kTwoPi = 2.f * kPi;
constexpr float kInvTwoPi = 1.f / kTwoPi;

// M_p switches to its logarithmic form at and below this variance (pbrt).
constexpr float kSmallVariance = 0.1f;
// pbrt clamps the uniform number of the M_p inversion away from 0 (where
// the logarithm would diverge for small v).
constexpr float kMinMpSampleU = 1e-5f;

inline float sqr(float x) {
  return x * x;
}
inline float safe_sqrt(float x) {
  return std::sqrt(std::max(x, 0.f));
}
inline float safe_asin(float x) {
  return std::asin(std::clamp(x, -1.f, 1.f));
}
inline float logistic_cdf(float x, float s) {
  return 1.f / (1.f + std::exp(-x / s));
}

template <int N>
inline float pow_int(float x) {
  float r = 1.f;
  for (int i = 0; i < N; ++i) r *= x;
  return r;
}

bool finite(float x) {
  return std::isfinite(x);
}

}  // namespace

// ---------------------------------------------------------------------------
// Building blocks.

namespace chiang_detail {

float bessel_i0(float x) {
  // I0(x) = sum_k (x^2 / 4)^k / (k!)^2. pbrt stops after 10 terms, which is
  // ~2 % low at x = 12 where log_bessel_i0 hands over to the asymptotic
  // form; summing until the terms are negligible removes that step.
  const float q = 0.25f * x * x;
  float term = 1.f, sum = 1.f;
  for (int k = 1; k < 40; ++k) {
    term *= q / float(k * k);
    sum += term;
    if (term < 1e-8f * sum) break;
  }
  return sum;
}

float log_bessel_i0(float x) {
  // Large-argument expansion I0(x) ~ e^x / sqrt(2 pi x) (1 + 1 / (8x)).
  if (x > 12.f) return x + 0.5f * (-std::log(kTwoPi) + std::log(1.f / x) + 1.f / (8.f * x));
  return std::log(bessel_i0(x));
}

float fresnel_dielectric(float cos_theta_i, float eta) {
  cos_theta_i = std::clamp(cos_theta_i, -1.f, 1.f);
  if (cos_theta_i < 0.f) {  // arriving from inside: swap the media
    eta = 1.f / eta;
    cos_theta_i = -cos_theta_i;
  }
  const float sin2_theta_t = (1.f - sqr(cos_theta_i)) / sqr(eta);  // Snell
  if (sin2_theta_t >= 1.f) return 1.f;                             // total internal reflection
  const float cos_theta_t = safe_sqrt(1.f - sin2_theta_t);
  const float r_parallel = (eta * cos_theta_i - cos_theta_t) / (eta * cos_theta_i + cos_theta_t);
  const float r_perpendicular =
      (cos_theta_i - eta * cos_theta_t) / (cos_theta_i + eta * cos_theta_t);
  return 0.5f * (sqr(r_parallel) + sqr(r_perpendicular));
}

float longitudinal_scattering(float cos_theta_i, float cos_theta_o, float sin_theta_i,
                              float sin_theta_o, float v) {
  // d'Eon et al. 2011:
  //   M_p = csch(1/v) / (2v) exp(-sin(theta_i) sin(theta_o) / v)
  //         I0(cos(theta_i) cos(theta_o) / v),
  // evaluated in the log domain for small v, where sinh and I0 overflow.
  const float a = cos_theta_i * cos_theta_o / v;
  const float b = sin_theta_i * sin_theta_o / v;
  if (v <= kSmallVariance)
    return std::exp(log_bessel_i0(a) - b - 1.f / v + std::numbers::ln2_v<float> +
                    std::log(1.f / (2.f * v)));
  return std::exp(-b) * bessel_i0(a) / (2.f * v * std::sinh(1.f / v));
}

float longitudinal_variance(float beta_m) {
  return sqr(0.726f * beta_m + 0.812f * sqr(beta_m) + 3.7f * pow_int<20>(beta_m));
}

float azimuthal_logistic_scale(float beta_n) {
  constexpr float kSqrtPiOver8 = 0.626657069f;
  return kSqrtPiOver8 * (0.265f * beta_n + 1.194f * sqr(beta_n) + 5.372f * pow_int<22>(beta_n));
}

float trimmed_logistic(float x, float s) {
  // Logistic density e^{-|x|/s} / (s (1 + e^{-|x|/s})^2) over [-pi, pi].
  const float e = std::exp(-std::abs(x) / s);
  const float density = e / (s * sqr(1.f + e));
  return density / (logistic_cdf(kPi, s) - logistic_cdf(-kPi, s));
}

float sample_trimmed_logistic(float u, float s) {
  const float cdf_lo = logistic_cdf(-kPi, s);
  const float mass = logistic_cdf(kPi, s) - cdf_lo;
  const float x = -s * std::log(1.f / (u * mass + cdf_lo) - 1.f);
  return std::isnan(x) ? 0.f : std::clamp(x, -kPi, kPi);
}

float exit_azimuth(int p, float gamma_o, float gamma_t) {
  // Marschner et al. 2003: the deflection of a ray of offset h after p
  // internal segments, Phi(p, h) = 2 p gamma_t - 2 gamma_o + p pi.
  return 2.f * float(p) * gamma_t - 2.f * gamma_o + float(p) * kPi;
}

}  // namespace chiang_detail

using namespace chiang_detail;

// ---------------------------------------------------------------------------
// Options.

void ChiangOptions::validate() const {
  validate_fields(*this, "chiang");
}

// ---------------------------------------------------------------------------
// The model.

ChiangBsdf::ChiangBsdf(const ChiangOptions& options, float h) : options_(options), h_(h) {
  options_.validate();
  if (!finite(h) || h < -1.f || h > 1.f)
    throw InvalidArgument("h", "must be in [-1, 1], got " + std::to_string(h));
  gamma_o_ = safe_asin(h);

  // Longitudinal variances (Chiang sec. 4): TT is narrowed by refraction
  // focusing (v / 4), TRT and longer paths widened (4 v).
  v_[0] = longitudinal_variance(options_.beta_m);
  v_[1] = 0.25f * v_[0];
  v_[2] = 4.f * v_[0];
  for (int p = 3; p <= kMaxLobe; ++p) v_[p] = v_[2];
  for (int p = 0; p <= kMaxLobe; ++p) {
    const float v = v_[p];
    mp_norm_[p] = v <= kSmallVariance
                      ? -1.f / v + std::numbers::ln2_v<float> + std::log(1.f / (2.f * v))
                      : 1.f / (2.f * v * std::sinh(1.f / v));
  }

  logistic_scale_ = azimuthal_logistic_scale(options_.beta_n);
  logistic_trim_norm_ =
      1.f / (logistic_cdf(kPi, logistic_scale_) - logistic_cdf(-kPi, logistic_scale_));

  // Cuticle tilt: sin / cos of alpha, 2 alpha, 4 alpha by double angles.
  std::array<float, 3> sin_k, cos_k;  // k alpha for k = 1, 2, 4
  sin_k[0] = std::sin(options_.alpha_degrees * (kPi / 180.f));
  cos_k[0] = safe_sqrt(1.f - sqr(sin_k[0]));
  for (int i = 1; i < 3; ++i) {
    sin_k[i] = 2.f * cos_k[i - 1] * sin_k[i - 1];
    cos_k[i] = sqr(cos_k[i - 1]) - sqr(sin_k[i - 1]);
  }
  // theta_o' = theta_o - 2 alpha (R), + alpha (TT), + 4 alpha (TRT).
  tilt_sin_ = {-sin_k[1], sin_k[0], sin_k[2]};
  tilt_cos_ = {cos_k[1], cos_k[0], cos_k[2]};
}

struct ChiangBsdf::OutgoingTerms {
  float sin_theta_o, cos_theta_o, phi_o;
  float gamma_t;
  LobeColors attenuation;       // A_p
  LobeValues lobe_probability;  // channel mean of A_p, normalised
  // sin / cos of the tilted theta_o' per explicit lobe.
  std::array<float, kMaxLobe> sin_theta_op, cos_theta_op;
};

ChiangBsdf::OutgoingTerms ChiangBsdf::outgoing_terms(const Eigen::Vector3f& wo) const {
  OutgoingTerms out;
  const float eta = options_.eta;
  out.sin_theta_o = std::clamp(wo.x(), -1.f, 1.f);
  out.cos_theta_o = safe_sqrt(1.f - sqr(out.sin_theta_o));
  out.phi_o = std::atan2(wo.z(), wo.y());

  // Refraction into the fibre. Longitudinally: sin(theta_t) = sin(theta_o)
  // / eta. In the normal plane the projected ray obeys Snell's law with
  // Bravais' index eta' = sqrt(eta^2 - sin^2(theta_o)) / cos(theta_o), so
  // sin(gamma_t) = h / eta'.
  const float sin_theta_t = out.sin_theta_o / eta;
  const float cos_theta_t = safe_sqrt(1.f - sqr(sin_theta_t));
  const float eta_prime = safe_sqrt(sqr(eta) - sqr(out.sin_theta_o)) / out.cos_theta_o;
  const float sin_gamma_t = h_ / eta_prime;  // eta' = inf at theta_o = 90 deg: 0
  const float cos_gamma_t = safe_sqrt(1.f - sqr(sin_gamma_t));
  out.gamma_t = safe_asin(sin_gamma_t);

  // Transmittance of one internal segment, of length 2 cos(gamma_t) in the
  // normal plane (unit radius), 2 cos(gamma_t) / cos(theta_t) in 3D.
  const float path = 2.f * cos_gamma_t / cos_theta_t;
  const Rgb transmittance = (-options_.sigma_a * path).array().exp().matrix();

  // Attenuations (Marschner et al. 2003; Chiang sec. 3): Fresnel at the
  // entry with the incidence cosine cos(theta_o) cos(gamma_o),
  //   A_0 = f,  A_1 = (1 - f)^2 T,  A_p = A_{p-1} f T,
  // and the residual of all p >= p_max summed as a geometric series,
  //   A_{p_max} = A_{p_max - 1} f T / (1 - f T).
  const float cos_gamma_o = safe_sqrt(1.f - sqr(h_));
  const float f = fresnel_dielectric(out.cos_theta_o * cos_gamma_o, eta);
  LobeColors& a = out.attenuation;
  a[0] = Rgb::Constant(f);
  a[1] = sqr(1.f - f) * transmittance;
  for (int p = 2; p < kMaxLobe; ++p) a[p] = f * a[p - 1].cwiseProduct(transmittance);
  for (int c = 0; c < 3; ++c) {
    const float ft = f * transmittance[c];
    a[kMaxLobe][c] = ft < 1.f ? a[kMaxLobe - 1][c] * ft / (1.f - ft) : 0.f;
  }

  // Lobe selection probabilities: channel mean of A_p (pbrt's Average()).
  float total = 0.f;
  for (int p = 0; p <= kMaxLobe; ++p) {
    out.lobe_probability[p] = a[p].mean();
    total += out.lobe_probability[p];
  }
  for (int p = 0; p <= kMaxLobe; ++p)
    out.lobe_probability[p] = total > 0.f ? out.lobe_probability[p] / total : 0.f;

  // Cuticle tilt applied to theta_o for the explicit lobes.
  for (int p = 0; p < kMaxLobe; ++p) {
    out.sin_theta_op[p] = out.sin_theta_o * tilt_cos_[p] + out.cos_theta_o * tilt_sin_[p];
    out.cos_theta_op[p] = out.cos_theta_o * tilt_cos_[p] - out.sin_theta_o * tilt_sin_[p];
  }
  return out;
}

void ChiangBsdf::evaluate(const OutgoingTerms& out, float sin_theta_i, float cos_theta_i,
                          float dphi, Rgb* value, float* density, LobeValues* lobes) const {
  Rgb sum = Rgb::Zero();
  float pdf_sum = 0.f;
  for (int p = 0; p <= kMaxLobe; ++p) {
    // M_p (d'Eon et al. 2011) with the precomputed normalisation; the
    // residual lobe uses the untilted theta_o.
    const bool explicit_lobe = p < kMaxLobe;
    const float sin_o = explicit_lobe ? out.sin_theta_op[p] : out.sin_theta_o;
    // |cos|: a tilt past the pole is the same cone seen from the other side.
    const float cos_o = explicit_lobe ? std::abs(out.cos_theta_op[p]) : out.cos_theta_o;
    const float v = v_[p];
    const float a = cos_theta_i * cos_o / v;
    const float b = sin_theta_i * sin_o / v;
    const float mp = v <= kSmallVariance ? std::exp(log_bessel_i0(a) - b + mp_norm_[p])
                                         : std::exp(-b) * bessel_i0(a) * mp_norm_[p];
    // N_p: trimmed logistic around the exit azimuth (Chiang sec. 4);
    // uniform for the residual.
    float np = kInvTwoPi;
    if (explicit_lobe) {
      const float d = std::remainder(dphi - exit_azimuth(p, gamma_o_, out.gamma_t), kTwoPi);
      const float e = std::exp(-std::abs(d) / logistic_scale_);
      np = e / (logistic_scale_ * sqr(1.f + e)) * logistic_trim_norm_;
    }
    const float directional = mp * np;
    if (lobes) (*lobes)[p] = directional;
    if (value) sum += directional * out.attenuation[p];
    pdf_sum += directional * out.lobe_probability[p];
  }
  if (value) *value = sum;
  if (density) *density = pdf_sum;
}

namespace {

struct IncomingAngles {
  float sin_theta, cos_theta, phi;
};

IncomingAngles incoming_angles(const Eigen::Vector3f& wi) {
  IncomingAngles in;
  in.sin_theta = std::clamp(wi.x(), -1.f, 1.f);
  in.cos_theta = safe_sqrt(1.f - sqr(in.sin_theta));
  in.phi = std::atan2(wi.z(), wi.y());
  return in;
}

}  // namespace

Rgb ChiangBsdf::eval(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  const OutgoingTerms out = outgoing_terms(wo);
  const IncomingAngles in = incoming_angles(wi);
  Rgb value;
  evaluate(out, in.sin_theta, in.cos_theta, in.phi - out.phi_o, &value, nullptr, nullptr);
  return value;
}

float ChiangBsdf::pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const {
  const OutgoingTerms out = outgoing_terms(wo);
  const IncomingAngles in = incoming_angles(wi);
  float density;
  evaluate(out, in.sin_theta, in.cos_theta, in.phi - out.phi_o, nullptr, &density, nullptr);
  return density;
}

ChiangBsdf::LobeColors ChiangBsdf::attenuations(const Eigen::Vector3f& wo) const {
  return outgoing_terms(wo).attenuation;
}

ChiangBsdf::LobeValues ChiangBsdf::lobe_distributions(const Eigen::Vector3f& wo,
                                                      const Eigen::Vector3f& wi) const {
  const OutgoingTerms out = outgoing_terms(wo);
  const IncomingAngles in = incoming_angles(wi);
  LobeValues lobes;
  float density;
  evaluate(out, in.sin_theta, in.cos_theta, in.phi - out.phi_o, nullptr, &density, &lobes);
  return lobes;
}

HairBsdfSample ChiangBsdf::sample(const Eigen::Vector3f& wo, const Eigen::Vector4f& u) const {
  const OutgoingTerms out = outgoing_terms(wo);

  // Lobe p with probability proportional to A_p.
  int p = 0;
  {
    float cdf = 0.f;
    for (p = 0; p < kMaxLobe; ++p) {
      cdf += out.lobe_probability[p];
      if (u[0] < cdf) break;
    }
  }
  const bool explicit_lobe = p < kMaxLobe;
  const float sin_o = explicit_lobe ? out.sin_theta_op[p] : out.sin_theta_o;
  const float cos_o = explicit_lobe ? out.cos_theta_op[p] : out.cos_theta_o;

  // theta_i from M_p (d'Eon et al. 2013): a direction around the specular
  // cone -theta_o' with cos of its angle to the cone axis
  //   cos = 1 + v ln(u + (1 - u) e^{-2/v}),
  // at a uniform angle 2 pi u' around it; its x component is sin(theta_i).
  const float v = v_[p];
  const float cos_t =
      1.f + v * std::log(std::max(u[1], kMinMpSampleU) + (1.f - u[1]) * std::exp(-2.f / v));
  const float sin_t = safe_sqrt(1.f - sqr(cos_t));
  const float cos_around = std::cos(kTwoPi * u[2]);
  const float sin_theta_i = std::clamp(-cos_t * sin_o + sin_t * cos_around * cos_o, -1.f, 1.f);
  const float cos_theta_i = safe_sqrt(1.f - sqr(sin_theta_i));

  // dphi from N_p: the exit azimuth plus a trimmed logistic deviate.
  const float dphi = explicit_lobe ? exit_azimuth(p, gamma_o_, out.gamma_t) +
                                         sample_trimmed_logistic(u[3], logistic_scale_)
                                   : kTwoPi * u[3];
  const float phi_i = out.phi_o + dphi;

  HairBsdfSample s;
  s.wi = Eigen::Vector3f(sin_theta_i, cos_theta_i * std::cos(phi_i), cos_theta_i * std::sin(phi_i));
  Rgb value;
  evaluate(out, sin_theta_i, cos_theta_i, dphi, &value, &s.pdf, nullptr);
  if (s.pdf > 0.f && std::isfinite(s.pdf)) {
    s.weight = value / s.pdf;
  } else {
    s.pdf = 0.f;
    s.weight = Rgb::Zero();
  }
  return s;
}

}  // namespace hairfab
