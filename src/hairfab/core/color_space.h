// HSV (Smith 1978), the color space Echevarria et al. 2014 stylize hair in
// (section 5: filters act on H, S and V; V drives contrast and geometry).
// Components in [0, 1]; H is the hue angle / 360 degrees (red 0, green 1/3,
// blue 2/3), and 0 for grays (S = 0).
#pragma once

#include <Eigen/Core>

namespace hairfab {

Eigen::Vector3f rgb_to_hsv(const Eigen::Vector3f& rgb);
Eigen::Vector3f hsv_to_rgb(const Eigen::Vector3f& hsv);  // H taken modulo 1

}  // namespace hairfab
