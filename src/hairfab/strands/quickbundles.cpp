#include "hairfab/strands/quickbundles.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// K points of one strand, uniformly spaced by arc length, written to out.
void strand_features(std::span<const Vec3f> pts, std::size_t k, Vec3f* out) {
  const std::size_t n = pts.size();
  double length = 0;
  for (std::size_t i = 1; i < n; ++i) length += (pts[i] - pts[i - 1]).cast<double>().norm();
  if (n == 1 || !(length > 0) || !std::isfinite(length)) {
    std::fill(out, out + k, pts[0]);
    return;
  }
  std::size_t seg = 0;     // current segment [seg, seg + 1]
  double seg_start = 0;    // arc length at pts[seg]
  double seg_len = (pts[1] - pts[0]).cast<double>().norm();
  for (std::size_t j = 0; j < k; ++j) {
    if (j + 1 == k) {
      out[j] = pts[n - 1];
      break;
    }
    const double target = length * static_cast<double>(j) / static_cast<double>(k - 1);
    while (seg + 2 < n && seg_start + seg_len < target) {
      seg_start += seg_len;
      ++seg;
      seg_len = (pts[seg + 1] - pts[seg]).cast<double>().norm();
    }
    double t = seg_len > 0 ? (target - seg_start) / seg_len : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec3d p = pts[seg].cast<double>() * (1.0 - t) + pts[seg + 1].cast<double>() * t;
    out[j] = p.cast<float>();
  }
}

// Direct and flipped mean distances between a and b (both of size k).
double mdf(const Vec3f* a, const Vec3f* b, std::size_t k, bool* flipped) {
  double direct = 0, flip = 0;
  for (std::size_t i = 0; i < k; ++i) {
    direct += static_cast<double>((a[i] - b[i]).norm());
    flip += static_cast<double>((a[i] - b[k - 1 - i]).norm());
  }
  const bool f = flip < direct;
  if (flipped) *flipped = f;
  return (f ? flip : direct) / static_cast<double>(k);
}

// Core single pass over the strands listed in subset (all when empty).
// Labels of strands not in subset are left at 0.
QuickBundlesResult run_quickbundles(const std::vector<Vec3f>& features, std::size_t k,
                                    std::size_t num_strands,
                                    const std::vector<std::uint32_t>& subset, double threshold,
                                    std::size_t max_clusters) {
  QuickBundlesResult r;
  r.labels.assign(num_strands, 0);
  std::vector<std::vector<Vec3d>> sums;  // per cluster, K summed (oriented) points
  std::vector<Vec3f> centroid_flat;      // per cluster, K centroid points
  const std::size_t count = subset.empty() ? num_strands : subset.size();
  for (std::size_t ii = 0; ii < count; ++ii) {
    const std::size_t s = subset.empty() ? ii : subset[ii];
    const Vec3f* f = features.data() + s * k;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_c = 0;
    bool best_flip = false;
    for (std::size_t c = 0; c < r.sizes.size(); ++c) {
      bool flipped = false;
      const double d = mdf(centroid_flat.data() + c * k, f, k, &flipped);
      if (d < best) {
        best = d;
        best_c = c;
        best_flip = flipped;
      }
    }
    const bool capped = max_clusters > 0 && r.sizes.size() >= max_clusters;
    if (r.sizes.empty() || (!(best < threshold) && !capped)) {
      best_c = r.sizes.size();
      best_flip = false;
      sums.emplace_back(k, Vec3d::Zero());
      r.sizes.push_back(0);
      centroid_flat.resize(centroid_flat.size() + k);
    }
    std::vector<Vec3d>& sum = sums[best_c];
    const std::uint32_t n = ++r.sizes[best_c];
    Vec3f* cen = centroid_flat.data() + best_c * k;
    for (std::size_t i = 0; i < k; ++i) {
      sum[i] += f[best_flip ? k - 1 - i : i].cast<double>();
      cen[i] = (sum[i] / static_cast<double>(n)).cast<float>();
    }
    r.labels[s] = static_cast<std::uint32_t>(best_c);
  }
  r.centroids.resize(r.sizes.size());
  for (std::size_t c = 0; c < r.sizes.size(); ++c)
    r.centroids[c].assign(centroid_flat.begin() + c * k, centroid_flat.begin() + (c + 1) * k);
  return r;
}

}  // namespace

void QuickBundlesOptions::validate() const {
  validate_fields(*this, "quickbundles");
}

void QuickBundlesCountOptions::validate() const {
  validate_fields(*this, "quickbundles_count");
}

std::vector<Vec3f> quickbundles_features(const Strands& strands, std::size_t num_feature_points) {
  if (num_feature_points < 2)
    throw InvalidArgument("num_feature_points", "must be >= 2, got " +
                                                    std::to_string(num_feature_points));
  const std::size_t k = num_feature_points;
  std::vector<Vec3f> out(strands.num_strands() * k);
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    if (strands.strand_size(s) == 0)
      throw InvalidData("quickbundles: strand " + std::to_string(s) + " has no points");
    strand_features(strands.strand(s), k, out.data() + s * k);
  }
  return out;
}

double mdf_distance(std::span<const Vec3f> a, std::span<const Vec3f> b, bool* flipped) {
  if (a.size() != b.size())
    throw InvalidArgument("b", "has " + std::to_string(b.size()) + " points, a has " +
                                   std::to_string(a.size()));
  if (a.empty()) throw InvalidArgument("a", "must have at least one point");
  return mdf(a.data(), b.data(), a.size(), flipped);
}

QuickBundlesResult quickbundles(const Strands& strands, const QuickBundlesOptions& options) {
  options.validate();
  const std::vector<Vec3f> features = quickbundles_features(strands, options.num_feature_points);
  return run_quickbundles(features, options.num_feature_points, strands.num_strands(), {},
                          options.threshold, options.max_clusters);
}

QuickBundlesResult quickbundles_with_count(const Strands& strands, std::size_t target_clusters,
                                           const QuickBundlesCountOptions& options,
                                           double* threshold_used) {
  options.validate();
  if (target_clusters == 0) throw InvalidArgument("target_clusters", "must be >= 1");
  const std::size_t k = options.num_feature_points;
  const std::size_t num = strands.num_strands();
  const std::vector<Vec3f> features = quickbundles_features(strands, k);
  if (num == 0) {
    if (threshold_used) *threshold_used = 0;
    return {};
  }

  // Upper bound on any MDF distance: the bounding box diagonal of all features.
  Vec3f lo_corner = features[0], hi_corner = features[0];
  for (const Vec3f& p : features) {
    lo_corner = lo_corner.cwiseMin(p);
    hi_corner = hi_corner.cwiseMax(p);
  }
  const double diag = static_cast<double>((hi_corner - lo_corner).norm());
  const double theta_max = diag * 1.01 + 1e-12;     // one cluster for sure
  const double theta_min = theta_max * 1e-9;        // as many clusters as it gets

  const double tol_count = std::max(
      1.0, std::ceil(options.tolerance * static_cast<double>(target_clusters)));
  const double target = static_cast<double>(target_clusters);
  auto within = [&](std::size_t c) { return std::abs(static_cast<double>(c) - target) <= tol_count; };

  // Phase 1: coarse bisection on an evenly strided subsample.
  std::vector<std::uint32_t> subset;
  const std::size_t n_sample = std::max(options.sample_size, 10 * target_clusters);
  if (num > n_sample) {
    subset.reserve(n_sample);
    for (std::size_t i = 0; i < n_sample; ++i)
      subset.push_back(static_cast<std::uint32_t>(i * num / n_sample));
  }
  double theta = std::sqrt(theta_min * theta_max);
  if (!subset.empty()) {
    double lo = theta_min, hi = theta_max;
    for (std::size_t it = 0; it < options.max_iterations; ++it) {
      theta = std::sqrt(lo * hi);
      const std::size_t c = run_quickbundles(features, k, num, subset, theta, 0).num_clusters();
      if (within(c)) break;
      if (c > target_clusters) lo = theta; else hi = theta;
    }
  }

  // Phase 2: on all strands, bracket around theta (doubling/halving), then
  // bisect; keep the clustering closest to the target.
  QuickBundlesResult best;
  double best_theta = theta, best_err = std::numeric_limits<double>::infinity();
  std::size_t budget = options.max_iterations;
  auto eval = [&](double t) {
    QuickBundlesResult r = run_quickbundles(features, k, num, {}, t, 0);
    const std::size_t c = r.num_clusters();
    const double err = std::abs(static_cast<double>(c) - target);
    if (err < best_err) {
      best_err = err;
      best_theta = t;
      best = std::move(r);
    }
    if (budget > 0) --budget;
    return c;
  };
  std::size_t c = eval(theta);
  if (!within(c)) {
    double lo = theta, hi = theta;
    if (c > target_clusters) {  // theta too small: grow hi until count <= target
      while (budget > 0 && hi < theta_max) {
        lo = hi;
        hi = std::min(hi * 2, theta_max);
        c = eval(hi);
        if (within(c) || c <= target_clusters) break;
      }
    } else {  // theta too large: shrink lo until count >= target
      while (budget > 0 && lo > theta_min) {
        hi = lo;
        lo = std::max(lo / 2, theta_min);
        c = eval(lo);
        if (within(c) || c >= target_clusters) break;
      }
    }
    while (budget > 0 && !within(c) && hi > lo) {
      const double mid = std::sqrt(lo * hi);
      c = eval(mid);
      if (c > target_clusters) lo = mid; else hi = mid;
    }
  }
  if (threshold_used) *threshold_used = best_theta;
  return best;
}

Strands filter_small_bundles(const Strands& strands, const QuickBundlesResult& result,
                             double sigma, std::size_t* dropped) {
  if (!std::isfinite(sigma) || sigma < 0)
    throw InvalidArgument("sigma", "must be finite and >= 0, got " + std::to_string(sigma));
  const std::size_t n = strands.num_strands();
  if (result.labels.size() != n)
    throw InvalidArgument("result", "labels " + std::to_string(result.labels.size()) +
                                        " strands, the input has " + std::to_string(n));
  const std::size_t num_c = result.sizes.size();
  for (std::size_t s = 0; s < n; ++s)
    if (result.labels[s] >= num_c)
      throw InvalidArgument("result", "strand " + std::to_string(s) + " has label " +
                                          std::to_string(result.labels[s]) + " but only " +
                                          std::to_string(num_c) + " clusters exist");
  if (n == 0) {
    if (dropped) *dropped = 0;
    return strands;
  }
  const double min_size = sigma * static_cast<double>(n) / static_cast<double>(num_c);
  std::vector<bool> keep(n);
  std::size_t removed = 0;
  for (std::size_t s = 0; s < n; ++s) {
    keep[s] = static_cast<double>(result.sizes[result.labels[s]]) > min_size;
    if (!keep[s]) ++removed;
  }
  if (dropped) *dropped = removed;
  return strands.select(keep);
}

}  // namespace hairfab
