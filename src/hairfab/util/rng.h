// Deterministic random numbers: the same seed gives the same stream on every
// platform (std::mt19937_64 is specified bit-exactly; the std distributions
// are not, so the helpers below are written out).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace hairfab {

// SplitMix64 (Steele et al. 2014): a cheap, well-mixed 64-bit hash, for
// deterministic per-item values that do not depend on thread scheduling.
inline std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Derives an independent stream, e.g. one per strand, so results do not
  // depend on thread scheduling.
  static Rng for_item(std::uint64_t seed, std::uint64_t item) {
    // SplitMix64 scrambling of (seed, item).
    return Rng(splitmix64(seed + 0x9E3779B97F4A7C15ull * item));
  }

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller).
  double normal() {
    double u1 = uniform();
    double u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  // Uniform integer in [0, n).
  std::uint64_t index(std::uint64_t n) { return n ? engine_() % n : 0; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace hairfab
