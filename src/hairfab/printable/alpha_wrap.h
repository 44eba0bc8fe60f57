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
#pragma once

#include <cstddef>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"

namespace hairfab {

struct WrapOptions {
  // In millimetres at print size (the caller gives the scale).
  double alpha_mm = 3.0;   // > 0 (2 mm: more detail, ~2x slower; see above)
  // > 0. The wrap's facets are chords of the offset surface: around a lone
  // strand its cross-section can be as thin as a triangle inscribed in the
  // offset circle, 1.5 x offset from a face to the opposite vertex. 0.56 mm
  // = 0.7 x the default 0.8 mm minimum wall keeps that >= the wall.
  double offset_mm = 0.56;
  // Strands are resampled to segments of about this length (mm at print
  // size) before wrapping; 0 = offset_mm (finer buys nothing: the wrap
  // cannot resolve below its offset). >= 0.
  double segment_mm = 0.0;

  void validate() const;
};

// Wrap of the strand segments; mm_per_unit: millimetres at print size per
// strand unit (> 0). Output in the strands' frame and unit. Throws
// InvalidArgument for bad options and InvalidData for empty strands or NaN.
TriMesh alpha_wrap_strands(const Strands& strands, double mm_per_unit,
                           const WrapOptions& options = {});

}  // namespace hairfab
