// Geometric noise on strands: Bonneel, Paris, van de Panne, Durand, Drettakis,
// "Single Photo Estimation of Hair Appearance" (EGSR 2009), section 3.3, eq. 1.
// Vertex v of a strand moves by
//
//   dv = N_g * A * V * (alpha sin(2 pi alpha p) + 1/2 e^(3 alpha - 1))
//
// where alpha in [0, 1] is v's normalised curvilinear abscissa (arc length from
// the root / strand length), V a unit random direction and p in [0, 8] a
// uniform random frequency, both drawn once per strand, N_g the noise amplitude
// and A a hairstyle-specific scale (the paper's "given modeling scale").
//
// Deviation (keep_roots, on by default): the paper's profile is 1/2 e^-1 = 0.18
// at the root, so every root would leave the scalp. With keep_roots the root's
// value is subtracted,
//
//   dv = N_g * A * V * (alpha sin(2 pi alpha p) + 1/2 (e^(3 alpha - 1) - e^-1)),
//
// so dv(0) = 0 and roots stay bit-exact; keep_roots = false is eq. 1 literally.
//
// Degenerate strands: a one-point strand is its root (alpha = 0); a strand of
// zero length has alpha = 0 at every point (it moves rigidly by the root term,
// i.e. not at all with keep_roots). No NaN either way. Points, offsets and all
// attributes other than the positions are copied unchanged.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// A = this fraction of the bounding-box diagonal when GeometricNoiseOptions::scale is 0.
// The paper calls the noise "small-scale": with N_g = 1 the tip term 1/2 e^2 = 3.7
// moves tips by about 4% of the hairstyle's size, a perturbation, not a restyle.
inline constexpr double kGeometricNoiseAutoScaleFraction = 0.01;

struct GeometricNoiseOptions {
  float amplitude = 0.65f;
  double scale = 0;
  float max_frequency = 8;
  std::uint64_t seed = 1;
  bool keep_roots = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("amplitude", s.amplitude,
      {.min = 0,
       .help = "N_g, the noise amplitude (the middle of Bonneel's sampled range U[0.3, 1])",
       .ref = "Bonneel et al. 2009 sec. 3.3, eq. 1"});
    v("scale", s.scale,
      {.min = 0,
       .help = "A, the modeling scale in the strands' unit; 0 = 1% of the bounding-box diagonal"});
    v("max_frequency", s.max_frequency,
      {.min = 0,
       .help = "p ~ U[0, max_frequency]",
       .ref = "Bonneel et al. 2009 eq. 1: p in [0, 8]"});
    v("seed", s.seed, {.help = "per-strand draws use Rng::for_item(seed, strand index)"});
    v("keep_roots", s.keep_roots,
      {.help = "subtract the root term so roots stay on the scalp (a deviation)"});
  }
  void validate() const;
};

// The per-strand random draws of eq. 1 (exposed for tests and for tools that
// want to report them): V, a unit vector uniform on the sphere, and p.
struct GeometricNoiseDraw {
  Eigen::Vector3d direction;  // V, |V| = 1
  double frequency = 0;       // p in [0, max_frequency)
};
GeometricNoiseDraw draw_geometric_noise(std::uint64_t seed, std::size_t strand_index,
                                        float max_frequency);

// The automatic A: kGeometricNoiseAutoScaleFraction times the diagonal of the
// axis-aligned bounding box of all points (0 for no points).
double geometric_noise_auto_scale(const Strands& strands);

// Returns the strands with eq. 1 applied to every point (in parallel;
// deterministic for a seed and independent of the thread count). Throws
// InvalidArgument for bad options and InvalidData for invalid strands
// (Strands::validate; empty strands are allowed and stay empty).
Strands add_geometric_noise(const Strands& strands, const GeometricNoiseOptions& options = {});

}  // namespace hairfab
