// Method `wrap` (beyond Chen et al.): CGAL 3D alpha wrapping (Portaneri et
// al., "Alpha wrapping with an offset", ACM TOG 41(4), 2022) of the strand
// segments. By construction the result is watertight, 2-manifold, free of
// self-intersections and strictly encloses every input segment; its
// vertices lie on the offset surface (at distance offset from the strands,
// to 1 % of it). Its facets are chords of that surface, so a strand may pass
// closer than offset below a facet (a lone strand becomes a tube of
// polygonal cross-section ~1.5 x offset thick, not 2 x): the offset is about
// the smallest printable radius at print size. alpha bounds the size of the
// cavities and gaps the wrap does not enter (smaller = more detail, more
// faces).
//
// Cost: CGAL's wrap is sequential and its time grows with the output size,
// about 0.25-0.3 ms per output face on the 2-core reference machine, nearly
// independent of the number of input segments. Measured (user time, loaded
// machine) on 10k-11k strand hairstyles at a 200 mm print height:
//   alpha 2 mm: 50k-93k faces, 15-21 s;  alpha 3 mm: 20k-36k faces, 6-11 s;
//   alpha 4 mm: ~18k faces, ~5 s.
// The default alpha of 3 mm is the compromise for the <= 10 s budget of the
// `wrap` method (the remeshing that follows restores the face density).
// blocks = 2 (default) wraps the left and right halves on two threads and
// unites them, about half the wall time on two cores (alpha_wrap.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// The offset follows the minimum printable wall: a lone strand's wrap is a
// tube whose cross-section can be as thin as a triangle inscribed in the
// offset circle, 1.5 x offset from a face to the opposite vertex, so
// 0.7 x the wall keeps that >= the wall (0.56 mm for the 0.8 mm default).
inline constexpr double kWrapOffsetPerWall = 0.7;

struct WrapOptions {
  // In millimetres at print size (the caller gives the scale).
  double alpha_mm = 3.0;  // 2 mm: more detail, ~2x slower; see above
  // Unset ("auto"): kWrapOffsetPerWall x the minimum wall, which
  // make_printable takes from PrintableOptions::min_wall_mm (and
  // alpha_wrap_strands alone from PrintabilityOptions' default 0.8 mm).
  std::optional<double> offset_mm;
  // Strands are resampled to segments of about this length (mm at print
  // size) before wrapping; 0 = the offset (finer buys nothing: the wrap
  // cannot resolve below its offset).
  double segment_mm = 0.0;
  // 2: the left and right halves are wrapped in parallel and united (the
  // union is the wrap of the whole to within the wrap's own variation); 1:
  // one wrap. Falls back to one wrap when the halves are small (< 20k
  // segments each) or their union fails.
  int blocks = 2;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("alpha_mm", s.alpha_mm, {.min = 0, .min_exclusive = true, .unit = "mm",
                               .help = "wrap: alpha at print size (largest gap the wrap does not enter)",
                               .ref = "Portaneri et al. 2022; 3 mm keeps the wrap under 10 s", .flag = "alpha"});
    v("offset_mm", s.offset_mm, {.min = 0, .min_exclusive = true, .unit = "mm",
                                 .help = "wrap: offset at print size (auto = 0.7 x the minimum wall)",
                                 .ref = "Portaneri et al. 2022", .flag = "offset"});
    v("segment_mm", s.segment_mm, {.min = 0, .unit = "mm",
                                   .help = "wrap: strand resampling before wrapping (0 = the offset)"});
    v("blocks", s.blocks, {.min = 1, .max = 2,
                           .help = "wrap: 2 = wrap the left and right halves on two threads and unite them; 1 = one wrap"});
  }
  void validate(const std::string& path = "wrap") const;

  // offset_mm, or kWrapOffsetPerWall x min_wall_mm when unset.
  double offset_for_wall(double min_wall_mm) const {
    return offset_mm.value_or(kWrapOffsetPerWall * min_wall_mm);
  }
};

// Wrap of the strand segments; mm_per_unit: millimetres at print size per
// strand unit (> 0). Output in the strands' frame and unit. Throws
// InvalidArgument for bad options and InvalidData for empty strands or NaN.
TriMesh alpha_wrap_strands(const Strands& strands, double mm_per_unit,
                           const WrapOptions& options = {});

}  // namespace hairfab
