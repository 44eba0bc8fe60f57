#include "hairfab/strands/quickbundles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// count straight strands of `points` points parallel to y, rooted on a small
// ring of radius 0.1 around centre, length 2.
void add_bundle(Strands& s, const Vec3f& centre, std::size_t count, std::size_t points = 10) {
  for (std::size_t i = 0; i < count; ++i) {
    const float a = 2.f * float(M_PI) * static_cast<float>(i) / static_cast<float>(count);
    const Vec3f root = centre + Vec3f(0.1f * std::cos(a), 0.f, 0.1f * std::sin(a));
    std::vector<Vec3f> pts;
    for (std::size_t k = 0; k < points; ++k)
      pts.push_back(root + Vec3f(0.f, -2.f * static_cast<float>(k) / float(points - 1), 0.f));
    s.add_strand(pts);
  }
}

TEST(QuickBundlesTest, FeaturesAreUniformByArcLength) {
  Strands s;
  // Unevenly sampled straight strand of length 4 along x.
  const std::vector<Vec3f> pts = {Vec3f(0, 0, 0), Vec3f(0.5f, 0, 0), Vec3f(4, 0, 0)};
  s.add_strand(pts);
  const std::vector<Vec3f> one = {Vec3f(1, 2, 3)};
  s.add_strand(one);
  const auto f = quickbundles_features(s, 5);
  ASSERT_EQ(f.size(), 10u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR((f[k] - Vec3f(float(k), 0, 0)).norm(), 0.f, 1e-5f);
  for (int k = 5; k < 10; ++k) EXPECT_EQ(f[k], Vec3f(1, 2, 3));  // single point strand
}

TEST(QuickBundlesTest, MdfDistanceIsFlipInvariant) {
  const std::vector<Vec3f> a = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(2, 0, 0)};
  const std::vector<Vec3f> b = {Vec3f(2, 1, 0), Vec3f(1, 1, 0), Vec3f(0, 1, 0)};
  bool flipped = false;
  EXPECT_NEAR(mdf_distance(a, b, &flipped), 1.0, 1e-9);
  EXPECT_TRUE(flipped);
  EXPECT_NEAR(mdf_distance(a, a, &flipped), 0.0, 1e-12);
  EXPECT_FALSE(flipped);
  EXPECT_THROW(mdf_distance(a, std::span<const Vec3f>(b).first(2)), InvalidArgument);
}

TEST(QuickBundlesTest, TwoSeparatedBundlesGiveTwoClusters) {
  Strands s;
  add_bundle(s, Vec3f(0, 0, 0), 30);
  add_bundle(s, Vec3f(10, 0, 0), 20);
  QuickBundlesOptions opt;
  opt.threshold = 1.0;
  const QuickBundlesResult r = quickbundles(s, opt);
  ASSERT_EQ(r.num_clusters(), 2u);
  ASSERT_EQ(r.labels.size(), 50u);
  for (std::size_t i = 0; i < 30; ++i) EXPECT_EQ(r.labels[i], 0u);
  for (std::size_t i = 30; i < 50; ++i) EXPECT_EQ(r.labels[i], 1u);
  EXPECT_EQ(r.sizes, (std::vector<std::uint32_t>{30, 20}));
  ASSERT_EQ(r.centroids.size(), 2u);
  ASSERT_EQ(r.centroids[0].size(), 5u);
  // Centroid of bundle 0 runs down the y axis at x = z = 0.
  EXPECT_NEAR((r.centroids[0][0] - Vec3f(0, 0, 0)).norm(), 0.f, 1e-4f);
  EXPECT_NEAR((r.centroids[0][4] - Vec3f(0, -2, 0)).norm(), 0.f, 1e-4f);
  EXPECT_NEAR((r.centroids[1][2] - Vec3f(10, -1, 0)).norm(), 0.f, 1e-4f);
}

TEST(QuickBundlesTest, FlippedCopyJoinsSameClusterAndCentroidStaysOriented) {
  Strands s;
  add_bundle(s, Vec3f(0, 0, 0), 10);
  add_bundle(s, Vec3f(10, 0, 0), 10);
  // Reversed copy of strand 3 (tip first).
  std::vector<Vec3f> rev(s.strand(3).begin(), s.strand(3).end());
  std::reverse(rev.begin(), rev.end());
  s.add_strand(rev);
  QuickBundlesOptions opt;
  opt.threshold = 1.0;
  const QuickBundlesResult r = quickbundles(s, opt);
  ASSERT_EQ(r.num_clusters(), 2u);
  EXPECT_EQ(r.labels[20], r.labels[3]);
  EXPECT_EQ(r.sizes[r.labels[3]], 11u);
  // The flipped member was averaged in the matched orientation: the root of
  // the centroid is still near y = 0.
  EXPECT_NEAR(r.centroids[r.labels[3]][0].y(), 0.f, 1e-4f);
}

TEST(QuickBundlesTest, DeterministicAndThresholdMonotone) {
  const Strands s = testing::make_helix_strands(1500, 12, 3, true);
  QuickBundlesOptions opt;
  opt.threshold = 0.3;
  const QuickBundlesResult a = quickbundles(s, opt);
  const QuickBundlesResult b = quickbundles(s, opt);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.sizes, b.sizes);
  EXPECT_EQ(a.centroids, b.centroids);
  std::size_t total = 0;
  for (auto w : a.sizes) total += w;
  EXPECT_EQ(total, s.num_strands());

  std::size_t prev = std::numeric_limits<std::size_t>::max();
  for (double t : {0.05, 0.1, 0.2, 0.4, 0.8, 1.6, 5.0}) {
    opt.threshold = t;
    const std::size_t c = quickbundles(s, opt).num_clusters();
    EXPECT_LE(c, prev) << "threshold " << t;
    prev = c;
  }
  EXPECT_EQ(prev, 1u);  // theta beyond any distance: one cluster
}

TEST(QuickBundlesTest, MaxClustersCapsTheCount) {
  const Strands s = testing::make_helix_strands(800, 8, 5);
  QuickBundlesOptions opt;
  opt.threshold = 0.05;
  const std::size_t uncapped = quickbundles(s, opt).num_clusters();
  ASSERT_GT(uncapped, 40u);
  opt.max_clusters = 40;
  const QuickBundlesResult r = quickbundles(s, opt);
  EXPECT_EQ(r.num_clusters(), 40u);
  for (auto l : r.labels) EXPECT_LT(l, 40u);
}

TEST(QuickBundlesTest, FilterDropsPlantedTinyCluster) {
  Strands s;
  add_bundle(s, Vec3f(0, 0, 0), 50);
  add_bundle(s, Vec3f(10, 0, 0), 40);
  add_bundle(s, Vec3f(-10, 5, 0), 3);  // sparse outliers
  QuickBundlesOptions opt;
  opt.threshold = 1.0;
  const QuickBundlesResult r = quickbundles(s, opt);
  ASSERT_EQ(r.num_clusters(), 3u);
  // sigma N / C = 0.2 * 93 / 3 = 6.2: the 3-strand cluster goes.
  std::size_t dropped = 0;
  const Strands kept = filter_small_bundles(s, r, 0.2, &dropped);
  EXPECT_EQ(dropped, 3u);
  ASSERT_EQ(kept.num_strands(), 90u);
  for (std::size_t i = 0; i < 90; ++i) EXPECT_EQ(kept.strand(i)[0], s.strand(i)[0]);
  // sigma = 0 keeps everything.
  EXPECT_EQ(filter_small_bundles(s, r, 0.0, &dropped).num_strands(), 93u);
  EXPECT_EQ(dropped, 0u);
  // Mismatched result and bad sigma.
  QuickBundlesResult bad = r;
  bad.labels.pop_back();
  EXPECT_THROW(filter_small_bundles(s, bad), InvalidArgument);
  bad = r;
  bad.labels[0] = 7;
  EXPECT_THROW(filter_small_bundles(s, bad), InvalidArgument);
  EXPECT_THROW(filter_small_bundles(s, r, -1.0), InvalidArgument);
  EXPECT_THROW(filter_small_bundles(s, r, std::nan("")), InvalidArgument);
}

TEST(QuickBundlesTest, WithCountHitsTargetWithinTolerance) {
  const Strands s = testing::make_helix_strands(2000, 16);
  for (std::size_t target : {20u, 100u, 400u}) {
    QuickBundlesCountOptions opt;
    opt.sample_size = 500;
    double theta = 0;
    const QuickBundlesResult r = quickbundles_with_count(s, target, opt, &theta);
    const double tol = std::max(1.0, std::ceil(opt.tolerance * double(target)));
    EXPECT_LE(std::abs(double(r.num_clusters()) - double(target)), tol)
        << "target " << target << " got " << r.num_clusters();
    EXPECT_GT(theta, 0.0);
    // The returned clustering is the plain one at the reported threshold.
    QuickBundlesOptions plain;
    plain.threshold = theta;
    EXPECT_EQ(quickbundles(s, plain).labels, r.labels);
  }
}

TEST(QuickBundlesTest, EdgeCases) {
  Strands empty;
  EXPECT_EQ(quickbundles(empty).num_clusters(), 0u);
  EXPECT_EQ(quickbundles_with_count(empty, 5).num_clusters(), 0u);
  EXPECT_EQ(filter_small_bundles(empty, QuickBundlesResult{}).num_strands(), 0u);

  Strands singles;
  for (int i = 0; i < 4; ++i) {
    const std::vector<Vec3f> p = {Vec3f(float(i % 2) * 10.f, 0, 0)};
    singles.add_strand(p);
  }
  const QuickBundlesResult r = quickbundles(singles);
  EXPECT_EQ(r.num_clusters(), 2u);
  EXPECT_EQ(r.labels, (std::vector<std::uint32_t>{0, 1, 0, 1}));

  Strands with_empty = singles;
  with_empty.offsets.push_back(with_empty.offsets.back());
  EXPECT_THROW(quickbundles(with_empty), InvalidData);
}

TEST(QuickBundlesTest, BadOptionsThrowNamingTheField) {
  const Strands s = testing::make_helix_strands(10, 4);
  auto field = [&](const QuickBundlesOptions& o) {
    try {
      quickbundles(s, o);
    } catch (const InvalidArgument& e) {
      return e.option();
    }
    return std::string("none");
  };
  QuickBundlesOptions o;
  o.num_feature_points = 1;
  EXPECT_EQ(field(o), "quickbundles.num_feature_points");
  o = {};
  o.threshold = 0;
  EXPECT_EQ(field(o), "quickbundles.threshold");
  o.threshold = -1;
  EXPECT_EQ(field(o), "quickbundles.threshold");
  o.threshold = std::numeric_limits<double>::infinity();
  EXPECT_EQ(field(o), "quickbundles.threshold");

  QuickBundlesCountOptions c;
  EXPECT_THROW(quickbundles_with_count(s, 0, c), InvalidArgument);
  c.sample_size = 0;
  EXPECT_THROW(quickbundles_with_count(s, 3, c), InvalidArgument);
  c = {};
  c.tolerance = -0.1;
  EXPECT_THROW(quickbundles_with_count(s, 3, c), InvalidArgument);
  c = {};
  c.max_iterations = 0;
  EXPECT_THROW(quickbundles_with_count(s, 3, c), InvalidArgument);
  c = {};
  c.num_feature_points = 0;
  EXPECT_THROW(quickbundles_with_count(s, 3, c), InvalidArgument);
  EXPECT_THROW(quickbundles_features(s, 1), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
