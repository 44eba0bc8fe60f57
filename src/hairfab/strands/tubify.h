// Strands to a triangle mesh of tubes: the naive printable baseline of Chen
// et al., "3D printed hair" (Fig. 2b: every strand thickened into a tube).
//
// Per strand point a ring of `sides` vertices in the plane normal to the
// point tangent (the bisector of the adjacent segments, so joints are
// mitred), oriented by a rotation-minimising (parallel-transport) frame so
// rings do not twist (Bishop, "There is more than one way to frame a curve",
// 1975). Each end gets a cap: one centre vertex and a fan. Each tube is a
// closed, 2-manifold, outward-oriented shell with
//   vertices = points * sides + 2,   faces = 2 * sides * (points - 1) + 2 * sides.
// Tubes of different strands are separate shells (they may intersect; a
// union needs a mesh boolean). Strands with fewer than 2 points or with
// non-finite points are skipped.
#pragma once

#include <cstddef>
#include <optional>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// The tube radius of strands that carry no thickness (OBJ polylines, most
// captures), as a fraction of the diagonal of their bounding box: 0.1%, i.e.
// 0.3-0.5 mm for a head of hair at life size (30-50 cm diagonal), tubes
// 0.6-1 mm across, about the 0.8 mm minimum wall of `hairfab check
// --min-wall` at life size, where a real fibre (~0.04 mm radius) would print
// as nothing. Relative to the size, so it holds whatever unit the file has
// or lacks. No radius keeps the tubes of a real hairstyle apart: strands cross
// (the README tour's 1000 curly strands come within 3e-5 mm of each other),
// so `hairfab check` finds intersecting tubes at any radius; that is this
// baseline's failure (Chen et al. Fig. 2b), which the printable pipeline
// exists to fix.
inline constexpr double kTubifyAutoRadiusFraction = 0.001;

struct TubifyOptions {
  int sides = 6;
  // unset: half the per-point thickness (a diameter) when the strands carry
  // one, else tubify_auto_radius.
  std::optional<float> radius;
  float min_radius = 0;
  bool colors = true;
  bool directions = true;
  std::size_t max_vertices = 100000000;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sides", s.sides, {.min = 3, .max = 256, .help = "Vertices per ring", .flag = "sides"});
    v("radius", s.radius,
      {.min = 0,
       .min_exclusive = true,
       .help = "Tube radius in the strands' unit; auto: half the strand thickness, or 0.1% of the "
               "bounding-box "
               "diagonal for strands without thickness",
       .flag = "radius"});
    v("min_radius", s.min_radius,
      {.min = 0,
       .help = "Lower bound on every ring radius, in the strands' unit",
       .flag = "min-radius"});
    v("colors", s.colors, {.help = "copy strand colors to the vertices when present"});
    v("directions", s.directions,
      {.help = "store the unit strand tangent per vertex (TriMesh::directions)"});
    v("max_vertices", s.max_vertices,
      {.min = 1, .help = "the mesh may not exceed this many vertices (memory)"});
  }
  void validate() const;
};

// kTubifyAutoRadiusFraction times the bounding-box diagonal of the finite
// points (0 for none).
double tubify_auto_radius(const Strands& strands);

// Vertices are laid out strand after strand: the rings root to tip, then the
// root cap centre, then the tip cap centre. Throws
// InvalidArgument("tubify.max_vertices") when the mesh would exceed it.
TriMesh tubify(const Strands& strands, const TubifyOptions& options = {});

}  // namespace hairfab
