// QuickBundles strand clustering (Garyfallidis et al., "QuickBundles, a
// method for tractography simplification", Frontiers in Neuroscience 2012)
// and the sparse-bundle filter of Chen et al. ("3D printed hair from
// strand-level hairstyles", section 4.1, eq. 1).
//
// Every strand is reduced to K feature points picked uniformly by arc length
// (root and tip included). Two strands are compared with the minimum average
// direct-flip distance
//
//   MDF(s, t) = min( mean_i |s_i - t_i|, mean_i |s_i - t_{K-1-i}| ),
//
// so a strand and its reversed copy are at distance 0. QuickBundles makes a
// single pass over the strands in input order: a strand joins the nearest
// cluster (by MDF to the cluster centroid) when that distance is below the
// threshold theta, and otherwise opens a new cluster. The centroid of a
// cluster is the mean of its members' feature points, each member taken in
// the orientation (direct or flipped) it was matched in; it is updated
// incrementally. Cost: O(#S * #clusters * K); the result is deterministic
// for a given input order.
//
// Strands with a single point get K feature points all equal to that point
// (a strand of zero length, all points coincident, likewise); they cluster
// like any other strand. Strands with no points are rejected (InvalidData).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct QuickBundlesOptions {
  // K, feature points per strand, uniformly spaced by arc length.
  std::size_t num_feature_points = 5;
  // theta, MDF distance threshold in strand units (Strands::unit): a strand
  // farther than theta from every centroid opens a new cluster. Pick it
  // relative to the hairstyle's scale; quickbundles_with_count finds it from
  // a target cluster count instead.
  double threshold = 1.0;
  // Optional cap on the number of clusters; 0 = no cap (classic
  // QuickBundles). Once the cap is reached, a strand farther than theta from
  // every centroid joins the nearest cluster instead of opening a new one.
  std::size_t max_clusters = 0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("num_feature_points", s.num_feature_points,
      {.min = 2,
       .help = "K, feature points per strand (uniform by arc length)",
       .ref = "Chen et al. sec. 4.1: K = 5"});
    v("threshold", s.threshold,
      {.min = 0,
       .min_exclusive = true,
       .help = "theta, MDF distance threshold in the strands' unit",
       .ref = "Garyfallidis et al. 2012"});
    v("max_clusters", s.max_clusters,
      {.help = "cap on the number of clusters, 0 = none (Chen et al.'s cutoff is C = 400 for ~10k "
               "strands)"});
  }
  void validate() const;
};

struct QuickBundlesResult {
  std::vector<std::uint32_t> labels;            // #S cluster id of each strand
  std::vector<std::vector<Vec3f>> centroids;    // #C centroids, K points each
  std::vector<std::uint32_t> sizes;             // #C number of strands per cluster

  std::size_t num_clusters() const { return sizes.size(); }
};

// K feature points of every strand, strand after strand (#S * K points).
// Throws InvalidArgument("num_feature_points") for K < 2 and InvalidData for
// a strand with no points.
std::vector<Vec3f> quickbundles_features(const Strands& strands, std::size_t num_feature_points);

// MDF distance between two feature point sequences of equal size K >= 1.
// Sets *flipped (if given) to whether the flipped orientation of b was the
// closer one (ties: direct). Throws InvalidArgument("b") on a size mismatch.
double mdf_distance(std::span<const Vec3f> a, std::span<const Vec3f> b,
                    bool* flipped = nullptr);

// Clusters the strands with a fixed threshold (options.threshold).
QuickBundlesResult quickbundles(const Strands& strands, const QuickBundlesOptions& options = {});

struct QuickBundlesCountOptions {
  std::size_t num_feature_points = 5;  // K, as in QuickBundlesOptions
  // Strands used for the coarse bisection of theta: every (#S / n)-th strand
  // with n = max(sample_size, 10 * target) (all strands when #S <= n).
  std::size_t sample_size = 2000;
  // Accepted relative deviation of the cluster count from the target: the
  // search stops once |#C - target| <= max(1, ceil(tolerance * target)).
  double tolerance = 0.1;
  // Bisection steps per phase (coarse on the sample, then on all strands).
  std::size_t max_iterations = 30;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("num_feature_points", s.num_feature_points,
      {.min = 2, .help = "K, feature points per strand", .ref = "Chen et al. sec. 4.1: K = 5"});
    v("sample_size", s.sample_size, {.min = 1, .help = "strands of the coarse bisection of theta"});
    v("tolerance", s.tolerance,
      {.min = 0, .help = "accepted relative deviation of the cluster count"});
    v("max_iterations", s.max_iterations, {.min = 1, .help = "bisection steps per phase"});
  }
  void validate() const;
};

// QuickBundles with theta chosen so that about target_clusters clusters
// result (no cap is applied). theta is bisected (geometrically) first on a
// deterministic evenly strided subsample, then refined on all strands.
// Guarantee: the returned clustering is the one closest to the target among
// those evaluated on all strands; it lies within the tolerance above whenever
// the search finds such a theta (QuickBundles' count is only roughly
// monotone in theta, and some counts may be unreachable, e.g. a target above
// the number of distinct strands). The threshold used is returned in
// *threshold_used if given. Throws InvalidArgument("target_clusters") for 0.
QuickBundlesResult quickbundles_with_count(const Strands& strands, std::size_t target_clusters,
                                           const QuickBundlesCountOptions& options = {},
                                           double* threshold_used = nullptr);

// Chen et al. eq. 1: keeps the strands of clusters c with W_c > sigma * N / C
// (W_c the cluster's size, N the number of strands, C the number of
// clusters) and drops the others; attributes follow, order is kept. The
// number of dropped strands goes to *dropped if given. Throws
// InvalidArgument("result") when result does not label exactly these strands
// and InvalidArgument("sigma") for a negative or non-finite sigma.
Strands filter_small_bundles(const Strands& strands, const QuickBundlesResult& result,
                             double sigma = 0.2, std::size_t* dropped = nullptr);

}  // namespace hairfab
