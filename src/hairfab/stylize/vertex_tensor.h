// The orientation tensor O on a mesh vertex (Echevarria et al. 2014 section
// 6.3): two orthogonal unit directions in the vertex's tangent plane, the
// gradient O_g (across the hair) and the tangent O_t (along it), scaled by
// magnitudes |O_g| >= |O_t| (the eigenvalues lambda1, lambda2 of the image
// structure tensor it was back-projected from, eq. 7). Both directions are
// sign-free (a line field): consumers flip them as they trace.
#pragma once

#include "hairfab/core/trimesh.h"

namespace hairfab {

struct VertexTensor {
  Vec3f gradient = Vec3f::Zero();  // unit O_g, in the tangent plane; zero where unknown
  Vec3f tangent = Vec3f::Zero();   // unit O_t = n x O_g; zero where unknown
  float gradient_magnitude = 0.f;  // |O_g| (eq. 7)
  float tangent_magnitude = 0.f;   // |O_t| (eq. 7)

  bool known() const { return gradient.squaredNorm() > 0.f; }
  // (|O_g| - |O_t|) / (|O_g| + |O_t|) in [0, 1] (eq. 3); 0 when both are 0.
  float anisotropy() const {
    const float sum = gradient_magnitude + tangent_magnitude;
    return sum > 0.f ? (gradient_magnitude - tangent_magnitude) / sum : 0.f;
  }
};

}  // namespace hairfab
