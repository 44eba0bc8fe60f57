// Fixed light and textured backdrop of synthetic captures; see capture_studio.h.
#include "hairfab/render/capture_studio.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

float lattice_value(std::int64_t x, std::int64_t y, std::int64_t z, std::uint32_t seed) {
  std::uint64_t h = splitmix64(std::uint64_t(seed) * 0x9E3779B97F4A7C15ull + std::uint64_t(x));
  h = splitmix64(h ^ std::uint64_t(y) * 0xC2B2AE3D27D4EB4Full);
  h = splitmix64(h ^ std::uint64_t(z) * 0x165667B19E3779F9ull);
  return float(h >> 40) * 0x1.0p-24f;
}

float fade(float t) { return t * t * t * (t * (6.f * t - 15.f) + 10.f); }

}  // namespace

float value_noise(const Eigen::Vector3f& p, std::uint32_t seed) {
  if (!p.allFinite()) return 0.5f;
  // Far from the origin float loses the fraction; clamp to a range where it does not.
  const Eigen::Vector3f q = p.cwiseMax(-1e6f).cwiseMin(1e6f);
  const Eigen::Vector3f f = q.array().floor();
  const std::int64_t x = std::int64_t(f.x()), y = std::int64_t(f.y()), z = std::int64_t(f.z());
  const float tx = fade(q.x() - f.x()), ty = fade(q.y() - f.y()), tz = fade(q.z() - f.z());
  auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  float c[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      c[i][j] = lerp(lattice_value(x, y + i, z + j, seed), lattice_value(x + 1, y + i, z + j, seed),
                     tx);
  return lerp(lerp(c[0][0], c[1][0], ty), lerp(c[0][1], c[1][1], ty), tz);
}

float texture_value(const Eigen::Vector3f& p, float cell, int octaves, std::uint32_t seed) {
  float sum = 0.f, total = 0.f, amplitude = 1.f, frequency = 1.f / cell;
  for (int o = 0; o < std::max(octaves, 1); ++o) {
    sum += amplitude * value_noise(p * frequency, seed + 1013u * std::uint32_t(o));
    total += amplitude;
    amplitude *= 0.65f;
    frequency *= 2.f;
  }
  return std::clamp(sum / total, 0.f, 1.f);
}

Rgb texture_color(const Eigen::Vector3f& p, float cell, int octaves, std::uint32_t seed, float lo,
                  float hi) {
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    // Sums of octaves crowd around 0.5: stretch the contrast before mapping.
    const float t = std::clamp(0.5f + 2.f * (texture_value(p, cell, octaves, seed * 3u + c) - 0.5f),
                               0.f, 1.f);
    out[c] = lo + (hi - lo) * t;
  }
  return out;
}

FixedAreaLight FixedAreaLight::place(const Eigen::Vector3f& scene_centre, float scene_radius,
                                     float elevation_deg, float azimuth_deg, float distance,
                                     float angular_radius_deg, float strength) {
  const float el = elevation_deg * float(M_PI) / 180.f, az = azimuth_deg * float(M_PI) / 180.f;
  const Eigen::Vector3f dir(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  FixedAreaLight light;
  const float d = distance * scene_radius;
  const float alpha = angular_radius_deg * float(M_PI) / 180.f;
  light.centre = scene_centre + d * dir;
  light.axis_u = dir.unitOrthogonal();
  light.axis_v = dir.cross(light.axis_u).normalized();
  light.disc_radius = d * std::tan(alpha);
  const float area = float(M_PI) * light.disc_radius * light.disc_radius;
  // pi x strength = I / A x 2 pi (1 - cos alpha); 1 - cos written stably.
  const float one_minus_cos = 2.f * std::sin(0.5f * alpha) * std::sin(0.5f * alpha);
  light.intensity = strength * area / (2.f * std::max(one_minus_cos, 1e-12f));
  return light;
}

Eigen::Vector3f FixedAreaLight::sample(double u1, double u2) const {
  const float r = disc_radius * float(std::sqrt(u1)), phi = float(2 * M_PI * u2);
  return centre + r * std::cos(phi) * axis_u + r * std::sin(phi) * axis_v;
}

StudioTexture StudioTexture::place(const Eigen::Vector3f& scene_centre, float scene_radius,
                                   float radius_in_scene_radii, std::uint32_t seed) {
  StudioTexture t;
  t.centre = scene_centre;
  t.radius = radius_in_scene_radii * scene_radius;
  t.backdrop_cell = t.radius / 12.f;
  t.head_cell = scene_radius / 6.f;
  t.seed = seed;
  return t;
}

std::optional<Eigen::Vector3f> StudioTexture::backdrop_hit(const Eigen::Vector3f& origin,
                                                           const Eigen::Vector3f& direction) const {
  const double n = direction.cast<double>().norm();
  if (!(n > 0)) return std::nullopt;
  const Eigen::Vector3d d = direction.cast<double>() / n;
  const Eigen::Vector3d o = (origin - centre).cast<double>();
  const double r = radius, b = o.dot(d), c = o.squaredNorm() - r * r;
  if (!(c < 0)) return std::nullopt;  // not inside
  const double t = -b + std::sqrt(b * b - c);  // c < 0: one positive root
  return (origin.cast<double>() + t * d).cast<float>();
}

Rgb StudioTexture::backdrop_radiance(const Eigen::Vector3f& p) const {
  return texture_color(p - centre, backdrop_cell, 5, seed * 2u + 1u, 0.04f, 0.85f);
}

Rgb StudioTexture::head_albedo(const Eigen::Vector3f& p, const Rgb& base) const {
  const Rgb f = texture_color(p - centre, head_cell, 4, seed * 2u + 2u, 0.2f, 1.8f);
  return base.cwiseProduct(f).cwiseMax(0.f).cwiseMin(1.f);
}

}  // namespace hairfab
