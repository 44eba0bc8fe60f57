#include "hairfab/strands/smooth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hairfab/strands/strand_stats.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

Strands noisy_helices(std::size_t n, std::uint64_t seed) {
  Strands s = testing::make_helix_strands(n, 60, seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> noise(0.f, 0.004f);
  for (auto& p : s.points) p += Vec3f(noise(rng), noise(rng), noise(rng));
  return s;
}

double mean_curvature(const Strands& s) {
  double sum = 0;
  for (std::size_t i = 0; i < s.num_strands(); ++i)
    sum += measure_strand(s.strand(i)).mean_curvature;
  return sum / double(s.num_strands());
}

TEST(SmoothTest, LaplacianReducesCurvatureAndKeepsRoots) {
  const Strands in = noisy_helices(50, 3);
  const Strands out = smooth_strands(in, {});
  ASSERT_EQ(out.offsets, in.offsets);
  EXPECT_EQ(out.thickness, in.thickness);
  EXPECT_EQ(out.colors, in.colors);
  EXPECT_LT(mean_curvature(out), 0.7 * mean_curvature(in));
  for (std::size_t s = 0; s < in.num_strands(); ++s) {
    EXPECT_EQ(out.strand(s)[0], in.strand(s)[0]);
    EXPECT_NE(out.strand(s).back(), in.strand(s).back());  // the tip is free by default
  }
}

TEST(SmoothTest, GaussianReducesCurvatureAndKeepsRoots) {
  const Strands in = noisy_helices(50, 4);
  SmoothOptions opt;
  opt.method = SmoothMethod::kGaussian;
  opt.iterations = 2;
  const Strands out = smooth_strands(in, opt);
  EXPECT_LT(mean_curvature(out), 0.7 * mean_curvature(in));
  for (std::size_t s = 0; s < in.num_strands(); ++s) EXPECT_EQ(out.strand(s)[0], in.strand(s)[0]);
}

TEST(SmoothTest, FixedTipStaysAndStraightLinesStayStraight) {
  Strands line;
  std::vector<Vec3f> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.1f * i, 0.05f * i, 0);
  line.add_strand(pts);
  for (SmoothMethod m : {SmoothMethod::kLaplacian, SmoothMethod::kGaussian}) {
    SmoothOptions opt;
    opt.method = m;
    opt.fix_tip = true;
    opt.iterations = 5;
    const Strands out = smooth_strands(line, opt);
    EXPECT_TRUE(testing::strands_match(out, line, 1e-5f));
    EXPECT_EQ(out.points.back(), line.points.back());
  }
  const Strands in = noisy_helices(10, 5);
  SmoothOptions opt;
  opt.fix_tip = true;
  const Strands out = smooth_strands(in, opt);
  for (std::size_t s = 0; s < in.num_strands(); ++s)
    EXPECT_EQ(out.strand(s).back(), in.strand(s).back());
}

TEST(SmoothTest, WideGaussianStaysBoundedAndFinite) {
  // sigma far beyond the strand: the window is cut, results stay finite.
  const Strands in = testing::make_helix_strands(4, 600, 9);
  SmoothOptions opt;
  opt.method = SmoothMethod::kGaussian;
  opt.sigma = 1e6;
  opt.iterations = 2;
  const Strands out = smooth_strands(in, opt);
  for (const Vec3f& p : out.points) EXPECT_TRUE(p.allFinite());
  for (std::size_t s = 0; s < in.num_strands(); ++s) EXPECT_EQ(out.strand(s)[0], in.strand(s)[0]);
}

TEST(SmoothTest, PreserveSegmentLengths) {
  const Strands in = noisy_helices(20, 6);
  SmoothOptions opt;
  opt.iterations = 30;
  opt.preserve_segment_lengths = true;
  const Strands out = smooth_strands(in, opt);
  for (std::size_t s = 0; s < in.num_strands(); ++s) {
    const auto a = in.strand(s), b = out.strand(s);
    for (std::size_t i = 1; i < a.size(); ++i)
      EXPECT_NEAR((b[i] - b[i - 1]).norm(), (a[i] - a[i - 1]).norm(), 1e-5);
  }
  EXPECT_LT(mean_curvature(out), mean_curvature(in));
}

TEST(SmoothTest, ZeroIterationsAndShortStrandsAreUnchanged) {
  const Strands in = noisy_helices(5, 7);
  EXPECT_EQ(smooth_strands(in, {.iterations = 0}), in);
  Strands two;
  two.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 1, 1)});
  EXPECT_EQ(smooth_strands(two, {}), two);
}

TEST(SmoothTest, BadOptionsThrow) {
  const Strands in = noisy_helices(2, 8);
  EXPECT_THROW(smooth_strands(in, {.iterations = -1}), InvalidArgument);
  EXPECT_THROW(smooth_strands(in, {.iterations = 10001}), InvalidArgument);
  EXPECT_THROW(smooth_strands(in, {.strength = 0}), InvalidArgument);
  EXPECT_THROW(smooth_strands(in, {.strength = 1.5}), InvalidArgument);
  EXPECT_THROW(smooth_strands(in, {.method = SmoothMethod::kGaussian, .sigma = -1}),
               InvalidArgument);
  EXPECT_THROW(smooth_strands(in, {.fix_tip = true, .preserve_segment_lengths = true}),
               InvalidArgument);
}

}  // namespace
}  // namespace hairfab
