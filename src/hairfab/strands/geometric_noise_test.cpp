#include "hairfab/strands/geometric_noise.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

constexpr double kTol = 3e-6;  // float rounding of outputs near |p| ~ 3

// Normalised curvilinear abscissa of every point of strand s, from scratch.
std::vector<double> abscissa(const Strands& s, std::size_t k) {
  const auto pts = s.strand(k);
  std::vector<double> arc(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i)
    arc[i] = arc[i - 1] + (pts[i].cast<double>() - pts[i - 1].cast<double>()).norm();
  const double length = arc.empty() ? 0.0 : arc.back();
  for (double& a : arc) a = length > 0 ? a / length : 0.0;
  return arc;
}

// Eq. 1's bracket, written out independently of the implementation.
double bracket(double alpha, double p, bool keep_roots) {
  double f = alpha * std::sin(2.0 * M_PI * alpha * p) + 0.5 * std::exp(3.0 * alpha - 1.0);
  if (keep_roots) f -= 0.5 * std::exp(-1.0);
  return f;
}

Vec3d displacement(const Strands& in, const Strands& out, std::size_t point) {
  return out.points[point].cast<double>() - in.points[point].cast<double>();
}

Strands fixture(std::size_t n = 200) {
  return testing::make_helix_strands(n, 40, 7, true);
}

TEST(GeometricNoiseTest, ZeroAmplitudeIsIdentity) {
  const Strands in = fixture();
  for (bool keep : {true, false}) {
    GeometricNoiseOptions o;
    o.amplitude = 0;
    o.scale = 0.1;
    o.keep_roots = keep;
    EXPECT_TRUE(add_geometric_noise(in, o) == in);
  }
}

TEST(GeometricNoiseTest, DisplacementMatchesEquationOne) {
  const Strands in = fixture();
  for (bool keep : {true, false}) {
    GeometricNoiseOptions o;
    o.amplitude = 0.8f;
    o.scale = 0.05;
    o.seed = 11;
    o.keep_roots = keep;
    const Strands out = add_geometric_noise(in, o);
    ASSERT_EQ(out.offsets, in.offsets);
    const double gain = 0.8 * 0.05;
    for (std::size_t s = 0; s < in.num_strands(); ++s) {
      const GeometricNoiseDraw d = draw_geometric_noise(o.seed, s, o.max_frequency);
      ASSERT_NEAR(d.direction.norm(), 1.0, 1e-12);
      ASSERT_GE(d.frequency, 0.0);
      ASSERT_LT(d.frequency, 8.0);
      const std::vector<double> alpha = abscissa(in, s);
      EXPECT_EQ(alpha.front(), 0.0);
      EXPECT_NEAR(alpha.back(), 1.0, 1e-12);
      for (std::size_t i = 0; i < alpha.size(); ++i) {
        const std::size_t p = in.begin(s) + i;
        const Vec3d dv = displacement(in, out, p);
        const double f = bracket(alpha[i], d.frequency, keep);
        ASSERT_NEAR(dv.norm(), gain * std::abs(f), kTol) << "strand " << s << " point " << i;
        ASSERT_LT((dv - gain * f * d.direction).norm(), kTol) << "strand " << s << " point " << i;
      }
    }
  }
}

TEST(GeometricNoiseTest, ZeroFrequencyLeavesTheExponentialTerm) {
  const Strands in = fixture(50);
  GeometricNoiseOptions o;
  o.scale = 0.02;
  o.max_frequency = 0;  // p = 0: alpha sin(0) vanishes
  const Strands out = add_geometric_noise(in, o);
  for (std::size_t s = 0; s < in.num_strands(); ++s) {
    const std::vector<double> alpha = abscissa(in, s);
    for (std::size_t i = 0; i < alpha.size(); ++i) {
      const double expected = 0.65 * 0.02 * 0.5 * (std::exp(3.0 * alpha[i] - 1.0) - std::exp(-1.0));
      EXPECT_NEAR(displacement(in, out, in.begin(s) + i).norm(), expected, kTol);
    }
  }
}

TEST(GeometricNoiseTest, EveryDisplacementOfAStrandIsParallelToOneUnitVector) {
  const Strands in = fixture();
  GeometricNoiseOptions o;
  o.scale = 0.05;
  o.seed = 5;
  o.keep_roots = false;
  const Strands out = add_geometric_noise(in, o);
  std::vector<Vec3d> directions;
  for (std::size_t s = 0; s < in.num_strands(); ++s) {
    // The largest displacement fixes the strand's direction (sign included).
    Vec3d big = Vec3d::Zero();
    for (std::size_t p = in.begin(s); p < in.end(s); ++p) {
      const Vec3d dv = displacement(in, out, p);
      if (dv.norm() > big.norm()) big = dv;
    }
    ASSERT_GT(big.norm(), 0.0);
    const Vec3d u = big.normalized();
    for (std::size_t p = in.begin(s); p < in.end(s); ++p)
      ASSERT_LT(displacement(in, out, p).cross(u).norm(), kTol) << "strand " << s;
    directions.push_back(u);
  }
  // Directions differ between strands (one V per strand, not one per hairstyle).
  std::size_t distinct = 0;
  for (std::size_t s = 1; s < directions.size(); ++s)
    distinct += directions[s].dot(directions[0]) < 0.99;
  EXPECT_GT(distinct, directions.size() * 9 / 10);
}

TEST(GeometricNoiseTest, DrawsAreUniform) {
  const std::size_t n = 20000;
  double mean_p = 0, min_p = 1e9, max_p = -1, mean_z2 = 0;
  Vec3d mean_v = Vec3d::Zero();
  for (std::size_t s = 0; s < n; ++s) {
    const GeometricNoiseDraw d = draw_geometric_noise(3, s, 8.f);
    mean_p += d.frequency / n;
    min_p = std::min(min_p, d.frequency);
    max_p = std::max(max_p, d.frequency);
    mean_v += d.direction / double(n);
    mean_z2 += d.direction.z() * d.direction.z() / n;
  }
  EXPECT_NEAR(mean_p, 4.0, 0.1);  // U[0, 8]: mean 4, sd of the mean 0.016
  EXPECT_GE(min_p, 0.0);
  EXPECT_LT(max_p, 8.0);
  EXPECT_GT(max_p, 7.9);
  EXPECT_LT(mean_v.norm(), 0.03);       // uniform on the sphere: mean 0
  EXPECT_NEAR(mean_z2, 1.0 / 3, 0.01);  // and E[z^2] = 1/3
}

TEST(GeometricNoiseTest, DisplacementIsLinearInAmplitudeAndScale) {
  const Strands in = fixture();
  GeometricNoiseOptions o;
  o.amplitude = 0.4f;
  o.scale = 0.02;
  const Strands base = add_geometric_noise(in, o);
  GeometricNoiseOptions twice_ng = o;
  twice_ng.amplitude = 0.8f;
  GeometricNoiseOptions thrice_a = o;
  thrice_a.scale = 0.06;
  const Strands a = add_geometric_noise(in, twice_ng);
  const Strands b = add_geometric_noise(in, thrice_a);
  for (std::size_t p = 0; p < in.num_points(); ++p) {
    const Vec3d d = displacement(in, base, p);
    ASSERT_LT((displacement(in, a, p) - 2.0 * d).norm(), 2 * kTol);
    ASSERT_LT((displacement(in, b, p) - 3.0 * d).norm(), 2 * kTol);
  }
}

TEST(GeometricNoiseTest, AutoScaleIsOnePercentOfTheBoundingBoxDiagonal) {
  const Strands in = fixture();
  Vec3d lo = Vec3d::Constant(1e30), hi = Vec3d::Constant(-1e30);
  for (const Vec3f& p : in.points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const double a = 0.01 * (hi - lo).norm();
  EXPECT_NEAR(geometric_noise_auto_scale(in), a, 1e-12);
  EXPECT_EQ(geometric_noise_auto_scale(Strands{}), 0.0);
  GeometricNoiseOptions automatic;  // scale = 0
  GeometricNoiseOptions explicit_a;
  explicit_a.scale = a;
  const Strands x = add_geometric_noise(in, automatic), y = add_geometric_noise(in, explicit_a);
  for (std::size_t p = 0; p < in.num_points(); ++p)
    ASSERT_LT((x.points[p] - y.points[p]).norm(), 1e-6f);
  // Small-scale: no tip moves by more than N_g A (1 + e^2 / 2).
  for (std::size_t p = 0; p < in.num_points(); ++p)
    ASSERT_LE(displacement(in, x, p).norm(), 0.65 * a * (1 + 0.5 * std::exp(2.0)) + kTol);
}

TEST(GeometricNoiseTest, RootsStayWithKeepRootsAndMoveByTheRootTermOtherwise) {
  const Strands in = fixture();
  GeometricNoiseOptions o;
  o.scale = 0.05;
  const Strands kept = add_geometric_noise(in, o);
  o.keep_roots = false;
  const Strands literal = add_geometric_noise(in, o);
  for (std::size_t s = 0; s < in.num_strands(); ++s) {
    const std::size_t r = in.begin(s);
    EXPECT_EQ(kept.points[r], in.points[r]) << "strand " << s;  // bit-exact
    EXPECT_NEAR(displacement(in, literal, r).norm(), 0.65 * 0.05 * 0.5 * std::exp(-1.0), kTol);
  }
  // Everything else moves.
  std::size_t moved = 0;
  for (std::size_t s = 0; s < in.num_strands(); ++s)
    for (std::size_t p = in.begin(s) + 1; p < in.end(s); ++p)
      moved += kept.points[p] != in.points[p];
  EXPECT_EQ(moved, in.num_points() - in.num_strands());
}

TEST(GeometricNoiseTest, DeterministicForASeedAndIndependentOfThreads) {
  const Strands in = testing::make_helix_strands(3000, 24, 2);
  GeometricNoiseOptions o;
  o.seed = 42;
  const Strands a = add_geometric_noise(in, o);
  EXPECT_TRUE(a == add_geometric_noise(in, o));
  Strands single;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    single = add_geometric_noise(in, o);
  }
  EXPECT_TRUE(a == single);
  o.seed = 43;
  const Strands b = add_geometric_noise(in, o);
  std::size_t differ = 0;
  for (std::size_t p = 0; p < a.num_points(); ++p) differ += a.points[p] != b.points[p];
  EXPECT_GT(differ, (a.num_points() - a.num_strands()) * 9 / 10);
}

TEST(GeometricNoiseTest, KeepsOffsetsAndAttributes) {
  Strands in = fixture(30);
  in.transparency.assign(in.num_points(), 0.25f);
  for (std::size_t s = 0; s < in.num_strands(); ++s) in.root_uv.emplace_back(0.1f * s, 0.5f);
  const Strands out = add_geometric_noise(in, {});
  EXPECT_EQ(out.offsets, in.offsets);
  EXPECT_EQ(out.thickness, in.thickness);
  EXPECT_EQ(out.transparency, in.transparency);
  EXPECT_EQ(out.colors, in.colors);
  EXPECT_EQ(out.root_uv, in.root_uv);
  EXPECT_EQ(out.unit, in.unit);
  EXPECT_FALSE(out.points == in.points);
}

TEST(GeometricNoiseTest, DegenerateStrandsGiveNoNaN) {
  Strands in;
  const std::vector<Vec3f> one{Vec3f(1, 2, 3)};
  const std::vector<Vec3f> zero_length(4, Vec3f(-1, 0.5f, 2));
  const std::vector<Vec3f> normal{Vec3f(0, 0, 0), Vec3f(0, -1, 0), Vec3f(0, -2, 0)};
  in.add_strand(one);
  in.add_strand(zero_length);
  in.add_strand({});  // empty strands are allowed and stay empty
  in.add_strand(normal);
  for (bool keep : {true, false}) {
    GeometricNoiseOptions o;
    o.amplitude = 1;
    o.scale = 0.1;
    o.keep_roots = keep;
    const Strands out = add_geometric_noise(in, o);
    ASSERT_EQ(out.offsets, in.offsets);
    for (const Vec3f& p : out.points) ASSERT_TRUE(p.allFinite());
    const double root_term = keep ? 0.0 : 0.1 * 0.5 * std::exp(-1.0);
    // One-point strand: the point is the root (alpha = 0).
    EXPECT_NEAR(displacement(in, out, 0).norm(), root_term, kTol);
    // Zero-length strand: alpha = 0 everywhere, so it moves rigidly and stays degenerate.
    for (std::size_t p = in.begin(1); p < in.end(1); ++p) {
      EXPECT_NEAR(displacement(in, out, p).norm(), root_term, kTol);
      EXPECT_EQ(out.points[p], out.points[in.begin(1)]);
    }
    if (keep) {
      EXPECT_EQ(out.strand(0)[0], in.strand(0)[0]);
      for (std::size_t p = in.begin(1); p < in.end(1); ++p) EXPECT_EQ(out.points[p], in.points[p]);
    }
  }
}

TEST(GeometricNoiseTest, BadOptionsAndStrandsThrow) {
  const Strands in = fixture(5);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto expect_bad = [&](const GeometricNoiseOptions& o, const std::string& name) {
    try {
      add_geometric_noise(in, o);
      ADD_FAILURE() << "expected InvalidArgument for " << name;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "noise." + name) << e.what();
    }
  };
  for (float v : {-0.1f, nan, inf}) {
    GeometricNoiseOptions o;
    o.amplitude = v;
    expect_bad(o, "amplitude");
    o = {};
    o.scale = v;
    expect_bad(o, "scale");
    o = {};
    o.max_frequency = v;
    expect_bad(o, "max_frequency");
  }
  GeometricNoiseOptions huge;
  huge.scale = 1e300;
  expect_bad(huge, "scale");
  EXPECT_NO_THROW(GeometricNoiseOptions{}.validate());

  Strands bad = in;
  bad.points[3].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(add_geometric_noise(bad, {}), InvalidData);
  bad = in;
  bad.offsets.back() += 1;
  EXPECT_THROW(add_geometric_noise(bad, {}), InvalidData);
  bad = in;
  bad.thickness.pop_back();
  EXPECT_THROW(add_geometric_noise(bad, {}), InvalidData);
}

}  // namespace
}  // namespace hairfab
