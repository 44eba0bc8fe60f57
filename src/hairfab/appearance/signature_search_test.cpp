#include "hairfab/appearance/signature_search.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A database shaped like a render database: signatures drawn around a few
// dozen "materials" (hair colours) with per-sample jitter, of 10-50
// clusters, and some exact duplicates (ties broken by index).
std::vector<ColorSignature> database(std::mt19937& rng, int count) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::normal_distribution<float> jitter(0.f, 1.f);
  std::vector<Eigen::Vector3f> materials;
  for (int m = 0; m < 30; ++m)
    materials.emplace_back(15 + 70 * u(rng), 25 * u(rng), 5 + 35 * u(rng));
  std::vector<ColorSignature> out;
  while (int(out.size()) < count) {
    if (out.size() > 10 && u(rng) < 0.05f) {
      out.push_back(out[std::size_t(u(rng) * float(out.size() - 1))]);
      continue;
    }
    const Eigen::Vector3f base = materials[std::size_t(u(rng) * 29.99f)] +
                                 2.f * Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng));
    const int n = 10 + int(u(rng) * 41);
    ColorSignature s;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const float t = u(rng) - 0.5f;  // a lightness ramp, as highlights and shadows give
      s.colors.push_back(base + Eigen::Vector3f(40 * t, 8 * t, 12 * t) +
                         Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng)));
      s.weights.push_back(0.02f + u(rng));
      sum += s.weights.back();
    }
    for (float& w : s.weights) w = float(w / sum);
    out.push_back(std::move(s));
  }
  return out;
}

// Every EMD, sorted by distance then index.
std::vector<SignatureMatch> brute_force(const ColorSignature& query,
                                        const std::vector<ColorSignature>& db) {
  std::vector<SignatureMatch> all;
  for (std::size_t i = 0; i < db.size(); ++i)
    all.push_back({i, earth_movers_distance(query, db[i])});
  std::sort(all.begin(), all.end(), [](const SignatureMatch& x, const SignatureMatch& y) {
    return x.distance < y.distance || (x.distance == y.distance && x.index < y.index);
  });
  return all;
}

std::vector<SignatureMatch> first(std::vector<SignatureMatch> all, std::size_t k) {
  all.resize(std::min(k, all.size()));
  return all;
}

void expect_same(const std::vector<SignatureMatch>& got, const std::vector<SignatureMatch>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t r = 0; r < got.size(); ++r) {
    EXPECT_EQ(got[r].index, want[r].index) << "rank " << r;
    EXPECT_EQ(got[r].distance, want[r].distance) << "rank " << r;
  }
}

TEST(SignatureSearch, EqualsBruteForce) {
  std::mt19937 rng(1);
  const std::vector<ColorSignature> db = database(rng, 300);
  const SignatureIndex index(db);
  std::size_t evaluated = 0, searches = 0;
  for (int q = 0; q < 9; ++q) {
    // Queries: fresh signatures from the same distribution, and database members.
    const ColorSignature query = q % 3 == 2 ? db[std::size_t(q * 31)] : database(rng, 1)[0];
    const std::vector<SignatureMatch> all = brute_force(query, db);
    for (const std::size_t k : {std::size_t(1), std::size_t(5), db.size()}) {
      SignatureSearchStats stats;
      const std::vector<SignatureMatch> got = index.nearest(query, k, &stats);
      expect_same(got, first(all, k));
      if (k == 5) expect_same(nearest_signatures(query, db, k), got);
      EXPECT_EQ(stats.evaluated + stats.pruned, db.size());
      if (k == 1) {
        evaluated += stats.evaluated;
        ++searches;
      }
    }
  }
  // The bound prunes: on this clustered database most EMDs are skipped for k = 1.
  EXPECT_LT(evaluated, searches * db.size() / 2);
}

TEST(SignatureSearch, TiesAndThreadCountDoNotChangeTheAnswer) {
  std::mt19937 rng(2);
  std::vector<ColorSignature> db = database(rng, 150);
  const ColorSignature query = db[40];
  db[7] = query;    // two exact copies of the query, at 7, 40 and 120:
  db[120] = query;  // distance 0 three times, in index order
  const std::vector<SignatureMatch> got = SignatureIndex(db).nearest(query, 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].index, 7u);
  EXPECT_EQ(got[1].index, 40u);
  EXPECT_EQ(got[2].index, 120u);
  for (const SignatureMatch& m : got) EXPECT_EQ(m.distance, 0.0);
  const ColorSignature fresh = database(rng, 1)[0];
  const std::vector<SignatureMatch> parallel = SignatureIndex(db).nearest(fresh, 20);
  expect_same(parallel, first(brute_force(fresh, db), 20));
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  expect_same(SignatureIndex(db).nearest(fresh, 20), parallel);
}

TEST(SignatureSearch, EdgeCasesAndBadInput) {
  std::mt19937 rng(3);
  const std::vector<ColorSignature> db = database(rng, 20);
  const SignatureIndex index(db);
  EXPECT_TRUE(index.nearest(db[0], 0).empty());
  EXPECT_EQ(index.nearest(db[0], 1000).size(), db.size());
  EXPECT_TRUE(SignatureIndex({}).nearest(db[0], 5).empty());
  std::vector<ColorSignature> bad = db;
  bad[13].weights[0] = -1.f;
  EXPECT_THROW(SignatureIndex{bad}, InvalidData);
  ColorSignature broken = db[0];
  broken.colors.pop_back();
  EXPECT_THROW(index.nearest(broken, 1), InvalidData);
}

}  // namespace
}  // namespace hairfab
