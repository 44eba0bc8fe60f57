#include "hairfab/mvs/alpha_expansion.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

struct Problem {
  int w = 0, h = 0, L = 0;
  std::vector<float> data, right, down;
  std::vector<std::uint8_t> active;
  double lambda = 1, truncation = 2;

  LabelGrid solve(const AlphaExpansionOptions& o = {}, const std::vector<int>* init = nullptr) const {
    return alpha_expansion(w, h, L, data, active, right, down, lambda, truncation, o, init);
  }
  double energy(const std::vector<int>& labels) const {
    return mrf_energy(w, h, L, data, active, right, down, lambda, truncation, labels);
  }
};

Problem random_problem(int w, int h, int L, std::uint64_t seed, double lambda, double truncation) {
  Rng rng(seed);
  Problem p;
  p.w = w;
  p.h = h;
  p.L = L;
  p.lambda = lambda;
  p.truncation = truncation;
  for (int i = 0; i < w * h * L; ++i) p.data.push_back(static_cast<float>(rng.uniform()));
  for (int i = 0; i < w * h; ++i) {
    p.right.push_back(static_cast<float>(rng.uniform(0.2, 1.0)));
    p.down.push_back(static_cast<float>(rng.uniform(0.2, 1.0)));
  }
  return p;
}

// The global optimum by enumerating all L^(w h) labellings.
double brute_force_optimum(const Problem& p) {
  const int n = p.w * p.h;
  std::vector<int> labels(n, 0);
  double best = std::numeric_limits<double>::infinity();
  while (true) {
    best = std::min(best, p.energy(labels));
    int i = 0;
    while (i < n && ++labels[i] == p.L) labels[i++] = 0;
    if (i == n) break;
  }
  return best;
}

TEST(AlphaExpansion, WithinFactorTwoOfBruteForceAndUsuallyOptimal) {
  struct Size {
    int w, h, L;
  };
  int runs = 0, optimal = 0;
  for (Size s : {Size{3, 3, 3}, Size{2, 4, 4}})
    for (double truncation : {2.0, std::numeric_limits<double>::infinity()})
      for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        // lambda large enough that the smoothness term matters.
        const Problem p = random_problem(s.w, s.h, s.L, seed * 31 + s.L, 0.6, truncation);
        const LabelGrid g = p.solve({.max_cycles = 20});
        const double opt = brute_force_optimum(p);
        EXPECT_NEAR(g.energy, p.energy(g.labels), 1e-9);
        EXPECT_LE(g.energy, 2 * opt + 1e-9) << "seed " << seed;
        EXPECT_GE(g.energy, opt - 1e-9);
        ++runs;
        if (g.energy <= opt + 1e-9) ++optimal;
      }
  std::printf("alpha-expansion reached the brute-force optimum in %d of %d problems\n", optimal, runs);
  EXPECT_GE(optimal, 0.8 * runs) << optimal << " of " << runs << " optimal";
}

TEST(AlphaExpansion, LambdaZeroGivesTheDataArgmin) {
  Problem p = random_problem(7, 5, 6, 3, 0.0, 2.0);
  const LabelGrid g = p.solve();
  for (int i = 0; i < p.w * p.h; ++i) {
    const float* c = &p.data[i * p.L];
    EXPECT_EQ(g.labels[i], std::min_element(c, c + p.L) - c);
  }
}

TEST(AlphaExpansion, DenoisesATwoRegionLabelImage) {
  // Truth: label 1 left of x = 10, label 3 right of it. Isolated pixels
  // (on a sparse lattice, away from the border) are flipped to a random
  // wrong label; data: 0 for the observed label, 1 otherwise (Potts with
  // truncation 1). Keeping a flip costs 4 lambda, fixing it 1: the truth is
  // the optimum, and expansion recovers it.
  Problem p;
  p.w = 20;
  p.h = 16;
  p.L = 4;
  p.lambda = 1;
  p.truncation = 1;
  p.right.assign(p.w * p.h, 1.f);
  p.down.assign(p.w * p.h, 1.f);
  std::vector<int> truth(p.w * p.h), observed(p.w * p.h);
  Rng rng(7);
  int flips = 0;
  for (int y = 0; y < p.h; ++y)
    for (int x = 0; x < p.w; ++x) {
      const int i = y * p.w + x;
      truth[i] = observed[i] = x < 10 ? 1 : 3;
      if (x % 3 == 1 && y % 3 == 1 && x != 9 && x != 10 && rng.uniform() < 0.7) {
        observed[i] = (truth[i] + 1 + static_cast<int>(rng.index(3))) % 4;
        ++flips;
      }
    }
  ASSERT_GT(flips, 10);
  for (int i = 0; i < p.w * p.h; ++i)
    for (int l = 0; l < p.L; ++l) p.data.push_back(l == observed[i] ? 0.f : 1.f);
  const LabelGrid g = p.solve();
  EXPECT_EQ(g.labels, truth);
  EXPECT_DOUBLE_EQ(g.energy, flips + p.h);
}

TEST(AlphaExpansion, EnergyNeverIncreasesAcrossCycles) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const Problem p = random_problem(24, 18, 12, seed, 0.3, 4.0);
    // From a random start, so that there is a lot to improve.
    Rng rng(seed + 100);
    std::vector<int> init(p.w * p.h);
    for (int& l : init) l = static_cast<int>(rng.index(p.L));
    const double e0 = p.energy(init);
    const LabelGrid g = p.solve({.max_cycles = 10}, &init);
    ASSERT_GE(g.cycle_energies.size(), 2u);
    EXPECT_DOUBLE_EQ(g.cycle_energies.front(), e0);
    for (std::size_t i = 1; i < g.cycle_energies.size(); ++i)
      EXPECT_LE(g.cycle_energies[i], g.cycle_energies[i - 1] + 1e-9);
    EXPECT_LT(g.energy, 0.8 * e0);
    EXPECT_NEAR(g.energy, p.energy(g.labels), 1e-9);
    EXPECT_EQ(g.cycles + 1, static_cast<int>(g.cycle_energies.size()));
    // Converged: a further run from the result changes nothing.
    const LabelGrid again = p.solve({}, &g.labels);
    EXPECT_EQ(again.labels, g.labels);
    EXPECT_EQ(again.cycles, 1);
  }
}

TEST(AlphaExpansion, InactivePixelsStayUnlabelledAndCutTheirEdges) {
  Problem p = random_problem(10, 8, 5, 5, 0.5, 2.0);
  p.active.assign(p.w * p.h, 1);
  for (int y = 0; y < p.h; ++y) p.active[y * p.w + 4] = 0;  // a column splits the grid in two
  const LabelGrid g = p.solve();
  for (int i = 0; i < p.w * p.h; ++i) {
    if (p.active[i])
      EXPECT_GE(g.labels[i], 0);
    else
      EXPECT_EQ(g.labels[i], -1);
  }
  // The costs under the inactive column do not matter.
  Problem q = p;
  for (int y = 0; y < p.h; ++y)
    for (int l = 0; l < p.L; ++l) q.data[(y * p.w + 4) * p.L + l] = 1000.f * l;
  EXPECT_EQ(q.solve().labels, g.labels);
}

TEST(AlphaExpansion, RefusesBadInput) {
  const Problem p = random_problem(4, 3, 3, 1, 0.5, 2.0);
  auto run = [](Problem q) { q.solve(); };
  EXPECT_NO_THROW(run(p));
  Problem q = p;
  q.data.pop_back();
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.data[5] = std::nanf("");
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.data[5] = -1;
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.right[2] = -0.5f;
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.down.resize(5);
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.active.assign(3, 1);
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.L = 1;
  q.data.resize(12);
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.lambda = std::nan("");
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.truncation = 0;
  EXPECT_THROW(run(q), InvalidArgument);
  q = p;
  q.w = 0;
  EXPECT_THROW(run(q), InvalidArgument);
  EXPECT_THROW(p.solve({.max_cycles = 0}), InvalidArgument);
  std::vector<int> init(12, 0);
  init[3] = 3;
  EXPECT_THROW(p.solve({}, &init), InvalidArgument);
  init.resize(11);
  EXPECT_THROW(p.solve({}, &init), InvalidArgument);
}

// Depth-like costs: a smooth slanted label field, costs growing with the
// label distance (capped) plus noise. Not run by default (seconds).
TEST(AlphaExpansion, DISABLED_Timing) {
  for (int L : {64, 128}) {
    const int w = 320, h = 240;
    Problem p;
    p.w = w;
    p.h = h;
    p.L = L;
    p.lambda = 0.2;
    p.truncation = 4;
    Rng rng(1);
    p.data.resize(static_cast<std::size_t>(w) * h * L);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double truth = (0.2 + 0.6 * x / w + 0.1 * std::sin(y * 0.05)) * L;
        for (int l = 0; l < L; ++l)
          p.data[(static_cast<std::size_t>(y) * w + x) * L + l] =
              static_cast<float>(std::min(std::abs(l - truth) / 8.0, 1.0) + 0.5 * rng.uniform());
      }
    p.right.assign(w * h, 1.f);
    p.down.assign(w * h, 1.f);
    const auto t0 = std::chrono::steady_clock::now();
    const LabelGrid g = p.solve();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("alpha_expansion %dx%d, %d labels: %.2f s, %d cycles, E %.1f -> %.1f\n", w, h, L, s, g.cycles,
                g.cycle_energies.front(), g.energy);
  }
}

}  // namespace
}  // namespace hairfab
