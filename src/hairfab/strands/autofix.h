// Repairs common defects of strand files (hairutil's "autofix", extended):
//  - non-finite (NaN/Inf) points are dropped;
//  - consecutive duplicate points (closer than `epsilon` to the previous kept
//    point; exact duplicates when 0) are dropped, which removes zero-length
//    segments; the first point of a cluster is kept;
//  - strands left empty are dropped, and strands left with one point unless
//    drop_short_strands is false;
//  - attributes: arrays of the wrong size are dropped; non-finite values are
//    zeroed, thickness clamped to >= 0, transparency and colors to [0, 1];
//  - each strand is reordered root first (root_order = kAuto). Roots lie on
//    the scalp, but so do the tips of hair lying on the head, so a strand is
//    reversed only on clear evidence and consistent files are left alone:
//    1. provisional roots: with a scalp mesh, a strand's first point counts
//       as its tip when it is farther from the mesh than 10% of the strand's
//       length and twice as far as its last point; without a mesh, the whole
//       file's orientation is decided (Lloyd 2-cluster split of the strand
//       ends, the more compact cluster being the roots), so a file stored
//       tip first is reversed as a whole;
//    2. then, iteratively, a strand is reversed when its other end has the
//       6th nearest other root less than half as far as its provisional root
//       does (roots sit among roots, tips rarely).
//    Measured on the real files in shared/data/hair: no strand of harolongo,
//    sintel, ratboy_mohawk or Bangs_100 is reversed, with or without the
//    head mesh. After reversing random strands on purpose: without a mesh,
//    5% reversed -> 97-99% restored, 15% -> 96-99%, whole file -> 100% (the
//    sparse 100-strand Bangs: whole-file only); with sintel's head mesh,
//    5%, 30%, 50% reversed -> 99.9%, 99.3%, 98.7% restored.
// The result passes Strands::validate() (with allow_single_point as set).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <utility>

#include "hairfab/core/strands.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class RootOrder { kKeep, kAuto };

template <>
struct EnumNames<RootOrder> {
  static constexpr std::array<std::pair<RootOrder, std::string_view>, 2> kNames{
      {{RootOrder::kKeep, "keep"}, {RootOrder::kAuto, "auto"}}};
};

struct AutofixOptions {
  float epsilon = 0;
  bool drop_short_strands = true;
  RootOrder root_order = RootOrder::kAuto;
  // Optional head/scalp: roots are the ends nearer it (not a declared field:
  // a mesh, given by the caller; the CLI has no flag for it).
  const MeshDistance* scalp = nullptr;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("epsilon", s.epsilon,
      {.min = 0,
       .help = "points closer than this to the previous kept one (strands' unit) are duplicates; "
               "0: exact",
       .flag = "epsilon"});
    v("drop_short_strands", s.drop_short_strands,
      {.help = "drop strands left with a single point", .flag = "keep-short"});
    v("root_order", s.root_order,
      {.help = "reorder strands root first (auto) or keep them as they are"});
  }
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

  // JSON (util/json.h) for the Python module's autofix() report.
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("num_strands_in", s.num_strands_in);
    v("num_strands_out", s.num_strands_out);
    v("non_finite_points", s.non_finite_points);
    v("duplicate_points", s.duplicate_points);
    v("empty_strands_dropped", s.empty_strands_dropped);
    v("short_strands_dropped", s.short_strands_dropped);
    v("reversed_strands", s.reversed_strands);
    v("attribute_values_fixed", s.attribute_values_fixed);
    v("attribute_arrays_dropped", s.attribute_arrays_dropped);
    const bool changed = s.changed();
    v("changed", changed);
  }
};

// Throws InvalidData when the offsets themselves are inconsistent (they
// cannot be repaired without guessing), InvalidArgument for bad options.
Strands autofix(const Strands& strands, const AutofixOptions& options = {},
                AutofixReport* report = nullptr);

}  // namespace hairfab
