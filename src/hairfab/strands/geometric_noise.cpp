#include "hairfab/strands/geometric_noise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// The bracket of eq. 1 at abscissa alpha for frequency p.
double profile(double alpha, double p, bool keep_roots) {
  const double root = keep_roots ? 0.5 * std::exp(-1.0) : 0.0;
  return alpha * std::sin(2.0 * M_PI * alpha * p) + 0.5 * std::exp(3.0 * alpha - 1.0) - root;
}

}  // namespace

void GeometricNoiseOptions::validate() const {
  validate_fields(*this, "noise");
}

GeometricNoiseDraw draw_geometric_noise(std::uint64_t seed, std::size_t strand_index,
                                        float max_frequency) {
  Rng rng = Rng::for_item(seed, strand_index);
  // Uniform on the sphere (Archimedes): z uniform in [-1, 1], azimuth uniform.
  const double z = rng.uniform(-1.0, 1.0);
  const double phi = rng.uniform(0.0, 2.0 * M_PI);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  GeometricNoiseDraw d;
  d.direction = Vec3d(r * std::cos(phi), r * std::sin(phi), z).normalized();
  d.frequency = rng.uniform(0.0, static_cast<double>(max_frequency));
  return d;
}

double geometric_noise_auto_scale(const Strands& strands) {
  if (strands.points.empty()) return 0;
  Vec3d lo = strands.points[0].cast<double>(), hi = lo;
  for (const Vec3f& p : strands.points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return kGeometricNoiseAutoScaleFraction * (hi - lo).norm();
}

Strands add_geometric_noise(const Strands& in, const GeometricNoiseOptions& opt) {
  opt.validate();
  in.validate({.allow_empty_strands = true});
  Strands out = in;
  const double a = opt.scale > 0 ? opt.scale : geometric_noise_auto_scale(in);
  const double gain = static_cast<double>(opt.amplitude) * a;
  if (!(gain > 0)) return out;
  if (gain > 1e30)
    throw InvalidArgument("noise.scale",
                          "times noise.amplitude must be at most 1e30 (float range), got " +
                              detail::format_number(gain),
                          InvalidArgument::kSentence);
  parallel_for(0, in.num_strands(), [&](std::size_t s) {
    const auto src = in.strand(s);
    const std::size_t n = src.size();
    if (n == 0) return;
    const GeometricNoiseDraw draw = draw_geometric_noise(opt.seed, s, opt.max_frequency);
    std::vector<double> arc(n, 0.0);
    for (std::size_t i = 1; i < n; ++i)
      arc[i] = arc[i - 1] + (src[i] - src[i - 1]).cast<double>().norm();
    const double length = arc[n - 1];
    auto dst = out.strand(s);
    for (std::size_t i = 0; i < n; ++i) {
      // Zero-length (or one-point) strands: every point is at the root, alpha = 0.
      const double alpha = length > 0 ? std::min(1.0, arc[i] / length) : 0.0;
      const double f = profile(alpha, draw.frequency, opt.keep_roots);
      if (f == 0) continue;  // keeps roots bit-exact with keep_roots
      dst[i] = (src[i].cast<double>() + gain * f * draw.direction).cast<float>();
    }
  });
  return out;
}

}  // namespace hairfab
