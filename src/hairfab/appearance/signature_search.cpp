#include "hairfab/appearance/signature_search.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>

#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

bool before(const SignatureMatch& x, const SignatureMatch& y) {
  return x.distance < y.distance || (x.distance == y.distance && x.index < y.index);
}

}  // namespace

SignatureIndex::SignatureIndex(std::vector<ColorSignature> database)
    : signatures_(std::move(database)) {
  centroids_.reserve(signatures_.size());
  for (std::size_t i = 0; i < signatures_.size(); ++i) {
    validate_signature(signatures_[i], "signature " + std::to_string(i));
    centroids_.push_back(signature_centroid(signatures_[i]));
  }
}

std::vector<SignatureMatch> SignatureIndex::nearest(const ColorSignature& query, std::size_t k,
                                                    SignatureSearchStats* stats) const {
  validate_signature(query, "query signature");
  const std::size_t n = signatures_.size();
  k = std::min(k, n);
  if (k == 0) {
    if (stats) *stats = {};
    return {};
  }
  const Eigen::Vector3d centre = signature_centroid(query);
  std::vector<double> bound(n);
  for (std::size_t i = 0; i < n; ++i) bound[i] = (centre - centroids_[i]).norm();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return bound[x] < bound[y] || (bound[x] == bound[y] && x < y);
  });

  // best: a max-heap by (distance, index) of the k best so far; threshold:
  // its top's distance once full. Each parallel_for call takes the next
  // candidate in bound order, so the threshold tightens as early as it can.
  std::vector<SignatureMatch> best;
  best.reserve(k + 1);
  std::mutex best_mutex;
  std::atomic<double> threshold{std::numeric_limits<double>::infinity()};
  std::atomic<std::size_t> next{0}, evaluated{0};
  parallel_for(
      0, n,
      [&](std::size_t) {
        const std::size_t i = order[next.fetch_add(1)];
        const double limit = threshold.load(std::memory_order_relaxed);
        // EMD >= bound: a candidate whose bound exceeds the k-th best distance
        // cannot enter (the margin covers the bound's rounding, so ties by index
        // stay exact).
        if (bound[i] > limit + 1e-9 * (1 + limit)) return;
        const SignatureMatch match{i, earth_movers_distance(query, signatures_[i])};
        evaluated.fetch_add(1, std::memory_order_relaxed);
        const std::lock_guard<std::mutex> lock(best_mutex);
        if (best.size() == k && !before(match, best.front())) return;
        best.push_back(match);
        std::push_heap(best.begin(), best.end(), before);
        if (best.size() > k) {
          std::pop_heap(best.begin(), best.end(), before);
          best.pop_back();
        }
        if (best.size() == k) threshold.store(best.front().distance, std::memory_order_relaxed);
      },
      8);
  std::sort(best.begin(), best.end(), before);
  if (stats) *stats = {evaluated.load(), n - evaluated.load()};
  return best;
}

std::vector<SignatureMatch> nearest_signatures(const ColorSignature& query,
                                               std::span<const ColorSignature> database,
                                               std::size_t k) {
  return SignatureIndex(std::vector<ColorSignature>(database.begin(), database.end()))
      .nearest(query, k);
}

}  // namespace hairfab
