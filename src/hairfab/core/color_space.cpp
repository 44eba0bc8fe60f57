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

}  // namespace hairfab
