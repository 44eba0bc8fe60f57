// Dual scattering (Zinke et al. 2008), ray-traced; see dual_scattering.h.
#include "hairfab/render/dual_scattering.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "hairfab/render/hair_lighting.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

constexpr float kPi = float(M_PI);

Eigen::Vector3f direction_from_angles(float theta, float phi) {
  return Eigen::Vector3f(std::sin(theta), std::cos(theta) * std::sin(phi),
                         std::cos(theta) * std::cos(phi));
}

float theta_of(const Eigen::Vector3f& w) { return std::asin(std::clamp(w.x(), -1.f, 1.f)); }
float phi_of(const Eigen::Vector3f& w) { return std::atan2(w.y(), w.z()); }

// Unit-area Gaussian g(x, variance) (Zinke's notation).
float gaussian(float x, float variance) {
  return std::exp(-0.5f * x * x / variance) / std::sqrt(2.f * kPi * variance);
}

float luminance(const Rgb& c) { return c.mean(); }

// Energy and theta_h moments of one half (front or back) of the scattered
// light for one light angle.
struct HalfMoments {
  Rgb energy = Rgb::Zero();
  double weight = 0, sum_theta_h = 0, sum_theta_h2 = 0;
};

// The quadrature of the tables: the outgoing sphere on a (theta, phi)
// midpoint grid, light azimuths and offsets h averaged. Pair (bin, h, a, i,
// j) has the index ((bin * |offsets| + h) * light_azimuths + a) * kThetaSteps
// * kPhiSteps + i * kPhiSteps + j.
constexpr int kThetaSteps = 48, kPhiSteps = 64;

struct QuadratureGrid {
  float d_theta = kPi / kThetaSteps, d_phi = 2.f * kPi / kPhiSteps;
  std::vector<float> cos_o = std::vector<float>(kThetaSteps),
                     theta_o = std::vector<float>(kThetaSteps);
  QuadratureGrid() {
    for (int i = 0; i < kThetaSteps; ++i) {
      theta_o[i] = -0.5f * kPi + (float(i) + 0.5f) * d_theta;
      cos_o[i] = std::cos(theta_o[i]);
    }
  }
  // Calls f(pair, h, w, wl, i, relative) for every pair of one light bin.
  template <class F>
  void for_each_pair(int bin, const std::vector<float>& offsets, int light_azimuths,
                     const F& f) const {
    const float theta_l = DualScatteringTables::bin_center(bin);
    std::size_t pair = std::size_t(bin) * offsets.size() * std::size_t(light_azimuths) *
                       kThetaSteps * kPhiSteps;
    for (float h : offsets)
      for (int a = 0; a < light_azimuths; ++a) {
        const float phi_l = (float(a) + 0.5f) * 2.f * kPi / float(light_azimuths);
        const Eigen::Vector3f wl = direction_from_angles(theta_l, phi_l);
        for (int i = 0; i < kThetaSteps; ++i)
          for (int j = 0; j < kPhiSteps; ++j, ++pair) {
            const float relative = -kPi + (float(j) + 0.5f) * d_phi;
            const Eigen::Vector3f w = direction_from_angles(theta_o[i], phi_l + relative);
            f(pair, h, w, wl, i, relative);
          }
      }
  }
  static std::size_t pair_count(std::size_t offsets, int light_azimuths) {
    return std::size_t(DualScatteringTables::kThetaBins) * offsets * std::size_t(light_azimuths) *
           kThetaSteps * kPhiSteps;
  }
};

// eval_at(pair, h, wo, wi) evaluates the model at offset h.
template <class EvalAt>
DualScatteringTables measure_tables(const EvalAt& eval_at, const std::vector<float>& offsets,
                                    int light_azimuths) {
  static const QuadratureGrid grid;
  DualScatteringTables t;
  const float samples = float(offsets.size()) * float(light_azimuths);
  parallel_for(0, std::size_t(DualScatteringTables::kThetaBins), [&](std::size_t bin) {
    const float theta_l = DualScatteringTables::bin_center(int(bin));
    HalfMoments front, back;
    grid.for_each_pair(int(bin), offsets, light_azimuths,
                       [&](std::size_t pair, float h, const Eigen::Vector3f& w,
                           const Eigen::Vector3f& wl, int i, float relative) {
                         // Energy from wl scattered into dw: S(w, wl) cos(theta_w) dw with
                         // S = eval(w, wl) / cos(theta_l) (hair_bsdf.h folds cos(theta_i)).
                         const Rgb e = eval_at(pair, h, w, wl) *
                                       (grid.cos_o[i] * grid.cos_o[i] * grid.d_theta *
                                        grid.d_phi / std::cos(theta_l));
                         if (!e.allFinite()) return;
                         // Forward: the half of the azimuths the light travels on into
                         // (relative azimuth about pi); backward: about 0.
                         HalfMoments& m = std::cos(relative) < 0.f ? front : back;
                         m.energy += e;
                         const double weight = luminance(e),
                                      theta_h = 0.5 * (grid.theta_o[i] + theta_l);
                         m.weight += weight;
                         m.sum_theta_h += weight * theta_h;
                         m.sum_theta_h2 += weight * theta_h * theta_h;
                       });
    const auto mean_std = [](const HalfMoments& m, float* mean, float* stddev) {
      if (!(m.weight > 0)) {
        *mean = 0.f, *stddev = 0.1f;
        return;
      }
      const double mu = m.sum_theta_h / m.weight;
      *mean = float(mu);
      *stddev = float(std::sqrt(std::max(m.sum_theta_h2 / m.weight - mu * mu, 1e-6)));
    };
    t.a_f[bin] = front.energy / samples;
    t.a_b[bin] = back.energy / samples;
    mean_std(front, &t.alpha_f[bin], &t.beta_f[bin]);
    mean_std(back, &t.alpha_b[bin], &t.beta_b[bin]);
  });

  // Zinke eq. 14-17 (appendix A): the backscattered light of the infinite
  // series of forward/backward events in the neighbourhood, per channel.
  for (int bin = 0; bin < DualScatteringTables::kThetaBins; ++bin) {
    const float alpha_f = t.alpha_f[bin], alpha_b = t.alpha_b[bin];
    const float beta_f = t.beta_f[bin], beta_b = t.beta_b[bin];
    for (int c = 0; c < 3; ++c) {
      // a_f < 1 keeps the geometric series finite (a non-absorbing model
      // with every bit of energy forward would make A_b infinite).
      const float af = std::clamp(t.a_f[bin][c], 0.f, 0.98f);
      const float ab = std::clamp(t.a_b[bin][c], 0.f, 1.f);
      const float af2 = af * af, ab2 = ab * ab, ab3 = ab2 * ab, one_af2 = 1.f - af2;
      // Eq. 14: A_b = A_1 + A_3, the paths with one and three backward
      // scattering events.
      const float a1 = ab * af2 / one_af2;
      const float a3 = ab3 * af2 / (one_af2 * one_af2 * one_af2);
      t.A_b[bin][c] = a1 + a3;
      // Eq. 16: the average longitudinal shift.
      const float delta = alpha_b * (1.f - 2.f * ab2 / (one_af2 * one_af2)) +
                          alpha_f * (2.f * one_af2 * one_af2 + 4.f * af2 * ab2) /
                              (one_af2 * one_af2 * one_af2);
      t.delta_b[bin][c] = std::clamp(delta, -0.5f, 0.5f);
      // Eq. 17: the average longitudinal standard deviation (as printed).
      const float num = ab * std::sqrt(2.f * beta_f * beta_f + beta_b * beta_b) +
                        ab3 * std::sqrt(2.f * beta_f * beta_f + 3.f * beta_b * beta_b);
      const float den = ab + ab3 * (2.f * beta_f + 3.f * beta_b);
      const float sigma = den > 1e-6f ? (1.f + t.backward_density * af2) * num / den
                                      : std::sqrt(2.f * beta_f * beta_f + beta_b * beta_b);
      t.sigma_b[bin][c] = std::clamp(sigma, 1e-3f, 1.f);
    }
  }
  return t;
}

// Fibres counted past this are a full shadow anyway (a_f^64 ~ 0).
constexpr std::uint32_t kMaxCrossings = 64;

// Geometry of one light at a strand hit: the forward-scattering count along
// world direction wi_world (unit) up to t_max, the local light direction and,
// behind fibres, the scatter terms' random numbers.
detail::DualLightSample trace_dual_light(const HairScene& scene, const detail::HairLights& lights,
                                         const HairHit& hit, const Eigen::Vector3f& wi_world,
                                         float t_max, float irradiance, Rng& rng) {
  detail::DualLightSample out;
  const HairScene::StrandCrossings crossings = scene.count_strand_hits(
      hit.position, wi_world, lights.epsilon, t_max, hit.segment, kMaxCrossings);
  if (crossings.blocked_by_mesh) return out;
  out.crossings = crossings.count;
  out.irradiance = irradiance;
  out.wi = Eigen::Vector3f(wi_world.dot(hit.tangent), wi_world.dot(hit.fibre_bitangent),
                           wi_world.dot(hit.fibre_normal));
  if (crossings.count > 0) {
    out.azimuth_jitter = float(rng.uniform());
    for (float& offset : out.theta_offsets) offset = float(rng.normal());
  }
  return out;
}

// Zinke's F(T_f, sigma_f^2, wd, wo) for one light, times its irradiance.
template <class Bsdf>
Rgb dual_light(const DualScatteringTables& t, const Bsdf& bsdf, const Eigen::Vector3f& wo,
               const detail::DualLightSample& light) {
  const Eigen::Vector3f& wl = light.wi;
  if (light.crossings == 0) {
    // Direct: single scattering plus local backscattering (sec. 5, F_direct).
    return light.irradiance *
           (bsdf.eval(wo, wl) + t.backward_density * dual_backscatter(t, wo, wl));
  }
  const float theta_l = theta_of(wl), phi_l = phi_of(wl);
  const float n = float(light.crossings);
  // Eq. 6: T_f = d_f prod a_f (all crossed fibres oriented like this one).
  const Rgb a_f = t.forward_attenuation(theta_l);
  const Rgb transmittance =
      t.forward_density *
      Rgb(std::pow(a_f[0], n), std::pow(a_f[1], n), std::pow(a_f[2], n));
  if (transmittance.maxCoeff() < 1e-6f) return Rgb::Zero();
  // Eq. 7: sigma_f^2 = sum beta_f^2 (in theta_h; theta itself spreads twice as much).
  const float beta_f = t.forward_spread(theta_l);
  const float sigma_theta = 2.f * std::sqrt(n) * beta_f;
  // f_s^scatter + d_b f_back^scatter: the light arrives spread over the half
  // circle of azimuths about phi_l and blurred in theta.
  Rgb sum = Rgb::Zero();
  for (int k = 0; k < detail::kDualScatterSamples; ++k) {
    const float stratum = (float(k) + light.azimuth_jitter) / float(detail::kDualScatterSamples);
    const float phi = phi_l + (stratum - 0.5f) * kPi;
    const float theta = std::clamp(theta_l + sigma_theta * light.theta_offsets[k],
                                   -0.5f * kPi + 1e-3f, 0.5f * kPi - 1e-3f);
    const Eigen::Vector3f w = direction_from_angles(theta, phi);
    sum += bsdf.eval(wo, w) + t.backward_density * dual_backscatter(t, wo, w);
  }
  return light.irradiance *
         transmittance.cwiseProduct(sum / float(detail::kDualScatterSamples));
}

}  // namespace

namespace detail {

int dual_light_count(const HairLights& lights) {
  return int(lights.flash.has_value()) + int(lights.sun.has_value());
}

void trace_dual_sample(const HairScene& scene, const HairLights& hair_lights,
                       const Eigen::Vector3f& eye, const Eigen::Vector3f& direction, Rng& rng,
                       DualSurfaceSample* surface, DualLightSample* lights) {
  *surface = DualSurfaceSample{};
  const auto hit = scene.intersect(eye, direction);
  if (!hit) return;
  const Eigen::Vector3f p = hit->position;
  if (hit->kind != HairHitKind::kStrand) {
    // Diffuse head, direct light only (two-sided, as the path integrator).
    surface->kind = DualHitKind::kMesh;
    surface->head_direct_factor =
        diffuse_direct_factor(scene, hair_lights, p, hit->geometric_normal);
    return;
  }
  surface->kind = DualHitKind::kStrand;
  surface->fibre_offset = hit->h;
  const Eigen::Vector3f wo_world = -direction.normalized();
  surface->wo = Eigen::Vector3f(wo_world.dot(hit->tangent), wo_world.dot(hit->fibre_bitangent),
                                wo_world.dot(hit->fibre_normal));
  int light = 0;
  if (hair_lights.flash) {
    const Eigen::Vector3f to_light = hair_lights.flash->position - p;
    const float d2 = to_light.squaredNorm(), d = std::sqrt(d2);
    lights[light++] = trace_dual_light(scene, hair_lights, *hit, to_light / d, d * (1.f - 1e-4f),
                                       hair_lights.flash->intensity / d2, rng);
  }
  if (hair_lights.sun)
    lights[light++] =
        trace_dual_light(scene, hair_lights, *hit, *hair_lights.sun,
                         std::numeric_limits<float>::infinity(), hair_lights.sun_irradiance, rng);
}

DualShading::DualShading(const HairRenderOptions& options, const DualScatteringTables& tables)
    : options_(options), tables_(tables) {
  if (options.model == HairScatteringModel::kMarschner)
    marschner_.emplace(options.marschner, 0.f);
}

template <class Bsdf>
Rgb DualShading::shade_strand(const Bsdf& bsdf, const DualSurfaceSample& surface,
                              std::span<const DualLightSample> lights) const {
  Rgb radiance = Rgb::Zero();
  for (const DualLightSample& light : lights)
    if (light.crossings != DualLightSample::kBlocked)
      radiance += dual_light(tables_, bsdf, surface.wo, light);
  return radiance;
}

Rgb DualShading::shade(const DualSurfaceSample& surface,
                       std::span<const DualLightSample> lights) const {
  switch (surface.kind) {
    case DualHitKind::kMiss:
      return options_.background;
    case DualHitKind::kMesh:
      return diffuse_direct_light(options_.head_albedo, surface.head_direct_factor);
    case DualHitKind::kStrand:
      break;
  }
  if (marschner_) return shade_strand(*marschner_, surface, lights);
  return shade_strand(ChiangBsdf(options_.chiang, surface.fibre_offset), surface, lights);
}

}  // namespace detail

namespace {

HairImage render(const HairScene& scene, const Camera& camera, const HairRenderOptions& options,
                 const DualScatteringTables& tables) {
  const detail::HairLights lights = detail::place_hair_lights(scene, camera, options);
  const detail::DualShading shading(options, tables);
  // The same primary rays as render_hair_path (identical at 1 spp).
  return detail::render_pixels(
      camera, options, "render dual",
      [&](const Eigen::Vector3f& eye, const Eigen::Vector3f& dir, Rng& rng, HairHitKind* first,
          bool* any) {
        detail::DualSurfaceSample surface;
        std::array<detail::DualLightSample, detail::kMaxDualLights> light_samples;
        detail::trace_dual_sample(scene, lights, eye, dir, rng, &surface, light_samples.data());
        *any = surface.kind != detail::DualHitKind::kMiss;
        *first = surface.kind == detail::DualHitKind::kMesh ? HairHitKind::kMesh
                                                             : HairHitKind::kStrand;
        return shading.shade(surface, std::span<const detail::DualLightSample>(
                                          light_samples.data(), detail::dual_light_count(lights)));
      });
}

}  // namespace

namespace {

// The Marschner terms (marschner_bsdf.h) of every quadrature pair, for one
// set of the options they depend on: an appearance database builds the
// tables of thousands of materials that differ only in sigma_a and the lobe
// widths, and then redoes only the sums (5x faster). Compact: the pairs'
// terms back to back.
class MarschnerQuadrature {
 public:
  explicit MarschnerQuadrature(const MarschnerBsdf& bsdf) : options_(bsdf.options()) {
    static const QuadratureGrid grid;
    const std::size_t n = QuadratureGrid::pair_count(1, kLightAzimuths);
    theta_h_.resize(n), scale_.resize(n), ends_.resize(3 * n), first_.resize(n + 1);
    // Per light bin in parallel, then the bins' terms concatenated.
    std::vector<std::vector<MarschnerTerm>> per_bin(DualScatteringTables::kThetaBins);
    parallel_for(0, per_bin.size(), [&](std::size_t bin) {
      std::vector<MarschnerTerm>& out = per_bin[bin];
      grid.for_each_pair(int(bin), {0.f}, kLightAzimuths,
                         [&](std::size_t pair, float, const Eigen::Vector3f& w,
                             const Eigen::Vector3f& wl, int, float) {
                           MarschnerTerms t;
                           bsdf.terms(w, wl, &t);
                           theta_h_[pair] = t.theta_h, scale_[pair] = t.scale;
                           for (int p = 0; p < 3; ++p) ends_[3 * pair + p] = t.end[p];
                           first_[pair] = std::uint32_t(out.size());  // within the bin for now
                           out.insert(out.end(), t.term, t.term + t.count);
                         });
    }, 1);
    const std::size_t per = n / per_bin.size();
    std::size_t offset = 0;
    for (std::size_t bin = 0; bin < per_bin.size(); ++bin) {
      for (std::size_t k = bin * per; k < (bin + 1) * per; ++k) first_[k] += std::uint32_t(offset);
      terms_.insert(terms_.end(), per_bin[bin].begin(), per_bin[bin].end());
      offset += per_bin[bin].size();
    }
    first_[n] = std::uint32_t(terms_.size());
  }

  static constexpr int kLightAzimuths = 2;
  const MarschnerOptions& options() const { return options_; }

  // The terms of pair i, for MarschnerBsdf::eval.
  void terms(std::size_t i, MarschnerTerms* t) const {
    t->theta_h = theta_h_[i];
    t->scale = scale_[i];
    t->count = int(first_[i + 1] - first_[i]);
    for (int p = 0; p < 3; ++p) t->end[p] = ends_[3 * i + p];
    std::copy(terms_.begin() + first_[i], terms_.begin() + first_[i + 1], t->term);
  }

 private:
  MarschnerOptions options_;
  std::vector<float> theta_h_, scale_;
  std::vector<std::uint8_t> ends_;
  std::vector<std::uint32_t> first_;
  std::vector<MarschnerTerm> terms_;
};

// The quadrature of the last options asked for (about 20 MB), rebuilt when
// an option it depends on changes.
std::shared_ptr<const MarschnerQuadrature> marschner_quadrature(const MarschnerBsdf& bsdf) {
  static std::mutex mutex;
  static std::shared_ptr<const MarschnerQuadrature> cached;
  std::lock_guard<std::mutex> lock(mutex);
  if (!cached || !MarschnerBsdf::same_terms(cached->options(), bsdf.options()))
    cached = std::make_shared<const MarschnerQuadrature>(bsdf);
  return cached;
}

}  // namespace

DualScatteringTables build_dual_scattering_tables(const MarschnerOptions& options) {
  options.validate();
  const MarschnerBsdf bsdf(options, 0.f);  // far-field: independent of h
  const std::shared_ptr<const MarschnerQuadrature> quadrature = marschner_quadrature(bsdf);
  // Eccentricity makes eval depend on the azimuth phi_h: average 2 light
  // azimuths (major and minor axis directions and between; the quadrature's
  // outgoing azimuths cover the rest).
  return measure_tables(
      [&](std::size_t pair, float, const Eigen::Vector3f&, const Eigen::Vector3f&) {
        MarschnerTerms t;
        quadrature->terms(pair, &t);
        return bsdf.eval(t);
      },
      {0.f}, MarschnerQuadrature::kLightAzimuths);
}

DualScatteringTables build_dual_scattering_tables(const ChiangOptions& options) {
  options.validate();
  // Near-field: average over the offset h (uniform over the projected width).
  std::vector<float> offsets;
  std::vector<ChiangBsdf> bsdfs;
  constexpr int kOffsets = 4;
  for (int i = 0; i < kOffsets; ++i) {
    offsets.push_back(-1.f + (float(i) + 0.5f) * 2.f / kOffsets);
    bsdfs.emplace_back(options, offsets.back());
  }
  return measure_tables(
      [&](std::size_t, float h, const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) {
        const int i = std::clamp(int((h + 1.f) * 0.5f * kOffsets), 0, kOffsets - 1);
        return bsdfs[i].eval(wo, wi);
      },
      offsets, 1);
}

DualScatteringTables build_dual_scattering_tables(const HairRenderOptions& options) {
  return options.model == HairScatteringModel::kMarschner
             ? build_dual_scattering_tables(options.marschner)
             : build_dual_scattering_tables(options.chiang);
}

Rgb dual_backscatter(const DualScatteringTables& tables, const Eigen::Vector3f& wo,
                     const Eigen::Vector3f& wi, float extra_variance) {
  // Back half of the azimuths only (where the backscattered light leaves).
  const float cos_dphi = wo.y() * wi.y() + wo.z() * wi.z();
  if (!(cos_dphi > 0.f)) return Rgb::Zero();
  const float theta_o = theta_of(wo), theta_i = theta_of(wi);
  const float theta_h = 0.5f * (theta_o + theta_i), theta_d = 0.5f * (theta_o - theta_i);
  const Rgb a_b = tables.backscatter_attenuation(theta_i);
  const Rgb shift = tables.backscatter_shift(theta_i);
  const Rgb spread = tables.backscatter_spread(theta_i);
  // Eq. 15 as printed, times cos(theta_i) (folded in as in hair_bsdf.h):
  //   f_back = 2 A_b g(theta_h - Delta_b, sigma_b^2) / (pi cos^2(theta_d)).
  // Over the back half of wi this integrates to 4 A_b, not A_b (the
  // Gaussian in theta_h integrates to 2 over theta_i, as Marschner's M_p);
  // see the header for why the printed factor is kept.
  const float cos_d = std::cos(theta_d);
  const float common = 2.f * std::cos(theta_i) / (kPi * std::max(cos_d * cos_d, 1e-4f));
  Rgb out;
  for (int c = 0; c < 3; ++c)
    out[c] = a_b[c] * gaussian(theta_h - shift[c], spread[c] * spread[c] + extra_variance) * common;
  return out;
}

HairImage render_hair_dual(const HairScene& scene, const Camera& camera,
                           const HairRenderOptions& options) {
  options.validate();
  return render_hair_dual(scene, camera, options, build_dual_scattering_tables(options));
}

HairImage render_hair_dual(const HairScene& scene, const Camera& camera,
                           const HairRenderOptions& options, const DualScatteringTables& tables) {
  options.validate();
  camera.validate();
  if (camera.is_distorted())
    log_warning("render: the lens distortion of the ", camera_model_name(camera.model),
                " camera is ignored (pinhole rays)");
  HairRenderOptions o = options;
  o.samples_per_pixel = options.samples_per_pixel_for(HairIntegrator::kDual);
  return render(scene, camera, o, tables);
}

}  // namespace hairfab
