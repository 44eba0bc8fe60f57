#include "hairfab/mvs/cost_aggregation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

CostVolume random_volume(int w, int h, int labels, unsigned seed, const std::vector<std::uint8_t>& active = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 2.f);
  CostVolume v;
  v.width = w, v.height = h;
  v.active = active.empty() ? std::vector<std::uint8_t>(std::size_t(w) * h, 1) : active;
  v.cost.assign(labels, std::vector<float>(std::size_t(w) * h, 0.f));
  for (auto& slice : v.cost)
    for (std::size_t i = 0; i < slice.size(); ++i) slice[i] = v.active[i] ? u(rng) : 0.f;
  return v;
}

Image constant_guide(int w, int h, float re, float im) {
  Image g(w, h, 3, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.at(x, y, 0) = re, g.at(x, y, 1) = im, g.at(x, y, 2) = 1;
  return g;
}

// With a constant guide the guided filter's a_k = 0 and b_k = the window
// mean, so the output is the mean over the windows covering a pixel of
// their means: a box filter applied twice. Away from the border (2 radii)
// no border rule enters.
TEST(CostAggregation, ConstantGuideIsATwiceAppliedBoxFilter) {
  const int w = 40, h = 30, r = 3;
  CostVolume v = random_volume(w, h, 2, 5);
  const CostVolume before = v;
  AggregationOptions o;
  o.radius = r;
  aggregate_costs(v, constant_guide(w, h, 0.6f, -0.3f), o);
  auto box = [&](const std::vector<float>& s, int x, int y) {
    double sum = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) sum += s[std::size_t(y + dy) * w + x + dx];
    return sum / ((2 * r + 1) * (2 * r + 1));
  };
  double worst = 0;
  for (int l = 0; l < 2; ++l) {
    std::vector<float> once(std::size_t(w) * h, 0.f);
    for (int y = r; y < h - r; ++y)
      for (int x = r; x < w - r; ++x) once[std::size_t(y) * w + x] = float(box(before.cost[l], x, y));
    for (int y = 2 * r; y < h - 2 * r; ++y)
      for (int x = 2 * r; x < w - 2 * r; ++x)
        worst = std::max(worst, std::abs(box(once, x, y) - v.cost[l][std::size_t(y) * w + x]));
  }
  EXPECT_LT(worst, 1e-4);
  // And it did smooth: the output is not the input.
  double change = 0;
  for (std::size_t i = 0; i < v.cost[0].size(); ++i) change += std::abs(v.cost[0][i] - before.cost[0][i]);
  EXPECT_GT(change / double(v.cost[0].size()), 0.1);
}

// Two wisps of perpendicular orientation (O = 1 and O = -1) side by side,
// each with its own cost: the guide keeps the costs apart, where a box
// filter mixes them at the edge.
TEST(CostAggregation, StepGuideKeepsTwoRegionsApart) {
  const int w = 40, h = 20, edge = 20;
  CostVolume v;
  v.width = w, v.height = h;
  v.active.assign(std::size_t(w) * h, 1);
  v.cost.assign(1, std::vector<float>(std::size_t(w) * h, 0.f));
  Image guide(w, h, 3, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      v.cost[0][std::size_t(y) * w + x] = x < edge ? 0.f : 1.f;
      guide.at(x, y, 0) = x < edge ? 1.f : -1.f;
      guide.at(x, y, 2) = 1;
    }
  CostVolume boxed = v;
  aggregate_costs(v, guide, {});
  aggregate_costs(boxed, constant_guide(w, h, 1, 0), {});
  double leak = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float c = v.cost[0][std::size_t(y) * w + x];
      leak = std::max(leak, double(x < edge ? c : 1 - c));
    }
  EXPECT_LT(leak, 0.02);
  // The box filter (constant guide) lets about half across at the edge.
  EXPECT_GT(boxed.cost[0][std::size_t(10) * w + edge - 1], 0.3);
}

// Inactive pixels enter as 0 for every label: they add the same to each
// label's aggregated cost, so the per-pixel argmin over labels does not
// depend on what label-independent value they hold; their own output is 0.
TEST(CostAggregation, InactivePixelsDoNotMoveTheArgmin) {
  const int w = 36, h = 28, labels = 5;
  std::vector<std::uint8_t> active(std::size_t(w) * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) active[std::size_t(y) * w + x] = (x - 18) * (x - 18) + (y - 14) * (y - 14) < 120;
  CostVolume a = random_volume(w, h, labels, 9, active);
  // A guide that varies (so the filter is not a box): an orientation swirl.
  Image guide(w, h, 3, 0.f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double t = std::atan2(y - 14.0, x - 18.0);
      guide.at(x, y, 0) = float(std::cos(2 * t)), guide.at(x, y, 1) = float(std::sin(2 * t)), guide.at(x, y, 2) = 1;
    }
  CostVolume b = a;
  for (auto& slice : b.cost)
    for (std::size_t i = 0; i < slice.size(); ++i)
      if (!active[i]) slice[i] = 7.f;  // the same for every label
  aggregate_costs(a, guide, {});
  aggregate_costs(b, guide, {});
  std::size_t checked = 0;
  for (std::size_t i = 0; i < active.size(); ++i) {
    if (!active[i]) {
      for (int l = 0; l < labels; ++l) {
        EXPECT_EQ(a.cost[l][i], 0.f);
        EXPECT_EQ(b.cost[l][i], 0.f);
      }
      continue;
    }
    int best_a = 0, best_b = 0;
    for (int l = 1; l < labels; ++l) {
      if (a.cost[l][i] < a.cost[best_a][i]) best_a = l;
      if (b.cost[l][i] < b.cost[best_b][i]) best_b = l;
      // Differences between labels are the same.
      EXPECT_NEAR(a.cost[l][i] - a.cost[0][i], b.cost[l][i] - b.cost[0][i], 1e-3);
    }
    EXPECT_EQ(best_a, best_b);
    ++checked;
  }
  EXPECT_GT(checked, 300u);
}

TEST(CostAggregation, DisabledOrBadInputs) {
  CostVolume v = random_volume(12, 10, 2, 3);
  const CostVolume before = v;
  AggregationOptions off;
  off.enabled = false;
  aggregate_costs(v, Image(), off);
  EXPECT_EQ(v.cost, before.cost);
  EXPECT_THROW(aggregate_costs(v, Image(11, 10, 3), {}), InvalidArgument);
  EXPECT_THROW(aggregate_costs(v, Image(12, 10, 1), {}), InvalidArgument);
  AggregationOptions bad;
  bad.radius = 0;
  EXPECT_THROW(aggregate_costs(v, constant_guide(12, 10, 1, 0), bad), InvalidArgument);
  bad = {};
  bad.epsilon = 0;
  EXPECT_THROW(aggregate_costs(v, constant_guide(12, 10, 1, 0), bad), InvalidArgument);
}

TEST(CostAggregation, AccumulateUpsampledSizesAndSums) {
  const int w = 6, h = 4, W = 12, H = 8;
  CostVolume coarse;
  coarse.width = w, coarse.height = h;
  coarse.active.assign(std::size_t(w) * h, 1);
  coarse.cost = {std::vector<float>(std::size_t(w) * h, 0.5f), std::vector<float>(std::size_t(w) * h, 0.f)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) coarse.cost[1][std::size_t(y) * w + x] = float(x);  // a ramp
  std::vector<std::uint8_t> active(std::size_t(W) * H, 1);
  active[5] = 0;
  CostVolume total;
  accumulate_upsampled(coarse, W, H, active, total);
  EXPECT_EQ(total.width, W);
  EXPECT_EQ(total.height, H);
  ASSERT_EQ(total.labels(), 2);
  EXPECT_EQ(total.active, active);
  for (const auto& slice : total.cost) ASSERT_EQ(slice.size(), std::size_t(W) * H);
  for (std::size_t i = 0; i < active.size(); ++i) EXPECT_FLOAT_EQ(total.cost[0][i], active[i] ? 0.5f : 0.f);
  EXPECT_EQ(total.cost[1][5], 0.f);
  // The ramp upsampled bilinearly (pixel centres aligned): fine pixel X at
  // coarse x = (X + 0.5) / 2 - 0.5, clamped at the ends.
  for (int X = 0; X < W; ++X) {
    const float expected = std::clamp((X + 0.5f) / 2 - 0.5f, 0.f, float(w - 1));
    EXPECT_NEAR(total.cost[1][std::size_t(3) * W + X], expected, 1e-5) << X;
  }
  // A level of the full size adds as is.
  CostVolume fine;
  fine.width = W, fine.height = H;
  fine.active = active;
  fine.cost = {std::vector<float>(std::size_t(W) * H, 1.f), std::vector<float>(std::size_t(W) * H, 2.f)};
  accumulate_upsampled(fine, W, H, active, total);
  EXPECT_FLOAT_EQ(total.cost[0][0], 1.5f);
  EXPECT_FLOAT_EQ(total.cost[0][5], 0.f);
  EXPECT_NEAR(total.cost[1][std::size_t(3) * W + 6], 2 + 2.75f, 1e-5);
  // Levels that disagree with the total.
  CostVolume three = coarse;
  three.cost.push_back(three.cost[0]);
  EXPECT_THROW(accumulate_upsampled(three, W, H, active, total), InvalidArgument);
  EXPECT_THROW(accumulate_upsampled(coarse, W + 1, H, active, total), InvalidArgument);
  // An active mask of the wrong size.
  CostVolume fresh;
  EXPECT_THROW(accumulate_upsampled(coarse, W, H, std::vector<std::uint8_t>(10, 1), fresh), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
