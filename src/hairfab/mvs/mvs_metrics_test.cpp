#include "hairfab/mvs/mvs_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

TEST(MvsMetrics, SummarizeErrorsOfAKnownList) {
  std::vector<double> e = {7, 3, 9, 1, 5, 2, 8, 4, 6};  // 1..9 shuffled
  const ErrorSummary s = summarize_errors(e);
  EXPECT_EQ(s.count, 9u);
  EXPECT_DOUBLE_EQ(s.mean, 5);
  EXPECT_DOUBLE_EQ(s.median, 5);
  EXPECT_DOUBLE_EQ(s.p90, 9);  // element 8 of 9 sorted
  std::vector<double> many(100);
  for (int i = 0; i < 100; ++i) many[i] = 99 - i;  // 0..99 reversed
  const ErrorSummary m = summarize_errors(many);
  EXPECT_DOUBLE_EQ(m.mean, 49.5);
  EXPECT_DOUBLE_EQ(m.median, 50);
  EXPECT_DOUBLE_EQ(m.p90, 90);
  const ErrorSummary none = summarize_errors({});
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.mean, 0);
  EXPECT_EQ(none.median, 0);
  EXPECT_EQ(none.p90, 0);
  const ErrorSummary one = summarize_errors({2.5});
  EXPECT_EQ(one.median, 2.5);
  EXPECT_EQ(one.p90, 2.5);
}

TEST(MvsMetrics, DepthErrorsAndCoverage) {
  Image truth(4, 3, 1, 0.f), estimate(4, 3, 1, 0.f);
  // Truth hair on 6 pixels; the estimate covers 4 of them and 1 background pixel.
  const int hair[6][2] = {{0, 0}, {1, 0}, {2, 1}, {3, 1}, {0, 2}, {3, 2}};
  for (auto [x, y] : hair) truth.at(x, y) = 10 + x;
  estimate.at(0, 0) = 10.5f;   // +0.5
  estimate.at(1, 0) = 10.f;    // -1
  estimate.at(2, 1) = 12.f;    // 0
  estimate.at(3, 2) = 15.f;    // +2
  estimate.at(1, 1) = 20.f;    // no truth there: ignored
  std::vector<double> errors = {99};  // appended to
  const auto [pixels, covered] = depth_errors(estimate, truth, 10.0, errors);
  EXPECT_EQ(pixels, 6u);
  EXPECT_EQ(covered, 4u);
  ASSERT_EQ(errors.size(), 5u);
  EXPECT_EQ(errors[0], 99);
  std::vector<double> got(errors.begin() + 1, errors.end());
  std::sort(got.begin(), got.end());
  EXPECT_NEAR(got[0], 0, 1e-9);
  EXPECT_NEAR(got[1], 5, 1e-6);
  EXPECT_NEAR(got[2], 10, 1e-6);
  EXPECT_NEAR(got[3], 20, 1e-6);
  EXPECT_THROW(depth_errors(Image(3, 3, 1), truth, 1, errors), InvalidArgument);
}

TEST(MvsMetrics, OrientationErrorsWrapAtPi) {
  Image truth(3, 1, 3, 0.f), estimate(3, 1, 3, 0.f);
  const float a_truth[3] = {0.05f, 1.0f, 2.0f}, a_est[3] = {3.10f, 1.2f, 0.5f};
  for (int x = 0; x < 3; ++x) {
    truth.at(x, 0, 0) = a_truth[x], truth.at(x, 0, 1) = 1, truth.at(x, 0, 2) = 1;
    estimate.at(x, 0, 0) = a_est[x], estimate.at(x, 0, 1) = 1, estimate.at(x, 0, 2) = 1;
  }
  truth.at(2, 0, 1) = 0.3f;  // below the truth confidence threshold
  const auto e = orientation_errors_deg(estimate, truth);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0], (M_PI - 3.05) * 180 / M_PI, 1e-3);  // 0.05 and 3.10 are 0.0916 rad apart across pi
  EXPECT_NEAR(e[1], 0.2 * 180 / M_PI, 1e-3);
  EXPECT_THROW(orientation_errors_deg(Image(2, 1, 3), truth), InvalidArgument);
}

Strands straight_strands(int count, float spacing, int points, float length) {
  Strands s;
  s.unit = LengthUnit::kMillimeter;
  for (int k = 0; k < count; ++k) {
    std::vector<Vec3f> pts;
    for (int i = 0; i < points; ++i) pts.emplace_back(k * spacing, length * i / float(points - 1), 0.f);
    s.add_strand(pts);
  }
  return s;
}

TEST(MvsMetrics, StrandDistanceOnAStraightStrand) {
  const StrandDistance d(straight_strands(1, 0, 11, 10));
  Eigen::Vector3f t;
  EXPECT_NEAR(d.distance(Eigen::Vector3f(3, 5.5f, 0), &t), 3, 1e-5);
  EXPECT_NEAR(std::abs(t.y()), 1, 1e-6);
  EXPECT_NEAR(d.distance(Eigen::Vector3f(0, 2.25f, -4), &t), 4, 1e-5);
  EXPECT_NEAR(d.distance(Eigen::Vector3f(0, 7, 0)), 0, 1e-5);
  // Beyond the tip: the distance to the end point.
  EXPECT_NEAR(d.distance(Eigen::Vector3f(0, 13, 4)), 5, 1e-5);
  EXPECT_NEAR(d.distance(Eigen::Vector3f(0, -3, 4)), 5, 1e-5);
  EXPECT_THROW(StrandDistance(Strands{}), InvalidData);
}

struct Truth {
  Strands strands = straight_strands(20, 1.0f, 41, 20);  // 20 strands 1 mm apart, 20 mm long, in z = 0
  std::vector<OrientedSample> surface;
  std::vector<HairPoint> points;
};

// StrandDistance samples the strands densely (2M points): build the truth's once.
const StrandDistance& truth_distance() {
  static const StrandDistance d(straight_strands(20, 1.0f, 41, 20));
  return d;
}

Truth make_truth() {
  Truth t;
  for (int k = 0; k < 20; ++k)
    for (int i = 0; i <= 80; ++i) {
      const Eigen::Vector3f p(float(k), 0.25f * float(i), 0.f);
      t.surface.push_back({p, Eigen::Vector3f::UnitY()});
      HairPoint h;
      h.position = p;
      h.normal = Eigen::Vector3f::UnitZ();
      h.direction = (i % 2 ? 1.f : -1.f) * Eigen::Vector3f::UnitY();  // sign arbitrary
      h.confidence = 1;
      t.points.push_back(h);
    }
  return t;
}

TEST(MvsMetrics, PerfectReconstructionScoresOne) {
  const Truth t = make_truth();
  const StrandDistance& d = truth_distance();
  const PointScores s = score_points(t.points, d, t.surface, 1.0);
  EXPECT_EQ(s.distance_mm.count, t.points.size());
  EXPECT_LT(s.distance_mm.p90, 1e-5);
  EXPECT_LT(s.angle_deg.p90, 1e-2);
  EXPECT_DOUBLE_EQ(s.completeness_2mm, 1);
  EXPECT_DOUBLE_EQ(s.completeness_5mm, 1);
  ASSERT_EQ(s.pr.size(), 3u);
  const double thresholds[3][2] = {{2, 20}, {3, 30}, {4, 40}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(s.pr[k].distance_mm, thresholds[k][0]);
    EXPECT_EQ(s.pr[k].angle_deg, thresholds[k][1]);
    EXPECT_DOUBLE_EQ(s.pr[k].precision, 1);
    EXPECT_DOUBLE_EQ(s.pr[k].recall, 1);
    EXPECT_DOUBLE_EQ(s.pr[k].f1, 1);
  }
}

TEST(MvsMetrics, ShiftedReconstructionFailsBelowAndPassesAboveTheShift) {
  Truth t = make_truth();
  for (auto& p : t.points) p.position.z() += 3;  // 3 mm off the strands' plane
  const StrandDistance& d = truth_distance();
  const PointScores s = score_points(t.points, d, t.surface, 1.0);
  EXPECT_NEAR(s.distance_mm.median, 3, 1e-4);
  EXPECT_NEAR(s.distance_mm.mean, 3, 1e-4);
  EXPECT_DOUBLE_EQ(s.completeness_2mm, 0);
  EXPECT_DOUBLE_EQ(s.completeness_5mm, 1);
  ASSERT_EQ(s.pr.size(), 3u);
  EXPECT_DOUBLE_EQ(s.pr[0].precision, 0);
  EXPECT_DOUBLE_EQ(s.pr[0].recall, 0);
  EXPECT_DOUBLE_EQ(s.pr[0].f1, 0);
  EXPECT_DOUBLE_EQ(s.pr[2].precision, 1);
  EXPECT_DOUBLE_EQ(s.pr[2].recall, 1);
  // The same in centimetres: 0.3 cm.
  Truth cm = make_truth();
  for (auto& p : cm.points) p.position = (p.position + Eigen::Vector3f(0, 0, 3)) / 10;
  Strands strands_cm = cm.strands;
  for (auto& q : strands_cm.points) q /= 10;
  for (auto& q : cm.surface) q.position /= 10;
  const StrandDistance dcm(strands_cm);
  const PointScores c = score_points(cm.points, dcm, cm.surface, 10.0);
  EXPECT_NEAR(c.distance_mm.median, 3, 1e-3);
  EXPECT_DOUBLE_EQ(c.pr[0].precision, 0);
  EXPECT_DOUBLE_EQ(c.pr[2].precision, 1);
}

TEST(MvsMetrics, WrongDirectionsAreNotPrecise) {
  Truth t = make_truth();
  for (auto& p : t.points) p.direction = Eigen::Vector3f(1, 0, 0);  // across the strands
  const StrandDistance& d = truth_distance();
  const PointScores s = score_points(t.points, d, t.surface, 1.0);
  EXPECT_NEAR(s.angle_deg.median, 90, 1e-3);
  EXPECT_DOUBLE_EQ(s.completeness_2mm, 1);  // positions are right
  for (const auto& pr : s.pr) {
    EXPECT_DOUBLE_EQ(pr.precision, 0);
    EXPECT_DOUBLE_EQ(pr.recall, 0);
  }
  // Half of them right, half across: precision 1/2, recall 1 (every truth
  // sample has a right point within 2 mm).
  for (std::size_t i = 0; i < t.points.size(); i += 2) t.points[i].direction = Eigen::Vector3f::UnitY();
  const PointScores h = score_points(t.points, d, t.surface, 1.0);
  EXPECT_NEAR(h.pr[0].precision, double((t.points.size() + 1) / 2) / double(t.points.size()), 1e-12);
  EXPECT_DOUBLE_EQ(h.pr[0].recall, 1);
}

TEST(MvsMetrics, TruthSurfaceLiftsTheTruthDepths) {
  // A camera looking down -z at the strands' plane z = 0 from z = 40.
  const Camera c = Camera::look_at(Eigen::Vector3d(10, 10, 40), Eigen::Vector3d(10, 10, 0), Eigen::Vector3d::UnitY(),
                                   30, 32, 24);
  Image depth(32, 24, 1, 0.f);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x)
      if (x >= 8 && x < 24) depth.at(x, y) = 40.f;
  const StrandDistance& d = truth_distance();
  const auto samples = truth_surface({c}, {depth}, d, 2);
  EXPECT_EQ(samples.size(), std::size_t(8 * 12));
  for (const auto& s : samples) {
    EXPECT_NEAR(s.position.z(), 0, 1e-4);
    EXPECT_NEAR(std::abs(s.tangent.y()), 1, 1e-5);
  }
}

}  // namespace
}  // namespace hairfab
