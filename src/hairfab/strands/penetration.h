// Strand points penetrating a head mesh (hairutil's "findpenet", with signed
// distances instead of winding numbers) and pushing them back out.
//
// A point penetrates when its signed distance to the head (MeshDistance:
// negative inside) is below `margin`. Points only are tested, not the
// segments between them. Queries along a strand skip points that the
// distance of the previous point proves to be farther than the margin
// (distance is 1-Lipschitz: d_i >= d_{i-1} - |p_i - p_{i-1}|), so long hair
// away from the head costs little. Results do not depend on thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct PenetrationOptions {
  float margin = 0;
  bool skip_root = true;
  double strand_fraction = 0;
  int max_iterations = 8;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("margin", s.margin,
      {.min = 0,
       .help = "clearance in mesh units: closer points count (and are pushed to it)",
       .flag = "margin"});
    v("skip_root", s.skip_root,
      {.help = "ignore the first point of each strand (roots sit on the scalp)",
       .flag = "include-roots"});
    v("strand_fraction", s.strand_fraction,
      {.min = 0,
       .max = 1,
       .max_exclusive = true,
       .help = "a strand is affected when more than this share of its tested points penetrate"});
    v("max_iterations", s.max_iterations,
      {.min = 1, .max = 100, .help = "push-out: re-test and push again at most this often"});
  }
  void validate() const;
};

struct PenetrationReport {
  std::size_t num_points_tested = 0;         // points considered (roots excluded with skip_root)
  std::size_t num_points_inside = 0;         // signed distance < 0
  std::size_t num_points_within_margin = 0;  // 0 <= signed distance < margin
  std::size_t num_strands_affected = 0;
  std::vector<std::uint32_t> affected_strands;  // ascending
  float max_depth = 0;                          // deepest point below the surface, >= 0
  std::size_t num_points_moved = 0;             // push_out_penetrations only

  // JSON (util/json.h) for the Python module's penetration() report.
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("num_points_tested", s.num_points_tested);
    v("num_points_inside", s.num_points_inside);
    v("num_points_within_margin", s.num_points_within_margin);
    v("num_strands_affected", s.num_strands_affected);
    v("affected_strands", s.affected_strands);
    v("max_depth", s.max_depth);
    v("num_points_moved", s.num_points_moved);
  }
};

// Throws InvalidData when strands and head have different known units.
PenetrationReport find_penetrations(const Strands& strands, const MeshDistance& head,
                                    const PenetrationOptions& options = {});

// Moves every penetrating point to its closest surface point + (margin + a
// tiny epsilon) along the surface pseudo-normal; where another part of the
// surface then claims it (concave creases), it steps on along the new
// normal, up to max_iterations tests in all. Returns the report of the input
// state with num_points_moved filled. Needs a closed, oriented head mesh for
// meaningful signs.
PenetrationReport push_out_penetrations(Strands& strands, const MeshDistance& head,
                                        const PenetrationOptions& options = {});

}  // namespace hairfab
