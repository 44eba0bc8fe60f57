// Repairs common defects of strand files (hairutil's "autofix", extended):
//  - non-finite (NaN/Inf) points are dropped;
//  - consecutive duplicate points (closer than `epsilon` to the previous kept
//    point; exact duplicates when 0) are dropped, which removes zero-length
//    segments; the first point of a cluster is kept;
//  - strands left empty are dropped, and strands left with one point unless
//    drop_short_strands is false;
//  - attributes: arrays of the wrong size are dropped; non-finite values are
//    zeroed, thickness clamped to >= 0, transparency and colors to [0, 1];
//  - each strand is reordered root first (root_order = kAuto):
//      with a scalp mesh, the root is the end nearer the mesh;
//      without one, roots are assumed to cluster more compactly than tips
//      (a scalp versus hair spreading away from it): Lloyd-style, each
//      strand's root is its end nearer a centre H and H moves to the centroid
//      of those roots until stable; both "H among the roots" and "H among the
//      tips" are stable, so the partition whose root set has the smaller
//      spread (mean distance to its centroid) wins. This handles any mix of
//      reversed strands when the hair spreads out from the scalp; hairstyles
//      whose tips gather tighter than their roots (a ponytail end) need the
//      mesh. A single strand is never reversed.
// The result passes Strands::validate() (with allow_single_point as set).
#pragma once

#include <cstddef>

#include "hairfab/core/strands.h"
#include "hairfab/geometry/mesh_distance.h"

namespace hairfab {

enum class RootOrder { kKeep, kAuto };

struct AutofixOptions {
  float epsilon = 0;                         // duplicate distance in strand units, >= 0 (0: exact duplicates)
  bool drop_short_strands = true;            // drop strands left with a single point
  RootOrder root_order = RootOrder::kAuto;   // reorder strands root first
  const MeshDistance* scalp = nullptr;       // optional head/scalp: roots are the ends nearer it

  void validate() const;
};

struct AutofixReport {
  std::size_t num_strands_in = 0, num_strands_out = 0;
  std::size_t non_finite_points = 0;         // dropped NaN/Inf points
  std::size_t duplicate_points = 0;          // dropped consecutive duplicates
  std::size_t empty_strands_dropped = 0;     // strands with no points left
  std::size_t short_strands_dropped = 0;     // strands with one point left
  std::size_t reversed_strands = 0;          // strands reordered root first
  std::size_t attribute_values_fixed = 0;    // clamped or zeroed attribute values
  std::size_t attribute_arrays_dropped = 0;  // attribute arrays of the wrong size
  bool changed() const {
    return non_finite_points || duplicate_points || empty_strands_dropped ||
           short_strands_dropped || reversed_strands || attribute_values_fixed ||
           attribute_arrays_dropped;
  }
};

// Throws InvalidData when the offsets themselves are inconsistent (they
// cannot be repaired without guessing), InvalidArgument for bad options.
Strands autofix(const Strands& strands, const AutofixOptions& options = {},
                AutofixReport* report = nullptr);

}  // namespace hairfab
