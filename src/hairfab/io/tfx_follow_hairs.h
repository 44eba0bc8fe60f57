// Follow hairs grown around guide strands, the way AMD TressFX densifies the
// guide strands of its files (TressFX 2.0 AssetConverter GenerateFollowHairs;
// TressFX 4 TressFXAsset::GenerateFollowHairs does the same with a tip
// separation parameter):
//
//   t0, t1    two unit vectors perpendicular to the guide's root segment p1 - p0
//   offset    u t0 + v t1 with u, v uniform in [-max_radius, max_radius]
//             (a square around the root, as TressFX draws it, so |offset| is
//             at most sqrt(2) max_radius), one draw per follow hair
//   point k   guide point k + offset (1 + tip_separation k / n), n = the
//             guide's point count: follow hairs fan out towards the tips
//
// Each follow hair copies its guide's point count, per-point attributes
// (thickness, transparency, colors) and root UV. The random draws come from
// Rng::for_item(seed, guide), so a guide's follow hairs do not depend on the
// other guides. Units are those of the strands (max_radius in the same unit).
#pragma once

#include <cstdint>

#include "hairfab/core/strands.h"

namespace hairfab::io {

// More follow hairs per guide than any TressFX asset uses: the bound keeps a
// small file from asking for unbounded memory.
inline constexpr int kMaxTfxFollowHairsPerGuide = 256;

struct TfxFollowHairOptions {
  int per_guide = 4;            // follow hairs per guide (numFollowHairsPerGuideHair), [0, 256]
  float max_radius = 0.5f;      // half-width of the root offset square (maxRadiusAroundGuideHair), >= 0
  float tip_separation = 5.0f;  // how much farther apart the tips are; 5 in TressFX 2.0, >= 0
  std::uint64_t seed = 1;       // seed of the offsets (deterministic)
  // Throws InvalidArgument naming the field when it is out of range.
  void validate() const;
};

// The strands with `per_guide` follow hairs after each guide: guide g is
// strand g (per_guide + 1), its follow hairs the strands after it (TressFX's
// layout). Guides with fewer than 2 points or a zero-length root segment
// have no root direction and get no follow hairs. Throws InvalidArgument for
// bad options, InvalidData when the result would exceed 2^32 - 1 points.
Strands grow_tfx_follow_hairs(const Strands& guides, const TfxFollowHairOptions& options);

}  // namespace hairfab::io
