// Tests of MarschnerBsdf (Marschner et al. 2003 with Bonneel et al. 2009's
// fixed parameters): reciprocity, the R lobe's longitudinal peak, absorption,
// the (non-conserving) albedo, and the sampler's density.
#include "hairfab/render/marschner_bsdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Eigen::Vector3f direction(double theta, double phi) {
  return Eigen::Vector3f(static_cast<float>(std::sin(theta)),
                         static_cast<float>(std::cos(theta) * std::sin(phi)),
                         static_cast<float>(std::cos(theta) * std::cos(phi)));
}

Eigen::Vector3f uniform_direction(Rng& rng) {
  double x = rng.uniform(-1.0, 1.0);
  double phi = rng.uniform(-kPi, kPi);
  double r = std::sqrt(std::max(0.0, 1.0 - x * x));
  return Eigen::Vector3f(static_cast<float>(x), static_cast<float>(r * std::sin(phi)),
                         static_cast<float>(r * std::cos(phi)));
}

Eigen::Vector4f uniforms(Rng& rng) {
  return Eigen::Vector4f(static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()),
                         static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()));
}

float cos_theta(const Eigen::Vector3f& w) {
  return std::sqrt(std::max(0.f, 1.f - w.x() * w.x()));
}

// Midpoint quadrature of f(theta, phi) cos(theta) over a (theta, phi) box.
double integrate(const std::function<double(double, double)>& f, double theta0, double theta1,
                 int n_theta, double phi0, double phi1, int n_phi) {
  double dt = (theta1 - theta0) / n_theta, dp = (phi1 - phi0) / n_phi;
  double sum = 0;
  for (int i = 0; i < n_theta; ++i) {
    double theta = theta0 + (i + 0.5) * dt;
    for (int j = 0; j < n_phi; ++j) sum += f(theta, phi0 + (j + 0.5) * dp) * std::cos(theta);
  }
  return sum * dt * dp;
}

TEST(MarschnerBsdf, DefaultsAreBonneelsFixedValues) {
  MarschnerOptions o;
  EXPECT_FLOAT_EQ(o.cuticle_angle_deg, -3.f);
  EXPECT_FLOAT_EQ(o.eccentricity, 0.9f);
  EXPECT_FLOAT_EQ(o.caustic_power, 0.4f);
  EXPECT_FLOAT_EQ(o.caustic_width_deg, 1.5f);
  EXPECT_FLOAT_EQ(o.caustic_fade, 0.3f);
  EXPECT_FLOAT_EQ(o.eta, 1.55f);
  EXPECT_FLOAT_EQ(o.beta_tt_deg, o.beta_r_deg / 2);
  EXPECT_FLOAT_EQ(o.beta_trt_deg, o.beta_r_deg * 2);
  EXPECT_NO_THROW(o.validate());
}

TEST(MarschnerBsdf, SIsSymmetric) {
  MarschnerOptions o;
  o.sigma_a = Rgb(0.2f, 0.5f, 1.2f);
  MarschnerBsdf bsdf(o);
  Rng rng(11);
  int nonzero = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector3f wo = uniform_direction(rng), wi = uniform_direction(rng);
    if (cos_theta(wo) < 1e-3f || cos_theta(wi) < 1e-3f) continue;
    Rgb a = bsdf.eval(wo, wi) / cos_theta(wi);
    Rgb b = bsdf.eval(wi, wo) / cos_theta(wo);
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(a[c]));
      ASSERT_GE(a[c], 0.f);
      ASSERT_NEAR(a[c], b[c], 1e-4f * std::max(a[c], b[c]) + 1e-30f) << k;
    }
    nonzero += a[0] > 0.f;
  }
  EXPECT_GT(nonzero, 10000);
}

TEST(MarschnerBsdf, FiniteAtDegenerateDirections) {
  MarschnerBsdf bsdf(MarschnerOptions{});
  std::vector<Eigen::Vector3f> dirs = {{1, 0, 0},
                                       {-1, 0, 0},
                                       {0, 0, 1},
                                       {0, 0, -1},
                                       {0, 1, 0},
                                       {0, -1, 0},
                                       direction(1.5707, 3.14159),
                                       direction(-0.3, 0)};
  Rng rng(2);
  for (const Eigen::Vector3f& wo : dirs) {
    for (const Eigen::Vector3f& wi : dirs) {
      Rgb f = bsdf.eval(wo, wi);
      float pdf = bsdf.pdf(wo, wi);
      EXPECT_TRUE(f.allFinite() && (f.array() >= 0).all())
          << wo.transpose() << " / " << wi.transpose() << ": " << f.transpose();
      EXPECT_TRUE(std::isfinite(pdf) && pdf >= 0);
    }
    for (int k = 0; k < 100; ++k) {
      HairBsdfSample s = bsdf.sample(wo, uniforms(rng));
      EXPECT_TRUE(s.weight.allFinite() && std::isfinite(s.pdf) && s.wi.allFinite());
    }
  }
}

TEST(MarschnerBsdf, OffsetHIsUnused) {
  MarschnerBsdf a(MarschnerOptions{}, 0.f), b(MarschnerOptions{}, 0.7f);
  Eigen::Vector3f wo = direction(0.3, 0.2), wi = direction(-0.4, 2.9);
  EXPECT_EQ(a.eval(wo, wi), b.eval(wo, wi));
}

// M_R is a Gaussian in theta_h - alpha_R (Marschner eq. 5), theta_h =
// (theta_i + theta_o) / 2: for fixed wo the R lobe peaks at theta_i =
// 2 alpha_R - theta_o. The other factors (cos(theta_i) / cos^2(theta_d) and
// the Fresnel term's growth with theta_d) pull the peak towards grazing by
// up to ~0.7 deg at |theta_o| <= 20 deg and ~2.7 deg at 45 deg (measured);
// they hardly depend on alpha, so flipping alpha's sign moves the peak by
// 4 |alpha| to within a few tenths of a degree.
double r_peak_deg(const MarschnerBsdf& bsdf, double theta_o_deg, double phi) {
  Eigen::Vector3f wo = direction(theta_o_deg * kDeg, 0.3);
  double best_theta = 0, best = -1;
  for (double t = -89.0; t <= 89.0; t += 0.05) {
    float v = bsdf.eval_lobe(MarschnerBsdf::Lobe::kR, wo, direction(t * kDeg, 0.3 - phi))[0];
    if (v > best) best = v, best_theta = t;
  }
  return best_theta;
}

TEST(MarschnerBsdf, RLobePeaksAtShiftedMirrorAngle) {
  MarschnerOptions minus, plus;
  minus.cuticle_angle_deg = -3.f;
  plus.cuticle_angle_deg = 3.f;
  MarschnerBsdf bsdf_minus(minus), bsdf_plus(plus);
  for (double theta_o_deg : {-45.0, -20.0, 0.0, 20.0, 45.0}) {
    for (double phi : {0.0, 1.0}) {
      double peak = r_peak_deg(bsdf_minus, theta_o_deg, phi);
      double expected = 2 * minus.cuticle_angle_deg - theta_o_deg;
      double tolerance = std::abs(theta_o_deg) <= 20 ? 1.0 : 3.0;
      EXPECT_NEAR(peak, expected, tolerance) << "theta_o " << theta_o_deg << " phi " << phi;
      double shift = r_peak_deg(bsdf_plus, theta_o_deg, phi) - peak;
      std::printf(
          "R peak theta_o %+.0f phi %.0f: %.2f (2 alpha - theta_o = %.2f), flip shift %.2f\n",
          theta_o_deg, phi, peak, expected, shift);
      EXPECT_NEAR(shift, 4 * plus.cuticle_angle_deg, 0.5) << "theta_o " << theta_o_deg;
    }
  }
}

TEST(MarschnerBsdf, AbsorptionDimsTtAndTrtOnly) {
  MarschnerOptions light, dark;
  light.sigma_a = Rgb(0.1f, 0.1f, 0.1f);
  dark.sigma_a = Rgb(1.5f, 1.5f, 1.5f);
  MarschnerBsdf a(light), b(dark);
  Rng rng(5);
  double sum_light[3] = {0, 0, 0}, sum_dark[3] = {0, 0, 0};
  using L = MarschnerBsdf::Lobe;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector3f wo = uniform_direction(rng), wi = uniform_direction(rng);
    ASSERT_EQ(a.eval_lobe(L::kR, wo, wi), b.eval_lobe(L::kR, wo, wi));
    for (L lobe : {L::kTT, L::kTRT}) {
      float va = a.eval_lobe(lobe, wo, wi)[0], vb = b.eval_lobe(lobe, wo, wi)[0];
      ASSERT_LE(vb, va * (1 + 1e-6f) + 1e-30f);
      sum_light[static_cast<int>(lobe)] += va;
      sum_dark[static_cast<int>(lobe)] += vb;
    }
  }
  EXPECT_LT(sum_dark[1], 0.2 * sum_light[1]);
  EXPECT_LT(sum_dark[2], 0.2 * sum_light[2]);
}

// Albedo = integral of eval over wi, estimated with the sampler and checked
// against a deterministic quadrature (which also tests that the sampler is
// unbiased). Marschner's model is not energy conserving (M_p is normalised in
// theta_h, so the integral over theta_i is ~2x); measured for sigma_a = 0 at
// theta_o = -60..60 deg: 0.82-0.98 with the default halved M_p (printed below).
TEST(MarschnerBsdf, AlbedoFinitePositiveAndInRange) {
  MarschnerOptions o;
  o.sigma_a = Rgb::Zero();
  MarschnerBsdf bsdf(o);
  Rng rng(7);
  for (double theta_o_deg : {-60.0, -30.0, 0.0, 30.0, 60.0}) {
    Eigen::Vector3f wo = direction(theta_o_deg * kDeg, 0.4);
    const int n = 50000;
    double sum = 0, sum2 = 0;
    for (int k = 0; k < n; ++k) {
      HairBsdfSample s = bsdf.sample(wo, uniforms(rng));
      double w = s.weight[0];
      ASSERT_TRUE(std::isfinite(w));
      ASSERT_GE(w, 0.0);
      sum += w, sum2 += w * w;
    }
    double albedo = sum / n;
    double stderr_ = std::sqrt(std::max(0.0, sum2 / n - albedo * albedo) / n);
    std::printf("albedo(sigma_a = 0, theta_o = %+.0f deg) = %.4f +- %.4f\n", theta_o_deg, albedo,
                stderr_);
    // Halved M_p: at most the energy received, most of it (the rest is
    // the residual paths the model leaves out).
    EXPECT_GT(albedo, 0.75);
    EXPECT_LT(albedo, 1.02);
  }
  // As published, M_p (and so S) is exactly twice as large.
  MarschnerOptions published = o;
  published.unit_longitudinal = false;
  const MarschnerBsdf twice(published);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3f wo_k = direction(rng.uniform(-1.5, 1.5), rng.uniform(-kPi, kPi));
    const Eigen::Vector3f wi_k = direction(rng.uniform(-1.5, 1.5), rng.uniform(-kPi, kPi));
    EXPECT_NEAR(twice.eval(wo_k, wi_k)[1], 2.f * bsdf.eval(wo_k, wi_k)[1],
                1e-5f * (1.f + twice.eval(wo_k, wi_k)[1]));
  }
  // Quadrature at theta_o = 30 deg on a fine grid (0.2 deg in theta,
  // 0.5 deg in phi resolves w_c = 1.5 deg and beta_TT = 3.75 deg; doubling
  // the resolution changes nothing in the 4th digit).
  Eigen::Vector3f wo = direction(30 * kDeg, 0.0);
  double quad = integrate(
      [&](double t, double p) {
        return bsdf.eval(wo, direction(t, p))[0];  // dwi = cos dtheta dphi
      },
      -kPi / 2, kPi / 2, 900, -kPi, kPi, 720);
  double is = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) is += bsdf.sample(wo, uniforms(rng)).weight[0];
  is /= n;
  std::printf("albedo(theta_o = 30 deg): quadrature %.4f, sampled %.4f\n", quad, is);
  EXPECT_NEAR(is, quad, 0.02 * quad);
}

TEST(MarschnerBsdf, PdfIntegratesToOne) {
  MarschnerBsdf bsdf(MarschnerOptions{});
  for (double theta_o_deg : {-70.0, 0.0, 35.0, 80.0}) {
    Eigen::Vector3f wo = direction(theta_o_deg * kDeg, 1.0);
    // dwi = cos(theta) dtheta dphi; integrate() supplies the cosine.
    double total = integrate([&](double t, double p) { return bsdf.pdf(wo, direction(t, p)); },
                             -kPi / 2, kPi / 2, 1800, -kPi, kPi, 360);
    EXPECT_NEAR(total, 1.0, 2e-3) << theta_o_deg;
  }
}

TEST(MarschnerBsdf, SampleIsConsistentWithPdfAndEval) {
  MarschnerBsdf bsdf(MarschnerOptions{});
  Rng rng(3);
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector3f wo = uniform_direction(rng);
    HairBsdfSample s = bsdf.sample(wo, uniforms(rng));
    ASSERT_NEAR(s.wi.norm(), 1.f, 1e-5f);
    if (s.pdf == 0.f) continue;
    float pdf = bsdf.pdf(wo, s.wi);
    ASSERT_NEAR(s.pdf, pdf, 1e-5f * pdf);
    Rgb expected = bsdf.eval(wo, s.wi) / pdf;
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(s.weight[c], expected[c], 1e-5f * expected[c] + 1e-30f);
  }
}

// Chi-square of a (theta_i, phi) histogram of samples against the pdf
// integrated over each bin.
TEST(MarschnerBsdf, SampleHistogramMatchesPdf) {
  MarschnerBsdf bsdf(MarschnerOptions{});
  Rng rng(9);
  const int n_theta = 36, n_phi = 24, n = 250000;
  for (double theta_o_deg : {-25.0, 50.0}) {
    const double phi_o = 0.7;
    Eigen::Vector3f wo = direction(theta_o_deg * kDeg, phi_o);
    std::vector<double> observed(n_theta * n_phi, 0.0);
    for (int k = 0; k < n; ++k) {
      HairBsdfSample s = bsdf.sample(wo, uniforms(rng));
      double theta = std::asin(std::clamp(static_cast<double>(s.wi.x()), -1.0, 1.0));
      double phi = phi_o - std::atan2(s.wi.y(), s.wi.z());
      phi -= 2 * kPi * std::floor((phi + kPi) / (2 * kPi));  // into [-pi, pi)
      int i = std::min(n_theta - 1, static_cast<int>((theta + kPi / 2) / kPi * n_theta));
      int j = std::min(n_phi - 1, static_cast<int>((phi + kPi) / (2 * kPi) * n_phi));
      observed[i * n_phi + j] += 1;
    }
    double chi2 = 0, total_expected = 0;
    int dof = 0;
    for (int i = 0; i < n_theta; ++i) {
      for (int j = 0; j < n_phi; ++j) {
        double t0 = -kPi / 2 + kPi * i / n_theta, t1 = t0 + kPi / n_theta;
        double p0 = -kPi + 2 * kPi * j / n_phi, p1 = p0 + 2 * kPi / n_phi;
        double expected =
            n * integrate([&](double t, double p) { return bsdf.pdf(wo, direction(t, phi_o - p)); },
                          t0, t1, 24, p0, p1, 12);
        total_expected += expected;
        if (expected < 5) continue;
        double d = observed[i * n_phi + j] - expected;
        chi2 += d * d / expected;
        ++dof;
      }
    }
    std::printf("histogram theta_o = %+.0f deg: chi2 = %.1f over %d bins\n", theta_o_deg, chi2,
                dof);
    EXPECT_NEAR(total_expected, n, 2e-3 * n);
    EXPECT_LT(chi2, dof + 6 * std::sqrt(2.0 * dof));
  }
}

TEST(MarschnerBsdf, BadOptionsThrowInvalidArgument) {
  struct Case {
    const char* name;
    std::function<void(MarschnerOptions&)> spoil;
  };
  const float nan = std::nanf("");
  std::vector<Case> cases = {
      {"sigma_a", [](MarschnerOptions& o) { o.sigma_a[1] = -0.1f; }},
      {"sigma_a", [&](MarschnerOptions& o) { o.sigma_a[2] = nan; }},
      {"cuticle_angle_deg", [](MarschnerOptions& o) { o.cuticle_angle_deg = 30.f; }},
      {"cuticle_angle_deg", [&](MarschnerOptions& o) { o.cuticle_angle_deg = nan; }},
      {"beta_r_deg", [](MarschnerOptions& o) { o.beta_r_deg = 0.f; }},
      {"beta_tt_deg", [](MarschnerOptions& o) { o.beta_tt_deg = 90.f; }},
      {"beta_trt_deg", [&](MarschnerOptions& o) { o.beta_trt_deg = nan; }},
      {"eta", [](MarschnerOptions& o) { o.eta = 1.f; }},
      {"eta", [&](MarschnerOptions& o) { o.eta = nan; }},
      {"eccentricity", [](MarschnerOptions& o) { o.eccentricity = 0.f; }},
      {"eccentricity", [](MarschnerOptions& o) { o.eccentricity = 0.7f; }},
      {"eccentricity", [](MarschnerOptions& o) { o.eccentricity = 1.01f; }},
      {"caustic_power", [](MarschnerOptions& o) { o.caustic_power = -1.f; }},
      {"caustic_width_deg", [](MarschnerOptions& o) { o.caustic_width_deg = 0.f; }},
      {"caustic_fade", [](MarschnerOptions& o) { o.caustic_fade = 0.f; }},
      {"caustic_limit", [](MarschnerOptions& o) { o.caustic_limit = 1.5f; }},
  };
  for (const Case& c : cases) {
    MarschnerOptions o;
    c.spoil(o);
    try {
      MarschnerBsdf bsdf(o);
      ADD_FAILURE() << c.name << " did not throw";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "marschner." + std::string(c.name)) << e.what();
    }
  }
}

}  // namespace
}  // namespace hairfab
