// Colour spaces. HSV (Smith 1978), the color space Echevarria et al. 2014 stylize hair in
// (section 5: filters act on H, S and V; V drives contrast and geometry).
// Components in [0, 1]; H is the hue angle / 360 degrees (red 0, green 1/3,
// blue 2/3), and 0 for grays (S = 0).
#pragma once

#include <Eigen/Core>

namespace hairfab {

Eigen::Vector3f rgb_to_hsv(const Eigen::Vector3f& rgb);
Eigen::Vector3f hsv_to_rgb(const Eigen::Vector3f& hsv);  // H taken modulo 1

// HSV with hue and saturation as a point of the chroma disc:
// (S cos 2 pi H, S sin 2 pi H, V). Hue is an angle and undefined for grays,
// so the stylization filters average this point, not H (a plain average of
// hues 0.95 and 0.05 is cyan, 0.5, instead of red), and read it back with
// atan2 and the radius (clamped to [0, 1]; V clamped below at 0).
Eigen::Vector3f rgb_to_hsv_disc(const Eigen::Vector3f& rgb);
Eigen::Vector3f hsv_disc_to_rgb(const Eigen::Vector3f& disc);

// CIE 1976 L*a*b* (CIE 15:2004 sec. 8.2.1) of linear RGB with the sRGB
// primaries (IEC 61966-2-1), relative to the D65 white that RGB (1, 1, 1)
// maps to: L* in [0, 100] for RGB in [0, 1], a*, b* of about +-100. The
// colour space of Bonneel et al. 2009's appearance feature (sec. 4.1:
// cluster centres in Lab, Euclidean ground distance). No clamping: RGB
// outside [0, 1] converts (L* > 100, negative XYZ through the linear
// branch); lab_to_linear_rgb inverts lab_to_linear_rgb to float rounding.
Eigen::Vector3f linear_rgb_to_lab(const Eigen::Vector3f& rgb);
Eigen::Vector3f lab_to_linear_rgb(const Eigen::Vector3f& lab);

}  // namespace hairfab
