#include "hairfab/appearance/earth_movers_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A signature of n clusters: Lab colours of hair-like spread around a
// random centre, positive weights summing to 1 (float).
ColorSignature random_signature(std::mt19937& rng, int n) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const Eigen::Vector3f centre(20 + 60 * u(rng), -20 + 40 * u(rng), -20 + 50 * u(rng));
  ColorSignature s;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    s.colors.push_back(
        centre + Eigen::Vector3f(30 * (u(rng) - 0.5f), 20 * (u(rng) - 0.5f), 25 * (u(rng) - 0.5f)));
    s.weights.push_back(0.05f + u(rng));
    sum += s.weights.back();
  }
  for (float& w : s.weights) w = float(w / sum);
  return s;
}

// OpenCV's EMD (Rubner's code in imgproc) on float signatures [w, L, a, b].
double opencv_emd(const ColorSignature& a, const ColorSignature& b) {
  const auto to_mat = [](const ColorSignature& s) {
    cv::Mat m(int(s.size()), 4, CV_32F);
    for (int i = 0; i < int(s.size()); ++i) {
      m.at<float>(i, 0) = s.weights[i];
      for (int k = 0; k < 3; ++k) m.at<float>(i, k + 1) = s.colors[i][k];
    }
    return m;
  };
  return cv::EMD(to_mat(a), to_mat(b), cv::DIST_L2);
}

TEST(EarthMoversDistance, AgreesWithOpenCv) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> size(1, 60);
  double worst = 0;
  for (int t = 0; t < 300; ++t) {
    const int m = t < 60 ? t + 1 : size(rng), n = t < 60 ? 60 - t : size(rng);
    const ColorSignature a = random_signature(rng, m), b = random_signature(rng, n);
    const double ours = earth_movers_distance(a, b), theirs = opencv_emd(a, b);
    EXPECT_NEAR(ours, theirs, 1e-4 * std::max(1.0, theirs)) << m << " x " << n;
    worst = std::max(worst, std::abs(ours - theirs) / std::max(1.0, theirs));
  }
  RecordProperty("worst_relative_difference", testing::PrintToString(worst));
}

TEST(EarthMoversDistance, IsSymmetricZeroOnItselfAndObeysTheTriangleInequality) {
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> size(1, 50);
  for (int t = 0; t < 100; ++t) {
    const ColorSignature a = random_signature(rng, size(rng)), b = random_signature(rng, size(rng)),
                         c = random_signature(rng, size(rng));
    const double ab = earth_movers_distance(a, b), ba = earth_movers_distance(b, a);
    const double bc = earth_movers_distance(b, c), ac = earth_movers_distance(a, c);
    EXPECT_NEAR(ab, ba, 1e-9 * (1 + ab));
    EXPECT_LE(ac, ab + bc + 1e-9 * (1 + ac));
    EXPECT_NEAR(earth_movers_distance(a, a), 0, 1e-9);
    EXPECT_GT(ab, 0);
  }
}

// One cluster on one side: all its mass goes to every cluster of the other,
// EMD = sum_j w_j |c - C_j|.
TEST(EarthMoversDistance, OneClusterIsTheWeightedMeanDistance) {
  std::mt19937 rng(3);
  for (const int n : {1, 2, 7, 60}) {
    const ColorSignature one = random_signature(rng, 1), many = random_signature(rng, n);
    double want = 0;
    for (int j = 0; j < n; ++j)
      want += double(many.weights[j]) *
              (one.colors[0].cast<double>() - many.colors[j].cast<double>()).norm();
    double sum = 0;
    for (const float w : many.weights) sum += w;
    want /= sum;
    EXPECT_NEAR(earth_movers_distance(one, many), want, 1e-9 * want) << n;
    EXPECT_NEAR(earth_movers_distance(many, one), want, 1e-9 * want) << n;
  }
}

// A translated copy: the optimal plan moves every cluster by t (the centroid
// bound |t| is reached), so EMD = |t| = the lower bound.
TEST(EarthMoversDistance, TranslationCostsItsLength) {
  std::mt19937 rng(4);
  const ColorSignature a = random_signature(rng, 40);
  ColorSignature b = a;
  const Eigen::Vector3f t(3.f, -4.f, 12.f);  // length 13
  for (Eigen::Vector3f& c : b.colors) c += t;
  EXPECT_NEAR(earth_movers_distance(a, b), 13.0, 1e-5);
  EXPECT_NEAR(emd_centroid_lower_bound(a, b), 13.0, 1e-5);
}

// Zero-weight clusters take no part, wherever their colour; the weights'
// scale does not matter (each side is normalised).
TEST(EarthMoversDistance, ZeroWeightClustersAndScaleDoNotMatter) {
  std::mt19937 rng(5);
  const ColorSignature a = random_signature(rng, 20), b = random_signature(rng, 30);
  ColorSignature a0 = a, b0 = b;
  a0.colors.insert(a0.colors.begin() + 3, Eigen::Vector3f(100, 90, -90));
  a0.weights.insert(a0.weights.begin() + 3, 0.f);
  b0.colors.push_back(Eigen::Vector3f(0, 0, 0));
  b0.weights.push_back(0.f);
  EXPECT_EQ(earth_movers_distance(a0, b0), earth_movers_distance(a, b));
  ColorSignature scaled = a;
  for (float& w : scaled.weights) w *= 3.f;
  EXPECT_NEAR(earth_movers_distance(scaled, b), earth_movers_distance(a, b), 1e-6);
  // Identical colours with different weights on both sides.
  ColorSignature c = a;
  std::reverse(c.weights.begin(), c.weights.end());
  EXPECT_NEAR(earth_movers_distance(a, c), opencv_emd(a, c), 1e-4);
}

TEST(EarthMoversDistance, CentroidBoundIsALowerBound) {
  std::mt19937 rng(6);
  std::uniform_int_distribution<int> size(1, 50);
  for (int t = 0; t < 200; ++t) {
    const ColorSignature a = random_signature(rng, size(rng)), b = random_signature(rng, size(rng));
    const double bound = emd_centroid_lower_bound(a, b), emd = earth_movers_distance(a, b);
    EXPECT_LE(bound, emd + 1e-9 * (1 + emd));
    EXPECT_GT(bound, 0);
  }
}

// OpenCV with a user cost matrix (signatures of weights only) solves the
// general problem; random non-metric costs and highly degenerate problems
// (assignment problems: every supply and demand equal; integer costs with
// many ties) exercise the pivoting and Bland's rule.
double opencv_emd(const std::vector<double>& supply, const std::vector<double>& demand,
                  const std::vector<double>& cost) {
  cv::Mat a(int(supply.size()), 1, CV_32F), b(int(demand.size()), 1, CV_32F);
  for (int i = 0; i < a.rows; ++i) a.at<float>(i) = float(supply[i]);
  for (int j = 0; j < b.rows; ++j) b.at<float>(j) = float(demand[j]);
  cv::Mat c(a.rows, b.rows, CV_32F);
  for (int i = 0; i < a.rows; ++i)
    for (int j = 0; j < b.rows; ++j) c.at<float>(i, j) = float(cost[std::size_t(i) * b.rows + j]);
  return cv::EMD(a, b, cv::DIST_USER, c);
}

TEST(EarthMoversDistance, GeneralProblemsAgreeWithOpenCv) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> size(1, 40), small_int(0, 3);
  for (int t = 0; t < 150; ++t) {
    const int kind = t % 3;  // 0 random, 1 assignment, 2 integer ties
    const int m = size(rng), n = kind == 1 ? m : size(rng);
    std::vector<double> a(m), b(n), c(std::size_t(m) * n);
    double sa = 0, sb = 0;
    for (double& x : a) sa += x = kind == 0 ? 0.1 + u(rng) : 1.0;
    for (double& x : b) sb += x = kind == 0 ? 0.1 + u(rng) : 1.0;
    for (double& x : a) x /= sa;
    for (double& x : b) x /= sb;
    for (double& x : c) x = kind == 2 ? small_int(rng) : 10 * u(rng);
    const double ours = earth_movers_distance(a, b, c), theirs = opencv_emd(a, b, c);
    EXPECT_NEAR(ours, theirs, 1e-4 * std::max(1.0, theirs))
        << "kind " << kind << ", " << m << " x " << n;
    // Bland's rule alone (the fallback after a run of degenerate pivots)
    // reaches the same optimum.
    EXPECT_NEAR(detail::earth_movers_distance(a, b, c, true), ours, 1e-9 * (1 + ours));
  }
}

// A textbook instance (Taha, Operations Research, the SunRay transport
// example): supplies 15, 25, 10, demands 5, 15, 15, 15, optimum 435.
TEST(EarthMoversDistance, TextbookTransportationProblem) {
  const std::vector<double> supply{15, 25, 10}, demand{5, 15, 15, 15};
  const std::vector<double> cost{10, 2, 20, 11, 12, 7, 9, 20, 4, 14, 16, 18};
  EXPECT_NEAR(earth_movers_distance(supply, demand, cost), 435.0, 1e-9);
}

TEST(EarthMoversDistance, DegenerateAndBadInput) {
  // Equal costs: every plan costs the same.
  const std::vector<double> half{0.5, 0.5}, third{1 / 3.0, 1 / 3.0, 1 / 3.0};
  EXPECT_NEAR(earth_movers_distance(half, third, std::vector<double>(6, 2.5)), 2.5, 1e-12);
  // All mass zero on both sides: nothing to move.
  EXPECT_EQ(earth_movers_distance(std::vector<double>{0, 0}, std::vector<double>{0},
                                  std::vector<double>{1, 2}),
            0.0);
  const std::vector<double> cost6(6, 1.0);
  EXPECT_THROW(earth_movers_distance(half, std::vector<double>{0.5, 0.6, 0.1}, cost6),
               InvalidArgument);
  EXPECT_THROW(earth_movers_distance(half, third, std::vector<double>(5, 1.0)), InvalidArgument);
  EXPECT_THROW(earth_movers_distance(std::vector<double>{1.5, -0.5}, third, cost6),
               InvalidArgument);
  std::vector<double> nan_cost = cost6;
  nan_cost[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(earth_movers_distance(half, third, nan_cost), InvalidArgument);
  EXPECT_THROW(earth_movers_distance(std::vector<double>{}, third, std::vector<double>{}),
               InvalidArgument);

  const ColorSignature one{{{50, 0, 0}}, {1.f}};
  EXPECT_EQ(earth_movers_distance(one, one), 0.0);
  EXPECT_THROW(earth_movers_distance(ColorSignature{}, one), InvalidArgument);
  EXPECT_THROW(earth_movers_distance(one, ColorSignature{{{1, 2, 3}}, {0.f}}), InvalidArgument);
  EXPECT_THROW(earth_movers_distance(one, ColorSignature{{{1, 2, 3}}, {-1.f}}), InvalidArgument);
  EXPECT_THROW(earth_movers_distance(one, ColorSignature{{{1, 2, 3}, {4, 5, 6}}, {1.f}}),
               InvalidArgument);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(earth_movers_distance(one, ColorSignature{{{1, nan, 3}}, {1.f}}), InvalidArgument);
  EXPECT_THROW(emd_centroid_lower_bound(one, ColorSignature{}), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
