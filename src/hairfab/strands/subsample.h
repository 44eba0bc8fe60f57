// Subsampling strands: keep a count or a fraction of them, or every k-th.
//
// kSpread keeps strands whose roots are evenly spread over the scalp, the
// aim of hairutil's Poisson-disk "subsample" command, deterministically:
//  - few kept strands (count <= 2 sqrt(#S)): farthest-point sampling of the
//    roots, seeded start;
//  - otherwise weighted sample elimination (Yuksel, "Sample Elimination for
//    Generating Poisson Disk Sample Sets", Eurographics 2015): every root gets
//    weight sum_j (1 - d_ij / R)^8 over neighbours closer than R, and the
//    heaviest root is removed until `count` remain. R is the median distance
//    to the k-th nearest root with k = 3.63 #S / count, Yuksel's 2 r_max for a
//    2D (surface) sample set expressed without knowing the scalp area.
// kRandom keeps a seeded uniform random subset; kEveryKth keeps strands
// 0, k, 2k, ... All methods keep the original strand order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class SubsampleMethod { kSpread, kRandom, kEveryKth };

template <>
struct EnumNames<SubsampleMethod> {
  static constexpr std::array<std::pair<SubsampleMethod, std::string_view>, 3> kNames{
      {{SubsampleMethod::kSpread, "spread"},
       {SubsampleMethod::kRandom, "random"},
       {SubsampleMethod::kEveryKth, "every"}}};
};

struct SubsampleOptions {
  SubsampleMethod method = SubsampleMethod::kSpread;
  std::size_t count = 0;
  double fraction = 0.1;
  std::size_t every = 2;
  std::uint64_t seed = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method,
      {.help = "spread: roots evenly over the scalp (Yuksel 2015 sample elimination); random; "
               "every k-th",
       .flag = "method"});
    v("count", s.count,
      {.min = 0,
       .help = "spread/random: strands to keep (at most all); 0 = use fraction",
       .flag = "count"});
    v("fraction", s.fraction,
      {.min = 0,
       .max = 1,
       .min_exclusive = true,
       .help = "spread/random: share of strands to keep when count is 0",
       .flag = "fraction"});
    v("every", s.every, {.min = 1, .help = "every: keep strands 0, k, 2k, ...", .flag = "every"});
    v("seed", s.seed, {.help = "random choices (start point, tie breaks, random)", .flag = "seed"});
  }
  void validate() const;
};

// Indices of the strands to keep, ascending.
std::vector<std::uint32_t> subsample_indices(const Strands& strands,
                                             const SubsampleOptions& options);
// The kept strands (attributes follow).
Strands subsample(const Strands& strands, const SubsampleOptions& options = {});

// Keeps (or, with exclude, drops) the listed strands, in original order;
// duplicates are ignored. Throws InvalidArgument("indices") for an index out
// of range.
Strands select_strands(const Strands& strands, std::span<const std::uint32_t> indices,
                       bool exclude = false);

}  // namespace hairfab
