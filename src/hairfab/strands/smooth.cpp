#include "hairfab/strands/smooth.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

constexpr std::size_t kMaxTaps = 256;  // Gaussian window: at most this many points either side

void laplacian_pass(std::vector<Vec3d>& p, std::vector<Vec3d>& tmp, double lambda, bool fix_tip) {
  const std::size_t n = p.size();
  tmp = p;
  for (std::size_t i = 1; i + 1 < n; ++i)
    tmp[i] = p[i] + lambda * (0.5 * (p[i - 1] + p[i + 1]) - p[i]);
  if (!fix_tip && n >= 3)
    tmp[n - 1] = p[n - 1] - 0.5 * lambda * (p[n - 1] - 2.0 * p[n - 2] + p[n - 3]);
  p.swap(tmp);
}

void gaussian_pass(std::vector<Vec3d>& p, std::vector<Vec3d>& tmp, double sigma, bool fix_tip) {
  const std::size_t n = p.size();
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  const double L = s[n - 1], reach = 3.0 * sigma, inv = 1.0 / (2.0 * sigma * sigma);
  // The kernel is shifted to reach 0 at the cut-off so that whether a point
  // exactly at 3 sigma is included (rounding) does not matter.
  const double floor_w = std::exp(-reach * reach * inv);
  auto kernel = [&](double d) { return std::max(0.0, std::exp(-d * d * inv) - floor_w); };
  tmp = p;
  // Window also cut at kMaxTaps points either side (bounds the cost of a
  // sigma spanning many segments; such a kernel is flat there anyway).
  constexpr std::size_t W = kMaxTaps;
  std::size_t lo = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (i == n - 1 && fix_tip) break;
    while (s[lo] < s[i] - reach) ++lo;
    Vec3d acc = Vec3d::Zero();
    double wsum = 0;
    const std::size_t first = std::max(lo, i > W ? i - W : 0), last = std::min(n - 1, i + W);
    for (std::size_t k = first; k <= last && s[k] <= s[i] + reach; ++k) {
      const double w = kernel(s[k] - s[i]);
      acc += w * p[k];
      wsum += w;
    }
    // Odd reflection about the root: virtual point 2 p_0 - p_k at arc -s_k.
    for (std::size_t k = 1; k < n && i + k <= W && s[k] <= reach - s[i]; ++k) {
      const double w = kernel(s[k] + s[i]);
      acc += w * (2.0 * p[0] - p[k]);
      wsum += w;
    }
    // Odd reflection about a fixed tip: 2 p_n - p_k at arc 2 L - s_k.
    if (fix_tip)
      for (std::size_t k = n - 1;
           k-- > 0 && (2 * L - s[k]) <= s[i] + reach && 2 * (n - 1) - k - i <= W;) {
        const double dk = 2 * L - s[k] - s[i];
        const double w = kernel(dk);
        acc += w * (2.0 * p[n - 1] - p[k]);
        wsum += w;
      }
    if (wsum > 0) tmp[i] = acc / wsum;
  }
  p.swap(tmp);
}

}  // namespace

void SmoothOptions::validate() const {
  validate_fields(*this, "smooth");
  if (fix_tip && preserve_segment_lengths)
    throw InvalidArgument("smooth.preserve_segment_lengths",
                          "cannot be combined with fix_tip (restoring lengths moves the tip)",
                          InvalidArgument::kSentence);
}

Strands smooth_strands(const Strands& in, const SmoothOptions& opt) {
  opt.validate();
  Strands out = in;
  if (opt.iterations == 0) return out;
  parallel_for(0, in.num_strands(), [&](std::size_t s) {
    const auto src = in.strand(s);
    const std::size_t n = src.size();
    if (n < 3) return;
    for (const Vec3f& q : src)
      if (!q.allFinite()) return;
    std::vector<Vec3d> p(n), tmp;
    for (std::size_t i = 0; i < n; ++i) p[i] = src[i].cast<double>();
    double length = 0;
    for (std::size_t i = 1; i < n; ++i) length += (p[i] - p[i - 1]).norm();
    if (!(length > 0)) return;
    const double sigma = opt.sigma > 0 ? opt.sigma : 2.0 * length / static_cast<double>(n - 1);
    for (int it = 0; it < opt.iterations; ++it) {
      if (opt.method == SmoothMethod::kLaplacian)
        laplacian_pass(p, tmp, opt.strength, opt.fix_tip);
      else
        gaussian_pass(p, tmp, sigma, opt.fix_tip);
    }
    if (opt.preserve_segment_lengths) {
      tmp.assign(n, p[0]);
      for (std::size_t i = 1; i < n; ++i) {
        const Vec3d orig = (src[i] - src[i - 1]).cast<double>();
        Vec3d dir = p[i] - p[i - 1];
        const double dl = dir.norm(), ol = orig.norm();
        dir = dl > 0 ? Vec3d(dir / dl) : (ol > 0 ? Vec3d(orig / ol) : Vec3d::Zero());
        tmp[i] = tmp[i - 1] + ol * dir;
      }
      p.swap(tmp);
    }
    auto dst = out.strand(s);
    for (std::size_t i = 1; i < n; ++i) dst[i] = p[i].cast<float>();
    if (opt.fix_tip) dst[n - 1] = src[n - 1];  // bit-exact
  });
  return out;
}

}  // namespace hairfab
