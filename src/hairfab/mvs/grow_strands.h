// Strands grown from the scalp along the reconstructed 3D orientation field
// (`hairfab mvs --grow-strands --head H`, issue 12 stage 5). Luo et al. 2012
// stop at the oriented points and their mesh; this stage is ours, in the
// spirit of the strand growing of Paris et al. 2008 ("Hair Photobooth",
// sec. 5: seeds on the scalp, integration of the orientation field, stop
// when leaving the hair volume) and Luo et al. 2013 ("Structure-aware hair
// capture"). It turns `mvs` output into strands that `printable` and
// `stylize` take directly.
//
//   seeds      area-stratified samples of the head's scalp faces (MeshHead's
//              heuristic: upper part of the head, +y up, not the face at
//              +z) whose centroid has a reconstructed point within
//              seed_distance, i.e. where the hair covers the scalp. The
//              points lie on the visible surface, a hair layer's thickness
//              above the scalp, hence a seed distance of a few cm.
//   field      the direction at x is the confidence- and distance-weighted
//              mean of the directions of the points near x, each flipped
//              to agree with the strand's previous direction first (the
//              field is undirected: a direction and its opposite are the
//              same tangent). The neighbourhood is the shell
//              [d_nn, d_nn + search_radius] around x (d_nn the distance
//              to the nearest point) with weights (1 - t^2)^2,
//              t = (d - d_nn) / search_radius: the plain radius average on
//              the surface, and below it (between scalp and surface) the
//              field of the surface above, which is how the field is
//              extended into the hair volume (Paris et al. diffuse it).
//   growth     RK2 (midpoint) steps of length `step`. Over the first
//              root_length the step direction blends from the head normal
//              to the field, so a strand leaves the scalp before lying
//              along the hair. The first field direction's sign: along the
//              head normal when the field leaves the head (|f.n| >= 0.5);
//              otherwise (the usual case: hair lies on the head) the
//              strand is grown both ways and the one that ends lower,
//              less a quarter of its length, is kept (hair falls; of two
//              ways down the shorter, so a crown root does not go over
//              the top and down the far side).
//   surface    after each step the strand is pulled towards the local
//              surface (the neighbours' weighted mean position and normal;
//              the points' normals face the cameras, i.e. out of the
//              hair): above it, onto it; below it, its depth decays by e
//              per pull_length of arc, so strands stay between head and
//              surface and drift towards the visible layer.
//   head       a point closer to the head than head_margin is pushed out
//              along the distance gradient and the direction made tangent
//              to the head (hair slides over the head, as in the
//              hairstyle generator).
//   stop       when the nearest point is farther than
//              max(stop_distance, m + stop_distance / 4) (m: the closest
//              the strand came to the points so far, so a root deep under
//              the surface may stay that deep), after max_length, when the
//              field turns by more than max_turn_deg in one step or is
//              incoherent (the aligned directions cancel out).
//
// Lengths are fractions of the head's size (the largest side of its
// bounding box; 26.5 cm for ParametricHead with its neck), so the defaults
// hold in any unit. Deterministic: seed i draws from Rng::for_item(seed, i)
// and is grown alone; strands are kept in seed order, whatever the thread
// count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/core/units.h"
#include "hairfab/mvs/depth_fusion.h"
#include "hairfab/spatial/mesh_head.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct GrowStrandsOptions {
  int max_strands = 5000;
  double step = 0.0075;
  double search_radius = 0.02;
  double seed_distance = 0.1;
  double stop_distance = 0.04;
  double max_length = 3.0;
  double root_length = 0.02;
  double pull_length = 0.3;
  double head_margin = 0.004;
  double max_turn_deg = 30;
  int min_points = 5;
  std::uint64_t seed = 1;
  MeshHeadOptions scalp;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("max_strands", s.max_strands,
      {.min = 1, .max = 1'000'000, .help = "number of seeds on the scalp part covered by hair",
       .ref = "ours: 5000, a printable/stylize proxy, not a full head of ~100k hairs"});
    v("step", s.step,
      {.min = 0, .max = 1, .min_exclusive = true, .help = "integration step, fraction of the head size",
       .ref = "ours: 0.2 cm on a 26.5 cm head"});
    v("search_radius", s.search_radius,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "width of the neighbourhood averaged for the direction, fraction of the head size",
       .ref = "ours: 0.5 cm, a few point spacings of an mvs capture"});
    v("seed_distance", s.seed_distance,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "a scalp face seeds when a point is this close (hair covers it), fraction of the head size",
       .ref = "ours: 2.6 cm, the hair layer over the scalp"});
    v("stop_distance", s.stop_distance,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "a strand stops when no point is this close (it left the hair), fraction of the head size",
       .ref = "ours: 1 cm; Paris et al. 2008 sec. 5 stop at the hair volume"});
    v("max_length", s.max_length,
      {.min = 0, .max = 100, .min_exclusive = true, .help = "longest strand, fraction of the head size",
       .ref = "ours: 80 cm on a 26.5 cm head"});
    v("root_length", s.root_length,
      {.min = 0, .max = 1,
       .help = "arc over which a strand turns from the head normal into the field, fraction of the head size",
       .ref = "ours: 0.5 cm"});
    v("pull_length", s.pull_length,
      {.min = 0, .max = 100,
       .help = "arc over which a strand's depth under the surface decays by e, fraction of the head size "
               "(0: no pull)",
       .ref = "ours: 8 cm, a 2 cm deep root climbs at 14 deg"});
    v("head_margin", s.head_margin,
      {.min = 0, .max = 1, .help = "strands keep this far from the head, fraction of the head size",
       .ref = "ours: 1 mm"});
    v("max_turn_deg", s.max_turn_deg,
      {.min = 0, .max = 180, .min_exclusive = true, .unit = "deg",
       .help = "a strand stops where the field turns more than this in one step",
       .ref = "ours: 30 deg per 0.2 cm step, tighter than a 0.4 cm curl radius"});
    v("min_points", s.min_points,
      {.min = 2, .max = 1'000'000, .help = "shorter strands are dropped", .ref = "ours"});
    v("seed", s.seed, {.help = "random seed of the root sampling (same seed, same strands)"});
    v("scalp", s.scalp);
  }
  void validate() const;
};

struct GrowStrandsReport {
  std::size_t seeds = 0;          // roots sampled on the hair-covered scalp
  std::size_t grown = 0;          // strands output
  std::size_t dropped_short = 0;  // fewer than min_points points
  std::size_t two_way = 0;        // seeds grown both ways (field tangent to the head)
  double mean_length = 0;         // of the grown strands, in the points' unit

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("seeds", s.seeds, {.help = "roots sampled on the hair-covered scalp"});
    v("grown", s.grown, {.help = "strands output"});
    v("dropped_short", s.dropped_short, {.help = "strands dropped for having fewer than min_points points"});
    v("two_way", s.two_way, {.help = "seeds grown both ways because the field is tangent to the head there"});
    v("mean_length", s.mean_length, {.help = "mean arc length of the output strands, in the points' unit"});
  }
};

// Strands in the points' unit (Strands::unit = unit), root first, in seed
// order. `head` is a closed, outward-oriented mesh with +y up and +z front,
// in head.unit (converted to `unit` when both are known, else taken to be in
// the points' unit). Throws InvalidArgument for bad options, InvalidData
// when there are no points, a point has a non-finite position, the head
// mesh is unusable (invalid, no scalp face) or no scalp face has hair near
// it. Points whose direction is zero or not finite count as hair (for the
// distances) but not for the field.
Strands grow_strands(const std::vector<HairPoint>& points, const TriMesh& head, LengthUnit unit,
                     const GrowStrandsOptions& options = {}, GrowStrandsReport* report = nullptr);

}  // namespace hairfab
