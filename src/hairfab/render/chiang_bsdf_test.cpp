// Tests of the Chiang et al. 2016 hair model (chiang_bsdf.h), after
// pbrt-v4's bxdfs_test.cpp hair tests: white furnace (energy conservation),
// absorption, the reciprocity that the model has, pdf normalisation and
// consistency with sample(), and a chi-square test of sample() against
// pdf() on a (sin theta, phi) grid.
#include "hairfab/render/chiang_bsdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "hairfab/render/melanin.h"
#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

constexpr double kPi = std::numbers::pi;

// Uniform sphere direction in the fibre frame (x = sin theta).
Eigen::Vector3f sphere_direction(double u1, double u2) {
  const double x = 1.0 - 2.0 * u1;
  const double r = std::sqrt(std::max(0.0, 1.0 - x * x));
  const double phi = 2.0 * kPi * u2;
  return Eigen::Vector3f(float(x), float(r * std::cos(phi)), float(r * std::sin(phi)));
}

Eigen::Vector3f random_direction(Rng& rng) {
  return sphere_direction(rng.uniform(), rng.uniform());
}

Eigen::Vector4f random_u(Rng& rng) {
  return Eigen::Vector4f(float(rng.uniform()), float(rng.uniform()), float(rng.uniform()),
                         float(rng.uniform()));
}

// Integral over the sphere of f(wi) by jittered stratified uniform
// sampling, n x n strata in (sin theta, phi).
template <typename Result, typename Integrand>
Result integrate_over_sphere(Integrand f, Result zero, int n, std::uint64_t seed) {
  Rng rng(seed);
  Result sum = zero;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      sum += f(sphere_direction((i + rng.uniform()) / n, (j + rng.uniform()) / n));
  return Result(sum * (4.0 * kPi / (double(n) * n)));
}

Eigen::Vector3d integrate_eval(const ChiangBsdf& bsdf, const Eigen::Vector3f& wo, int n,
                               std::uint64_t seed) {
  return integrate_over_sphere(
      [&](const Eigen::Vector3f& wi) -> Eigen::Vector3d {
        return bsdf.eval(wo, wi).cast<double>();
      },
      Eigen::Vector3d::Zero().eval(), n, seed);
}

double integrate_pdf(const ChiangBsdf& bsdf, const Eigen::Vector3f& wo, int n, std::uint64_t seed) {
  return integrate_over_sphere([&](const Eigen::Vector3f& wi) { return double(bsdf.pdf(wo, wi)); },
                               0.0, n, seed);
}

// Mean of sample().weight over n draws; fails the test on a non-finite
// weight.
Eigen::Vector3d sampled_albedo(const ChiangBsdf& bsdf, const Eigen::Vector3f& wo, int n,
                               std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const HairBsdfSample s = bsdf.sample(wo, random_u(rng));
    EXPECT_TRUE(s.weight.allFinite() && std::isfinite(s.pdf)) << "wo " << wo.transpose();
    if (!s.weight.allFinite()) return Eigen::Vector3d::Constant(NAN);
    sum += s.weight.cast<double>();
  }
  return sum / n;
}

Rgb attenuation_sum(const ChiangBsdf& bsdf, const Eigen::Vector3f& wo) {
  Rgb sum = Rgb::Zero();
  for (const Rgb& a : bsdf.attenuations(wo)) sum += a;
  return sum;
}

ChiangOptions white_options(float beta_m, float beta_n) {
  ChiangOptions o;
  o.beta_m = beta_m;
  o.beta_n = beta_n;
  o.sigma_a = Rgb::Zero();
  return o;
}

// ---------------------------------------------------------------------------

TEST(ChiangBsdf, WhiteFurnaceUniformSampling) {
  // sigma_a = 0: the integral of eval over the sphere is 1 for every wo.
  // Smooth fibres (beta 0.1) have lobes about one stratum wide at 160^2
  // strata, so they get 400^2 (800^2 when both betas are 0.1: the estimate
  // there is still +-1.5 % at 400^2, and 0.998 at 3200^2).
  Rng rng(1);
  const std::vector<Eigen::Vector3f> wos = {
      random_direction(rng), Eigen::Vector3f(0.6f, 0.f, 0.8f),
      Eigen::Vector3f(0.958f, -0.2736f, 0.0866f).normalized()};  // near grazing
  struct Roughness {
    float beta_m, beta_n;
  };
  std::vector<Roughness> roughness;
  for (float beta_m : {0.3f, 0.6f, 0.9f})
    for (float beta_n : {0.3f, 0.6f, 0.9f}) roughness.push_back({beta_m, beta_n});
  for (Roughness r : {Roughness{0.1f, 0.1f}, {0.1f, 0.6f}, {0.6f, 0.1f}, {0.1f, 1.f}})
    roughness.push_back(r);
  double worst = 0.0;
  for (const Roughness& r : roughness) {
    const bool smooth = std::min(r.beta_m, r.beta_n) < 0.2f;
    for (float h : smooth ? std::vector<float>{-0.7f, 0.5f} : std::vector<float>{-0.7f, 0.f, 0.5f})
      for (std::size_t k = smooth ? 1 : 0; k < wos.size(); ++k) {
        const Eigen::Vector3f& wo = wos[k];
        const ChiangBsdf bsdf(white_options(r.beta_m, r.beta_n), h);
        const bool smoothest = std::max(r.beta_m, r.beta_n) < 0.2f;
        const Eigen::Vector3d albedo = integrate_eval(bsdf, wo,
                                                      smoothest ? 800
                                                      : smooth  ? 400
                                                                : 160,
                                                      7);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(albedo[c], 1.0, 0.02) << "beta_m " << r.beta_m << " beta_n " << r.beta_n
                                            << " h " << h << " wo " << wo.transpose();
          worst = std::max(worst, std::abs(albedo[c] - 1.0));
        }
        // Without absorption the attenuations sum to exactly 1.
        EXPECT_NEAR(attenuation_sum(bsdf, wo).mean(), 1.f, 1e-5f);
      }
  }
  std::printf("white furnace, uniform sampling: max |albedo - 1| = %.4f\n", worst);
}

TEST(ChiangBsdf, WhiteFurnaceImportanceSampling) {
  Rng rng(2);
  double worst = 0.0;
  for (float beta_m : {0.1f, 0.3f, 0.6f, 0.9f})
    for (float beta_n : {0.1f, 0.3f, 0.6f, 0.9f})
      for (float h : {-0.9f, 0.f, 0.4f}) {
        const Eigen::Vector3f wo = random_direction(rng);
        const ChiangBsdf bsdf(white_options(beta_m, beta_n), h);
        const Eigen::Vector3d albedo = sampled_albedo(bsdf, wo, 4000, 11);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(albedo[c], 1.0, 0.02)
              << "beta_m " << beta_m << " beta_n " << beta_n << " h " << h;
          worst = std::max(worst, std::abs(albedo[c] - 1.0));
        }
      }
  std::printf("white furnace, importance sampling: max |mean weight - 1| = %.5f\n", worst);
}

TEST(ChiangBsdf, AbsorptionLowersAlbedoMonotonically) {
  Rng rng(3);
  const Eigen::Vector3f wo = random_direction(rng);
  for (float h : {-0.5f, 0.2f}) {
    Rgb previous_exact = Rgb::Ones();
    Eigen::Vector3d previous_mc = Eigen::Vector3d::Ones();
    for (float eumelanin : {0.25f, 0.5f, 1.f, 2.f, 4.f, 8.f}) {
      ChiangOptions o;
      o.sigma_a = chiang_sigma_a_from_melanin(eumelanin, 0.f);
      const ChiangBsdf bsdf(o, h);
      const Rgb exact = attenuation_sum(bsdf, wo);  // integral of eval = sum of A_p
      // Same random numbers for every concentration (common random numbers).
      const Eigen::Vector3d mc = sampled_albedo(bsdf, wo, 20000, 5);
      const Eigen::Vector3d uniform = integrate_eval(bsdf, wo, 160, 9);
      for (int c = 0; c < 3; ++c) {
        EXPECT_LT(exact[c], 1.f);
        EXPECT_LT(exact[c], previous_exact[c]) << "eumelanin " << eumelanin;
        EXPECT_LT(mc[c], previous_mc[c]) << "eumelanin " << eumelanin;
        EXPECT_NEAR(mc[c], exact[c], 0.02 * exact[c] + 1e-3) << "eumelanin " << eumelanin;
        EXPECT_NEAR(uniform[c], exact[c], 0.02 * exact[c] + 1e-3) << "eumelanin " << eumelanin;
      }
      // Eumelanin absorbs blue most: brown hair reflects red > green > blue.
      EXPECT_GT(exact[0], exact[1]);
      EXPECT_GT(exact[1], exact[2]);
      previous_exact = exact;
      previous_mc = mc;
    }
  }
}

TEST(ChiangBsdf, LongitudinalFunctionIsSymmetricAndNormalised) {
  Rng rng(4);
  for (float v : {0.005f, 0.05f, 0.1f, 0.3f, 1.f}) {
    for (int k = 0; k < 50; ++k) {
      const float ti = float((rng.uniform() - 0.5) * kPi), to = float((rng.uniform() - 0.5) * kPi);
      const float a = chiang_detail::longitudinal_scattering(std::cos(ti), std::cos(to),
                                                             std::sin(ti), std::sin(to), v);
      const float b = chiang_detail::longitudinal_scattering(std::cos(to), std::cos(ti),
                                                             std::sin(to), std::sin(ti), v);
      EXPECT_FLOAT_EQ(a, b);
    }
    // integral over theta_i of M_p cos(theta_i) = 1 (midpoint rule).
    for (float to : {-1.2f, -0.3f, 0.f, 0.7f, 1.5f}) {
      const int n = 20000;
      double sum = 0.0;
      for (int i = 0; i < n; ++i) {
        const double ti = -kPi / 2 + kPi * (i + 0.5) / n;
        sum += chiang_detail::longitudinal_scattering(float(std::cos(ti)), std::cos(to),
                                                      float(std::sin(ti)), std::sin(to), v) *
               std::cos(ti);
      }
      EXPECT_NEAR(sum * kPi / n, 1.0, 0.01) << "v " << v << " theta_o " << to;
    }
  }
}

TEST(ChiangBsdf, ReciprocityOfTheDirectionalTerms) {
  // The model is not reciprocal as a whole: A_p and gamma_t depend on
  // theta_o only and the cuticle tilt shifts theta_o (pbrt's Hair
  // Reciprocity test is disabled, #if 0, for this reason). What holds: with
  // alpha = 0 and h = 0 every lobe's M_p N_p is symmetric in (wo, wi), and
  // the full eval is symmetric where A_p agrees, i.e. |theta_i| = |theta_o|.
  Rng rng(5);
  ChiangOptions o;
  o.alpha_degrees = 0.f;
  for (int k = 0; k < 200; ++k) {
    o.beta_m = float(0.1 + 0.9 * rng.uniform());
    o.beta_n = float(0.1 + 0.9 * rng.uniform());
    o.sigma_a = chiang_sigma_a_from_melanin(float(0.3 + 7.7 * rng.uniform()), 0.f);
    const ChiangBsdf bsdf(o, 0.f);
    const Eigen::Vector3f wo = random_direction(rng), wi = random_direction(rng);
    const auto a = bsdf.lobe_distributions(wo, wi);
    const auto b = bsdf.lobe_distributions(wi, wo);
    for (int p = 0; p <= ChiangBsdf::kMaxLobe; ++p)
      EXPECT_NEAR(a[p], b[p], 1e-4f * std::max(a[p], b[p]) + 1e-30f) << "lobe " << p;

    // wi on the same cone |theta_i| = |theta_o|, random azimuth, either side.
    const float phi = float(2.0 * kPi * rng.uniform());
    const float r = std::sqrt(std::max(0.f, 1.f - wo.x() * wo.x()));
    const float sign = rng.uniform() < 0.5 ? -1.f : 1.f;
    const Eigen::Vector3f wc(sign * wo.x(), r * std::cos(phi), r * std::sin(phi));
    const Rgb f = bsdf.eval(wo, wc), g = bsdf.eval(wc, wo);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], g[c], 1e-4f * std::max(f[c], g[c]) + 1e-30f);
  }
}

TEST(ChiangBsdf, PdfIntegratesToOne) {
  Rng rng(6);
  double worst = 0.0;
  int config = 0;
  for (float beta_m : {0.1f, 0.4f, 0.9f})
    for (float beta_n : {0.1f, 0.5f, 1.f}) {
      const float eumelanin = std::array<float, 3>{0.f, 1.3f, 8.f}[config++ % 3];
      ChiangOptions o;
      o.beta_m = beta_m;
      o.beta_n = beta_n;
      o.sigma_a = chiang_sigma_a_from_melanin(eumelanin, 0.f);
      const ChiangBsdf bsdf(o, float(rng.uniform(-1.0, 1.0)));
      const Eigen::Vector3f wo = random_direction(rng);
      const bool smooth = std::min(beta_m, beta_n) < 0.2f;
      const double integral = integrate_pdf(bsdf, wo, smooth ? 400 : 160, 3);
      EXPECT_NEAR(integral, 1.0, 0.02) << "beta_m " << beta_m << " beta_n " << beta_n;
      worst = std::max(worst, std::abs(integral - 1.0));
    }
  std::printf("pdf normalisation: max |integral - 1| = %.4f\n", worst);
}

TEST(ChiangBsdf, SampleIsConsistentWithEvalAndPdf) {
  Rng rng(7);
  for (int k = 0; k < 20000; ++k) {
    ChiangOptions o;
    o.beta_m = float(0.05 + 0.95 * rng.uniform());
    o.beta_n = float(0.05 + 0.95 * rng.uniform());
    o.alpha_degrees = float(rng.uniform(-5.0, 5.0));
    o.sigma_a = chiang_sigma_a_from_melanin(float(8.0 * rng.uniform()), float(rng.uniform()));
    const ChiangBsdf bsdf(o, float(rng.uniform(-1.0, 1.0)));
    const Eigen::Vector3f wo = random_direction(rng);
    const HairBsdfSample s = bsdf.sample(wo, random_u(rng));
    ASSERT_TRUE(s.weight.allFinite());
    ASSERT_GT(s.pdf, 0.f);
    EXPECT_NEAR(s.wi.norm(), 1.f, 1e-5f);
    if (std::abs(s.wi.x()) > 0.9999f) continue;  // azimuth ill-defined at the poles
    const float pdf = bsdf.pdf(wo, s.wi);
    EXPECT_NEAR(pdf, s.pdf, 1e-3f * s.pdf) << "wo " << wo.transpose();
    const Rgb f = bsdf.eval(wo, s.wi);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(s.weight[c], f[c] / s.pdf, 1e-3f * (f[c] / s.pdf) + 1e-6f);
  }
}

TEST(ChiangBsdf, AzimuthConventionOfTheReflectionLobe) {
  // Pins the convention documented in chiang_bsdf.h: with pbrt's azimuth
  // atan2(w.z, w.y) the R lobe peaks at dphi = -2 gamma_o, the mirror
  // reflection off a normal at phi_o - gamma_o (the TT lobe, through the
  // fibre, near dphi = pi for h = 0).
  ChiangOptions o;
  o.beta_n = 0.2f;
  const float h = 0.5f, gamma_o = std::asin(h);
  const ChiangBsdf bsdf(o, h);
  const Eigen::Vector3f wo(0.f, 1.f, 0.f);  // phi_o = 0, theta_o = 0
  float best_phi = 0.f, best = -1.f;
  for (int k = 0; k < 3600; ++k) {
    const float phi = float(-kPi + 2.0 * kPi * (k + 0.5) / 3600);
    const float r =
        bsdf.lobe_distributions(wo, Eigen::Vector3f(0.f, std::cos(phi), std::sin(phi)))[0];
    if (r > best) best = r, best_phi = phi;
  }
  EXPECT_NEAR(best_phi, -2.f * gamma_o, 2e-3f);
}

TEST(ChiangBsdf, FiniteAtGrazingAndPolarDirections) {
  const ChiangBsdf bsdf(ChiangOptions{}, 0.3f);
  const ChiangBsdf white(white_options(0.3f, 0.3f), 1.f);
  const std::vector<Eigen::Vector3f> dirs = {
      {1.f, 0.f, 0.f}, {-1.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, {0.f, 0.f, 1.f}, {0.f, 0.f, -1.f}};
  Rng rng(8);
  for (const ChiangBsdf* b : {&bsdf, &white})
    for (const Eigen::Vector3f& wo : dirs) {
      for (const Eigen::Vector3f& wi : dirs) {
        EXPECT_TRUE(b->eval(wo, wi).allFinite());
        EXPECT_TRUE(std::isfinite(b->pdf(wo, wi)));
      }
      for (int k = 0; k < 100; ++k) {
        const HairBsdfSample s = b->sample(wo, random_u(rng));
        EXPECT_TRUE(s.weight.allFinite() && std::isfinite(s.pdf) && s.wi.allFinite());
      }
      for (const Eigen::Vector4f& u :
           {Eigen::Vector4f(0.f, 0.f, 0.f, 0.f),
            Eigen::Vector4f(0.9999999f, 0.9999999f, 0.9999999f, 0.9999999f)}) {
        const HairBsdfSample s = b->sample(wo, u);
        EXPECT_TRUE(s.weight.allFinite() && std::isfinite(s.pdf) && s.wi.allFinite());
      }
    }
}

// A literal, double-precision transcription of pbrt-v4's HairBxDF::f() (times
// |wi.z|, i.e. its fsum) and PDF(), to check the optimised implementation
// term by term (only I0 differs: a converged series instead of 10 terms).
struct PbrtReference {
  double h, eta, beta_m, beta_n, alpha;
  Eigen::Vector3d sigma_a;

  static double i0(double x) {
    double term = 1.0, sum = 1.0;
    for (int k = 1; k < 200; ++k) {
      term *= x * x / 4.0 / (double(k) * k);
      sum += term;
    }
    return sum;
  }
  static double log_i0(double x) {
    return x > 12 ? x + 0.5 * (-std::log(2 * kPi) + std::log(1 / x) + 1 / (8 * x))
                  : std::log(i0(x));
  }
  static double mp(double ci, double co, double si, double so, double v) {
    double a = ci * co / v, b = si * so / v;
    return v <= .1 ? std::exp(log_i0(a) - b - 1 / v + 0.6931 + std::log(1 / (2 * v)))
                   : std::exp(-b) * i0(a) / (std::sinh(1 / v) * 2 * v);
  }
  static double fr(double c, double eta) {
    double s2t = (1 - c * c) / (eta * eta);
    if (s2t >= 1) return 1;
    double ct = std::sqrt(1 - s2t);
    double rpa = (eta * c - ct) / (eta * c + ct), rpe = (c - eta * ct) / (c + eta * ct);
    return (rpa * rpa + rpe * rpe) / 2;
  }
  static double logistic(double x, double s) {
    x = std::abs(x);
    return std::exp(-x / s) / (s * std::pow(1 + std::exp(-x / s), 2));
  }
  static double cdf(double x, double s) { return 1 / (1 + std::exp(-x / s)); }

  // value (RGB) and pdf
  std::pair<Eigen::Vector3d, double> operator()(const Eigen::Vector3d& wo,
                                                const Eigen::Vector3d& wi) const {
    double v[4];
    v[0] = std::pow(0.726 * beta_m + 0.812 * beta_m * beta_m + 3.7 * std::pow(beta_m, 20), 2);
    v[1] = .25 * v[0];
    v[2] = v[3] = 4 * v[0];
    double s =
        0.626657069 * (0.265 * beta_n + 1.194 * beta_n * beta_n + 5.372 * std::pow(beta_n, 22));
    double s2k[3], c2k[3];
    s2k[0] = std::sin(alpha * kPi / 180);
    c2k[0] = std::sqrt(1 - s2k[0] * s2k[0]);
    for (int i = 1; i < 3; ++i) {
      s2k[i] = 2 * c2k[i - 1] * s2k[i - 1];
      c2k[i] = c2k[i - 1] * c2k[i - 1] - s2k[i - 1] * s2k[i - 1];
    }
    double so = wo.x(), co = std::sqrt(std::max(0.0, 1 - so * so)), po = std::atan2(wo.z(), wo.y());
    double si = wi.x(), ci = std::sqrt(std::max(0.0, 1 - si * si)),
           pi_ = std::atan2(wi.z(), wi.y());
    double st = so / eta, ct = std::sqrt(1 - st * st);
    double etap = std::sqrt(eta * eta - so * so) / co;
    double sgt = h / etap, cgt = std::sqrt(1 - sgt * sgt), gt = std::asin(sgt);
    double go = std::asin(h);
    Eigen::Vector3d T = (-sigma_a * (2 * cgt / ct)).array().exp();
    double f = fr(co * std::sqrt(1 - h * h), eta);
    Eigen::Vector3d ap[4];
    ap[0] = Eigen::Vector3d::Constant(f);
    ap[1] = (1 - f) * (1 - f) * T;
    ap[2] = f * ap[1].cwiseProduct(T);
    ap[3] = (ap[2] * f).cwiseProduct(T).cwiseQuotient((Eigen::Vector3d::Ones() - f * T));
    double total = 0;
    for (auto& a : ap) total += a.mean();
    double phi = pi_ - po;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double pdf = 0;
    for (int p = 0; p < 3; ++p) {
      double sp, cp;
      if (p == 0) {
        sp = so * c2k[1] - co * s2k[1];
        cp = co * c2k[1] + so * s2k[1];
      } else if (p == 1) {
        sp = so * c2k[0] + co * s2k[0];
        cp = co * c2k[0] - so * s2k[0];
      } else {
        sp = so * c2k[2] + co * s2k[2];
        cp = co * c2k[2] - so * s2k[2];
      }
      cp = std::abs(cp);
      double dphi = phi - (2 * p * gt - 2 * go + p * kPi);
      while (dphi > kPi) dphi -= 2 * kPi;
      while (dphi < -kPi) dphi += 2 * kPi;
      double np = logistic(dphi, s) / (cdf(kPi, s) - cdf(-kPi, s));
      double m = mp(ci, cp, si, sp, v[p]);
      sum += m * np * ap[p];
      pdf += m * np * ap[p].mean() / total;
    }
    double m = mp(ci, co, si, so, v[3]);
    sum += m * ap[3] / (2 * kPi);
    pdf += m * ap[3].mean() / total / (2 * kPi);
    return {sum, pdf};
  }
};

TEST(ChiangBsdf, MatchesPbrtV4Transcription) {
  Rng rng(9);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    ChiangOptions o;
    o.beta_m = float(0.05 + 0.95 * rng.uniform());
    o.beta_n = float(0.05 + 0.95 * rng.uniform());
    o.alpha_degrees = float(rng.uniform(-4.0, 4.0));
    o.eta = float(rng.uniform(1.3, 1.8));
    o.sigma_a = chiang_sigma_a_from_melanin(float(4.0 * rng.uniform()), float(rng.uniform()));
    const float h = float(rng.uniform(-1.0, 1.0));
    const ChiangBsdf bsdf(o, h);
    const PbrtReference ref{h,        o.eta,           o.beta_m,
                            o.beta_n, o.alpha_degrees, o.sigma_a.cast<double>()};
    const Eigen::Vector3f wo = random_direction(rng);
    // Half the wi near the sampled lobes, half uniform.
    const Eigen::Vector3f wi = k % 2 ? bsdf.sample(wo, random_u(rng)).wi : random_direction(rng);
    const auto [value, pdf] = ref(wo.cast<double>(), wi.cast<double>());
    const Rgb f = bsdf.eval(wo, wi);
    const double scale = std::max(1e-3, value.maxCoeff());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(f[c], value[c], 2e-3 * scale) << "k " << k;
      worst = std::max(worst, std::abs(f[c] - value[c]) / scale);
    }
    EXPECT_NEAR(bsdf.pdf(wo, wi), pdf, 2e-3 * std::max(1e-3, pdf)) << "k " << k;
  }
  std::printf("max relative difference to the pbrt-v4 transcription: %.2g\n", worst);
}

// ---------------------------------------------------------------------------
// Chi-square goodness of fit of sample() against pdf() (the test of pbrt-v4's
// chi2.cpp and of Mitsuba: equal-area cells in (sin theta, phi), expected
// counts by numerical integration of pdf(), cells with expected counts < 5
// pooled, p-value against the chi-square distribution).

// Regularised upper incomplete gamma Q(a, x) (Numerical Recipes).
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {  // series for P
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return 1.0 - sum * std::exp(log_prefix);
  }
  // Continued fraction for Q (modified Lentz).
  double b = x + 1.0 - a, c = 1e300, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (std::abs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return std::exp(log_prefix) * h;
}

struct ChiSquareResult {
  double statistic = 0.0;
  int dof = 0;
  double p_value = 0.0;
};

// Histogram of sampler.sample() against the pdf() of `reference` (the same
// object, except when testing that the test can fail).
ChiSquareResult chi_square(const ChiangBsdf& sampler, const ChiangBsdf& reference,
                           const Eigen::Vector3f& wo, int samples, std::uint64_t seed) {
  constexpr int kRowsX = 24, kColsPhi = 48;  // sin(theta) x phi cells
  std::vector<double> observed(kRowsX * kColsPhi, 0.0), expected(kRowsX * kColsPhi, 0.0);
  auto cell_of = [&](const Eigen::Vector3f& w) {
    const double x = std::clamp(double(w.x()), -1.0, 1.0);
    double phi = std::atan2(double(w.z()), double(w.y()));
    int i = std::min(kRowsX - 1, int((x + 1.0) * 0.5 * kRowsX));
    int j = std::min(kColsPhi - 1, int((phi + kPi) / (2.0 * kPi) * kColsPhi));
    return std::max(i, 0) * kColsPhi + std::max(j, 0);
  };
  Rng rng(seed);
  for (int k = 0; k < samples; ++k) {
    const HairBsdfSample s = sampler.sample(wo, random_u(rng));
    if (s.pdf > 0.f) observed[cell_of(s.wi)] += 1.0;
  }
  // Expected counts: pdf integrated over each cell, 6 x 6 sub-cells with a
  // 3-point Gauss-Legendre rule in (x, phi) each (dw = dx dphi).
  const double nodes[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  constexpr int kSub = 6;
  const double dx = 2.0 / kRowsX / kSub, dphi = 2.0 * kPi / kColsPhi / kSub;
  for (int i = 0; i < kRowsX * kSub; ++i)
    for (int j = 0; j < kColsPhi * kSub; ++j) {
      double sum = 0.0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const double x = -1.0 + (i + 0.5 + 0.5 * nodes[a]) * dx;
          const double phi = -kPi + (j + 0.5 + 0.5 * nodes[b]) * dphi;
          const double r = std::sqrt(std::max(0.0, 1.0 - x * x));
          const Eigen::Vector3f wi(float(x), float(r * std::cos(phi)), float(r * std::sin(phi)));
          sum += weights[a] * weights[b] * reference.pdf(wo, wi);
        }
      expected[(i / kSub) * kColsPhi + j / kSub] += sum * 0.25 * dx * dphi * samples;
    }
  // Pool cells with small expected counts (in increasing order) until the
  // pool reaches 5, then test the rest individually.
  std::vector<int> order(expected.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = int(k);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
  ChiSquareResult result;
  double pooled_expected = 0.0, pooled_observed = 0.0;
  int cells = 0;
  for (int k : order) {
    if (expected[k] == 0.0) {
      // pdf() says impossible: any sample there is a failure.
      if (observed[k] > 0.0) result.statistic = 1e30;
      continue;
    }
    if (expected[k] < 5.0) {
      pooled_expected += expected[k];
      pooled_observed += observed[k];
      if (pooled_expected >= 5.0) {
        result.statistic += std::pow(pooled_observed - pooled_expected, 2) / pooled_expected;
        ++cells;
        pooled_expected = pooled_observed = 0.0;
      }
      continue;
    }
    result.statistic += std::pow(observed[k] - expected[k], 2) / expected[k];
    ++cells;
  }
  if (pooled_expected > 0.0) {
    result.statistic += std::pow(pooled_observed - pooled_expected, 2) / pooled_expected;
    ++cells;
  }
  result.dof = cells - 1;
  result.p_value = gamma_q(0.5 * result.dof, 0.5 * result.statistic);
  return result;
}

TEST(ChiangBsdf, ChiSquareTestOfSampling) {
  struct Case {
    float beta_m, beta_n, h, eumelanin, alpha_degrees;
    Eigen::Vector3f wo;
  };
  const std::vector<Case> cases = {
      {0.3f, 0.3f, 0.f, 0.f, 2.f, Eigen::Vector3f(0.3f, 0.2f, 0.93f).normalized()},
      {0.3f, 0.6f, 0.6f, 1.3f, 2.f, Eigen::Vector3f(-0.5f, 0.7f, 0.5f).normalized()},
      {0.6f, 0.2f, -0.4f, 0.5f, 4.f, Eigen::Vector3f(0.1f, -0.9f, 0.4f).normalized()},
      {0.9f, 0.9f, 0.9f, 3.f, -3.f, Eigen::Vector3f(0.8f, 0.3f, -0.5f).normalized()},
  };
  // Sidak correction for the number of tests at an overall level of 1 %.
  const double significance = 1.0 - std::pow(1.0 - 0.01, 1.0 / double(cases.size()));
  for (const Case& c : cases) {
    ChiangOptions o;
    o.beta_m = c.beta_m;
    o.beta_n = c.beta_n;
    o.alpha_degrees = c.alpha_degrees;
    o.sigma_a = chiang_sigma_a_from_melanin(c.eumelanin, 0.f);
    const ChiangBsdf bsdf(o, c.h);
    const ChiSquareResult r = chi_square(bsdf, bsdf, c.wo, 200000, 13);
    std::printf("chi-square beta_m %.1f beta_n %.1f h %.1f: statistic %.1f, dof %d, p %.3f\n",
                c.beta_m, c.beta_n, c.h, r.statistic, r.dof, r.p_value);
    EXPECT_GT(r.p_value, significance) << "beta_m " << c.beta_m << " beta_n " << c.beta_n << " h "
                                       << c.h << ": statistic " << r.statistic << " dof " << r.dof;
  }
}

TEST(ChiangBsdf, ChiSquareDetectsAWrongPdf) {
  // The test must be able to fail: samples of one model against the pdf of
  // a slightly rougher one (beta_m 0.3 vs 0.33, beta_n 0.3 vs 0.33).
  ChiangOptions a, b;
  b.beta_m = 0.33f;
  b.beta_n = 0.33f;
  const ChiangBsdf sampled(a, 0.2f), reference(b, 0.2f);
  const Eigen::Vector3f wo = Eigen::Vector3f(0.3f, 0.2f, 0.93f).normalized();
  const ChiSquareResult r = chi_square(sampled, reference, wo, 200000, 17);
  std::printf("chi-square against a wrong pdf: statistic %.1f, dof %d, p %.3g\n", r.statistic,
              r.dof, r.p_value);
  EXPECT_LT(r.p_value, 1e-6);
}

TEST(ChiangBsdf, InvalidOptionsThrow) {
  auto expect_throw = [](ChiangOptions o, float h, const char* option) {
    try {
      ChiangBsdf b(o, h);
      ADD_FAILURE() << "no exception for " << option;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), option);
    }
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ChiangOptions o;
  expect_throw(o, 1.5f, "h");
  expect_throw(o, -1.01f, "h");
  expect_throw(o, nan, "h");
  o = {};
  o.eta = 1.f;
  expect_throw(o, 0.f, "chiang.eta");
  o = {};
  o.eta = nan;
  expect_throw(o, 0.f, "chiang.eta");
  o = {};
  o.beta_m = 0.f;
  expect_throw(o, 0.f, "chiang.beta_m");
  o = {};
  o.beta_m = 1.2f;
  expect_throw(o, 0.f, "chiang.beta_m");
  o = {};
  o.beta_n = -0.1f;
  expect_throw(o, 0.f, "chiang.beta_n");
  o = {};
  o.beta_n = nan;
  expect_throw(o, 0.f, "chiang.beta_n");
  o = {};
  o.alpha_degrees = nan;
  expect_throw(o, 0.f, "chiang.alpha_degrees");
  o = {};
  o.alpha_degrees = 45.f;
  expect_throw(o, 0.f, "chiang.alpha_degrees");
  o = {};
  o.sigma_a = Rgb(0.1f, -0.1f, 0.f);
  expect_throw(o, 0.f, "chiang.sigma_a");
  o = {};
  o.sigma_a = Rgb(nan, 0.f, 0.f);
  expect_throw(o, 0.f, "chiang.sigma_a");
  EXPECT_NO_THROW(ChiangBsdf(ChiangOptions{}, 1.f));
  EXPECT_NO_THROW(ChiangBsdf(ChiangOptions{}, -1.f));
}

}  // namespace
}  // namespace hairfab
