#include "hairfab/core/color_space.h"

#include <algorithm>
#include <cmath>

namespace hairfab {

Eigen::Vector3f rgb_to_hsv(const Eigen::Vector3f& rgb) {
  const float r = rgb.x(), g = rgb.y(), b = rgb.z();
  const float max = std::max({r, g, b}), min = std::min({r, g, b}), chroma = max - min;
  float h = 0.f;
  if (chroma > 0.f) {
    if (max == r)
      h = std::fmod((g - b) / chroma + 6.f, 6.f);
    else if (max == g)
      h = (b - r) / chroma + 2.f;
    else
      h = (r - g) / chroma + 4.f;
    h /= 6.f;
  }
  const float s = max > 0.f ? chroma / max : 0.f;
  return {h >= 1.f ? h - 1.f : h, s, max};
}

Eigen::Vector3f hsv_to_rgb(const Eigen::Vector3f& hsv) {
  float h = hsv.x() - std::floor(hsv.x());
  const float s = hsv.y(), v = hsv.z();
  const float c = v * s, h6 = h * 6.f;
  const float x = c * (1.f - std::abs(std::fmod(h6, 2.f) - 1.f));
  Eigen::Vector3f rgb;
  switch (std::min(int(h6), 5)) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  return rgb + Eigen::Vector3f::Constant(v - c);
}

namespace {
constexpr float kTwoPi = 6.28318530717959f;
}

Eigen::Vector3f rgb_to_hsv_disc(const Eigen::Vector3f& rgb) {
  const Eigen::Vector3f hsv = rgb_to_hsv(rgb);
  return {hsv.y() * std::cos(kTwoPi * hsv.x()), hsv.y() * std::sin(kTwoPi * hsv.x()), hsv.z()};
}

Eigen::Vector3f hsv_disc_to_rgb(const Eigen::Vector3f& disc) {
  float h = std::atan2(disc.y(), disc.x()) / kTwoPi;
  if (h < 0.f) h += 1.f;
  return hsv_to_rgb({h, std::clamp(std::hypot(disc.x(), disc.y()), 0.f, 1.f), std::max(disc.z(), 0.f)});
}

namespace {
// IEC 61966-2-1 (sRGB), linear RGB -> CIE XYZ, and its inverse. The rows of
// the forward matrix sum to the D65 white (Xn, Yn, Zn) below, so RGB white
// is Lab (100, 0, 0).
constexpr double kRgbToXyz[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                    {0.2126729, 0.7151522, 0.0721750},
                                    {0.0193339, 0.1191920, 0.9503041}};
constexpr double kXyzToRgb[3][3] = {{3.2404542, -1.5371385, -0.4985314},
                                    {-0.9692660, 1.8760108, 0.0415560},
                                    {0.0556434, -0.2040259, 1.0572252}};
constexpr double kWhite[3] = {0.4124564 + 0.3575761 + 0.1804375,
                              0.2126729 + 0.7151522 + 0.0721750,
                              0.0193339 + 0.1191920 + 0.9503041};
// CIE 15:2004 eq. 8.6: f(t) = t^(1/3) above (6/29)^3, linear below.
constexpr double kDelta = 6.0 / 29.0;

double lab_f(double t) {
  return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0;
}
double lab_f_inverse(double f) {
  return f > kDelta ? f * f * f : 3 * kDelta * kDelta * (f - 4.0 / 29.0);
}
}  // namespace

Eigen::Vector3f linear_rgb_to_lab(const Eigen::Vector3f& rgb) {
  double f[3];
  for (int i = 0; i < 3; ++i)
    f[i] = lab_f((kRgbToXyz[i][0] * rgb.x() + kRgbToXyz[i][1] * rgb.y() + kRgbToXyz[i][2] * rgb.z()) /
                 kWhite[i]);
  return {float(116 * f[1] - 16), float(500 * (f[0] - f[1])), float(200 * (f[1] - f[2]))};
}

Eigen::Vector3f lab_to_linear_rgb(const Eigen::Vector3f& lab) {
  const double fy = (lab.x() + 16.0) / 116.0;
  const double xyz[3] = {kWhite[0] * lab_f_inverse(fy + lab.y() / 500.0),
                         kWhite[1] * lab_f_inverse(fy),
                         kWhite[2] * lab_f_inverse(fy - lab.z() / 200.0)};
  Eigen::Vector3f rgb;
  for (int i = 0; i < 3; ++i)
    rgb[i] = float(kXyzToRgb[i][0] * xyz[0] + kXyzToRgb[i][1] * xyz[1] + kXyzToRgb[i][2] * xyz[2]);
  return rgb;
}

}  // namespace hairfab
