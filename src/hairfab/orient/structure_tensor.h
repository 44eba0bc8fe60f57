// Local image orientation from the smoothed structure tensor (Brox et al.,
// "Nonlinear structure tensors", 2006; smoothed as Kyprianidis & Kang 2011),
// the first stage of Echevarria et al. 2014's feature-preserving filter
// (section 6.1) and the orientation layer that multi-view stereo shares.
//
//   S = G_sigma_d * sum_c (grad I_c)(grad I_c)^T  =  [E F; F G]
//
// grad I_c: the 3x3 Sobel derivatives of each channel (divided by 8, so a
// unit ramp has gradient 1), summed over the channels. The eigenvalues
// lambda1 >= lambda2 >= 0 of S and their eigenvectors give the gradient
// direction (lambda1: across the hair) and the tangent (lambda2: along it);
// Echevarria's orientation tensor O has those eigenvectors as rows, scaled
// by their eigenvalues (|O_g| = lambda1, |O_t| = lambda2), and the
// anisotropy A = (lambda1 - lambda2) / (lambda1 + lambda2) is in [0, 1]
// (0: no preferred direction, 1: a perfectly straight pattern).
//
// Pixel coordinates are the image's (x right, y down). Angles follow the
// synthetic capture's orientation maps (render/synthetic_capture.h): an
// undirected angle in [0, pi) counter-clockwise from +x as seen on screen
// (towards the image top), so a vertical strand is pi/2.
#pragma once

#include <Eigen/Core>

#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct StructureTensorOptions {
  // Standard deviation of the Gaussian that smooths the tensor, pixels.
  double sigma_d = 4.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sigma_d", s.sigma_d,
      {.min = 0, .max = 100, .unit = "px", .help = "Gaussian smoothing of the structure tensor (0 = none)",
       .ref = "Echevarria et al. 2014 section 6.1: sigma_d = 4"});
  }
};

// The orientation at one pixel, from its tensor entries.
struct LocalOrientation {
  Eigen::Vector2f gradient = {1, 0};  // unit, across the structure (lambda1)
  Eigen::Vector2f tangent = {0, 1};   // unit, along it (lambda2), gradient rotated by +90 degrees
  float lambda1 = 0, lambda2 = 0;     // eigenvalues, lambda1 >= lambda2 >= 0
  float anisotropy = 0;               // (lambda1 - lambda2) / (lambda1 + lambda2); 0 when both are 0
  float angle = 0;                    // of the tangent, [0, pi), counter-clockwise on screen
};

// Eigen-analysis of [E F; F G]. A flat patch (E = F = G = 0) gets gradient
// +x, tangent +y, anisotropy 0.
LocalOrientation local_orientation(float e, float f, float g);

// The smoothed structure tensor of `image` (any channel count >= 1): a
// 3-channel image (E, F, G) of the same size. Borders replicate the edge
// pixels. Throws InvalidArgument for an empty image or bad options.
Image structure_tensor(const Image& image, const StructureTensorOptions& options = {});

// The orientation at (x, y) of a tensor image from structure_tensor, in
// index space (pixel (i, j)'s centre at (i, j), as sample_bilinear), the
// tensor interpolated bilinearly (clamped to the image): the tensor, unlike
// a per-pixel vector field, has no sign to flip between neighbours.
LocalOrientation orientation_at(const Image& tensor, float x, float y);

// (angle, anisotropy, valid) per pixel, the layout of the synthetic
// capture's orientation maps; valid is 1 where the tensor is not zero.
Image orientation_map(const Image& tensor);

}  // namespace hairfab
