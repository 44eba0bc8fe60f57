#include "hairfab/strands/subsample.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>

#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// Smallest distance between two kept roots.
float min_root_distance(const Strands& s) {
  float best = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < s.num_strands(); ++i)
    for (std::size_t j = i + 1; j < s.num_strands(); ++j)
      best = std::min(best, (s.strand(i)[0] - s.strand(j)[0]).norm());
  return best;
}

TEST(SubsampleTest, CountAndFractionAreExactAndSorted) {
  const Strands in = testing::make_helix_strands(1000, 8, 1);
  for (SubsampleMethod m : {SubsampleMethod::kSpread, SubsampleMethod::kRandom}) {
    for (std::size_t count : {1u, 10u, 63u, 300u, 999u, 1000u, 5000u}) {
      SubsampleOptions opt;
      opt.method = m;
      opt.count = count;
      const auto idx = subsample_indices(in, opt);
      EXPECT_EQ(idx.size(), std::min<std::size_t>(count, 1000));
      EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
      EXPECT_EQ(std::adjacent_find(idx.begin(), idx.end()), idx.end());
      EXPECT_EQ(idx, subsample_indices(in, opt));  // deterministic
    }
    SubsampleOptions opt;
    opt.method = m;
    opt.fraction = 0.25;
    const Strands out = subsample(in, opt);
    EXPECT_EQ(out.num_strands(), 250u);
    EXPECT_EQ(out.thickness.size(), out.num_points());
    EXPECT_EQ(out.colors.size(), out.num_points());
    out.validate();
  }
}

TEST(SubsampleTest, SeedChangesTheChoice) {
  const Strands in = testing::make_helix_strands(500, 4, 2);
  SubsampleOptions a{.method = SubsampleMethod::kRandom, .count = 50, .seed = 1};
  SubsampleOptions b = a;
  b.seed = 2;
  EXPECT_NE(subsample_indices(in, a), subsample_indices(in, b));
}

TEST(SubsampleTest, SpreadRootsAreFartherApartThanRandomOnes) {
  const Strands in = testing::make_helix_strands(3000, 3, 3);
  for (std::size_t count : {40u, 600u}) {  // farthest-point and sample-elimination paths
    const Strands spread = subsample(in, {.method = SubsampleMethod::kSpread, .count = count});
    double random_mean = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
      random_mean += min_root_distance(
          subsample(in, {.method = SubsampleMethod::kRandom, .count = count, .seed = seed}));
    random_mean /= 5;
    EXPECT_EQ(spread.num_strands(), count);
    EXPECT_GT(min_root_distance(spread), 2.0 * random_mean) << "count " << count;
  }
}

TEST(SubsampleTest, EveryKth) {
  const Strands in = testing::make_helix_strands(10, 3, 4);
  const auto idx = subsample_indices(in, {.method = SubsampleMethod::kEveryKth, .every = 3});
  EXPECT_EQ(idx, (std::vector<std::uint32_t>{0, 3, 6, 9}));
  const Strands out = subsample(in, {.method = SubsampleMethod::kEveryKth, .every = 3});
  ASSERT_EQ(out.num_strands(), 4u);
  EXPECT_EQ(out.strand(1)[0], in.strand(3)[0]);
}

TEST(SubsampleTest, SelectStrandsIncludeAndExclude) {
  Strands in = testing::make_helix_strands(6, 3, 5);
  in.root_uv.assign(6, Vec2f(0, 0));
  for (int i = 0; i < 6; ++i) in.root_uv[i] = Vec2f(float(i), 0);
  const std::vector<std::uint32_t> pick{4, 1, 4};
  const Strands kept = select_strands(in, pick);
  ASSERT_EQ(kept.num_strands(), 2u);
  EXPECT_EQ(kept.root_uv[0].x(), 1.f);
  EXPECT_EQ(kept.root_uv[1].x(), 4.f);
  const Strands dropped = select_strands(in, pick, true);
  EXPECT_EQ(dropped.num_strands(), 4u);
  const std::vector<std::uint32_t> bad{6};
  EXPECT_THROW(select_strands(in, bad), InvalidArgument);
}

TEST(SubsampleTest, BadOptionsThrow) {
  const Strands in = testing::make_helix_strands(5, 3);
  EXPECT_THROW(subsample(in, {.fraction = 0}), InvalidArgument);
  EXPECT_THROW(subsample(in, {.fraction = 1.5}), InvalidArgument);
  EXPECT_THROW(subsample(in, {.fraction = std::nan("")}), InvalidArgument);
  EXPECT_THROW(subsample(in, {.method = SubsampleMethod::kEveryKth, .every = 0}), InvalidArgument);
  EXPECT_EQ(subsample(Strands{}, {.count = 3}).num_strands(), 0u);
}

TEST(SubsampleTest, LargeSpreadIsFast) {
  const Strands in = testing::make_helix_strands(10000, 2, 6);
  const auto t0 = std::chrono::steady_clock::now();
  const auto idx = subsample_indices(in, {.count = 2000});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(idx.size(), 2000u);
  EXPECT_LT(ms,
            60000);  // a guard against pathological slowness, not a benchmark (sanitizer builds)
  std::printf("spread subsample 10k -> 2k: %.1f ms\n", ms);
}

}  // namespace
}  // namespace hairfab
