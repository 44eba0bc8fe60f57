// Exact nearest-neighbour search by earth mover's distance over a database
// of colour signatures: Bonneel et al. 2009 sec. 4.4 (j* = argmin_j
// delta(F, F_j), a linear search, ~20 s for 5,000 images there), made fast
// without changing the answer by Rubner et al. 2000's centroid lower bound
// |centroid(a) - centroid(b)| <= EMD(a, b): candidates are visited in
// increasing bound, and the search stops at the first whose bound exceeds
// the k-th best distance found so far. The result equals a brute-force scan
// (every EMD, sorted by distance then index) exactly, distances included:
// the same function computes them, and the stop test leaves a relative
// margin of 1e-9 for the bound's rounding.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "hairfab/appearance/hair_feature.h"

namespace hairfab {

struct SignatureMatch {
  std::size_t index = 0;  // into the database
  double distance = 0;    // earth_movers_distance(query, database[index]), Lab units
};

// What a search did: EMDs evaluated and candidates ruled out by the bound.
struct SignatureSearchStats {
  std::size_t evaluated = 0;
  std::size_t pruned = 0;
};

// A database of signatures with their centroids computed once, for many
// queries. Thread-safe for concurrent nearest() calls.
class SignatureIndex {
 public:
  // Checks each signature (validate_signature, "signature I"; InvalidData).
  explicit SignatureIndex(std::vector<ColorSignature> database);

  // The min(k, size()) nearest signatures by EMD, ascending distance, ties
  // by index; empty for k = 0. Parallel over the database: the threads take
  // the candidates in bound order, so the bound prunes about as much as in a
  // serial scan (how many EMDs run may vary with scheduling; the answer
  // never does). Throws InvalidData for an invalid query ("query
  // signature").
  std::vector<SignatureMatch> nearest(const ColorSignature& query, std::size_t k,
                                      SignatureSearchStats* stats = nullptr) const;

  std::size_t size() const { return signatures_.size(); }
  const ColorSignature& signature(std::size_t i) const { return signatures_[i]; }

 private:
  std::vector<ColorSignature> signatures_;
  std::vector<Eigen::Vector3d> centroids_;  // signature_centroid of each
};

// One query without keeping an index: SignatureIndex(database).nearest(...)
// (copies the database once).
std::vector<SignatureMatch> nearest_signatures(const ColorSignature& query,
                                               std::span<const ColorSignature> database,
                                               std::size_t k);

}  // namespace hairfab
