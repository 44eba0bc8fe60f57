// TressFX's older text strand files (.tfx), written by AMD's Maya exporter
// for the TressFX 1.0 and 2.0 samples and read by their Unity port (TressFX
// for Unity). The layout, from AMD's loaders (TressFX 1.0
// CTressFXAssetLoader::LoadAppend, TressFX 2.0 AssetConverter
// CAssetLoader::LoadAppend) and the files they read:
//
//   version 2.0                        optional; TressFX 1.0 files start at numStrands
//   scale 1.0                          version >= 2.0: these seven lines, in
//   rotation 0 0 0                     this order (we accept any order, any
//   translation 0 0 0                  subset, and also after version 1.0);
//   bothEndsImmovable 0                missing keys take AssetConverter's
//   maxNumVerticesInStrand 32          defaults (1, 0 0 0, 0 0 0, 0, none,
//   numFollowHairsPerGuideHair 4       4, 0.5)
//   maxRadiusAroundGuideHair 0.5
//   numStrands 2
//   is sorted 1                        optional
//   strand 0 numVerts 3 texcoord 0.000000 0.522833
//   x y z                              numVerts lines, root first
//   ...
//   strand 1 numVerts 3 texcoord ...
//
// Tokens are separated by spaces or tabs; a trailing comma on a coordinate
// ("x, y, z", as the FibermeshCurve2TressFX converter writes) is accepted.
// Blank lines are skipped anywhere. Strand numbers after `strand` are not
// checked (AMD's loaders ignore them); `texcoord u v` becomes the strand's
// root UV (kept when every strand has one).
//
// The header transform is applied on read, as AMD's loaders do before
// simulation: p' = R (scale p) + translation, with R built from `rotation`
// = (x, y, z) in radians exactly as D3DXMatrixRotationYawPitchRoll(y, x, z) /
// XMMatrixRotationRollPitchYaw(x, y, z) build it: roll z about the z axis
// first, then pitch x about the x axis, then yaw y about the y axis, i.e.
// R = Ry(y) Rx(x) Rz(z) for column vectors, each the right-handed rotation
// matrix of the raw coordinates.
//
// Deliberate differences from AMD's loaders, which clean data for their GPU
// simulation: we keep every strand and point as stored (TressFX drops strands
// of 2 or fewer points, TressFX 1.0 drops points closer than 0.05 to the
// previous one, AssetConverter cuts strands at maxNumVerticesInStrand and
// rounds the strand count down to a multiple of its thread group size); a
// non-finite coordinate (including MSVC's "-1.#INF", which TressFX skips) is
// an error, as in every hairfab reader; numStrands must match the file.
//
// The file holds guide strands. With TfxAsciiReadOptions::grow_follow_hairs
// the reader adds numFollowHairsPerGuideHair follow hairs per guide within
// maxRadiusAroundGuideHair (file units, before the transform, as TressFX
// does), see tfx_follow_hairs.h. No unit is stored (unit = kUnknown).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "hairfab/core/strands.h"

namespace hairfab::io {

struct TfxAsciiReadOptions {
  // Grow the header's numFollowHairsPerGuideHair follow hairs around every
  // guide strand (TressFX's GenerateFollowHairs); off: the guides only.
  bool grow_follow_hairs = false;
  // Tip spread of the follow hairs (tfx_follow_hairs.h); 5 is the value
  // TressFX 2.0's AssetConverter hard-codes to match its simulation shader.
  float tip_separation = 5.0f;
  // Seed of the follow-hair offsets; the same seed gives the same hairs.
  std::uint64_t seed = 1;
  // Throws InvalidArgument naming the field when it is out of range.
  void validate() const;
};

// What the header said (defaults where a key is absent).
struct TfxAsciiInfo {
  float version = 0;  // 0: no version line (TressFX 1.0)
  float scale = 1;
  Vec3f rotation = Vec3f::Zero();  // radians, (pitch x, yaw y, roll z)
  Vec3f translation = Vec3f::Zero();
  bool both_ends_immovable = false;
  long long max_vertices_in_strand = 0;  // 0: absent
  long long follow_hairs_per_guide = 4;
  float max_radius_around_guide = 0.5f;
  std::size_t guide_strands = 0;  // numStrands
  std::size_t strands_grown = 0;  // follow hairs added (grow_follow_hairs)
};

// True when bytes look like this text format (first word `version` or
// `numStrands`) rather than a binary .tfx, whose first 4 bytes are a float
// 3.x or 4.x.
bool is_tfx_ascii(std::span<const char> bytes);

// Parses the text format into strands (guides, then follow hairs when asked),
// transformed by the header. `source` names the file in errors. Throws
// IoError (source, line, what was expected) on an empty file, an unsupported
// version, an unknown or repeated header key, a bad or out-of-range value,
// counts that are negative, not integers or larger than the file, a strand
// with fewer or more points than its numVerts, a non-finite coordinate,
// texcoords on some strands only, content after the last strand, or (when
// growing) more than 256 follow hairs per guide or 2^32 - 1 points in all.
Strands parse_tfx_ascii(std::span<const char> bytes, const std::string& source,
                        const TfxAsciiReadOptions& options = {}, TfxAsciiInfo* info = nullptr);

}  // namespace hairfab::io
