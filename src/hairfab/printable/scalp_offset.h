// Scalp-offset compensation (Chen et al. section 4.2, eq. 2): near the
// hairline the inner and outer layers of contour points are too close for
// the implicit reconstruction to separate, so every point moves outward
// along its normal by a displacement that fades with distance to the scalp:
//
//   v(i) += beta * (1 - dis(i))^2 * n(i),
//
// beta = beta_fraction x the scalp's longitudinal length (Chen et al.: 1/10),
// dis(i) the distance from v(i) to the scalp normalised by the largest such
// distance (so dis is in [0, 1]). The scalp is the head mesh's faces that
// lie within scalp_band of a strand root when a head is given (and has
// such faces), else the strand roots themselves (as a point set).
#pragma once

#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/printable/contour_points.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct ScalpOffsetOptions {
  double beta_fraction = 0.1;  // beta / scalp longitudinal length (Chen et al.: 1/10)
  bool enabled = true;
  // With a head mesh: a face is scalp when a root lies within this fraction
  // of the scalp longitudinal length of it (roots sit on the scalp, up to
  // the file's precision).
  double scalp_band_fraction = 0.05;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("beta_fraction", s.beta_fraction,
      {.min = 0, .help = "scalp offset beta / scalp longitudinal length (0 = none)",
       .ref = "Chen et al. eq. 2 (1/10)", .flag = "beta"});
    v("enabled", s.enabled, {.help = "apply the scalp-offset compensation"});
    v("scalp_band_fraction", s.scalp_band_fraction,
      {.min = 0, .min_exclusive = true, .help = "head faces within this fraction of the scalp length of a root are scalp"});
  }
  void validate(const std::string& path = "scalp_offset") const;
};

// The scalp's longitudinal length: extent of the roots along z (front-back)
// in the calibrated frame.
double scalp_longitudinal_length(const Strands& calibrated);

// Moves the points in place. head may be null (the roots stand in for the
// scalp); both inputs in the calibrated frame and the strands' unit.
void compensate_scalp_offset(OrientedPoints& points, const Strands& calibrated,
                             const TriMesh* head, const ScalpOffsetOptions& options = {});

}  // namespace hairfab
