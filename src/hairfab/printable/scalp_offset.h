// Scalp-offset compensation (Chen et al. section 4.2, eq. 2): near the
// hairline the inner and outer layers of contour points are too close for
// the implicit reconstruction to separate, so every point moves outward
// along its normal by a displacement that fades with distance to the scalp:
//
//   v(i) += beta * (1 - dis(i))^2 * n(i),
//
// beta = beta_fraction x the scalp's longitudinal length (Chen et al.: 1/10),
// dis(i) the distance from v(i) to the scalp. The paper's dis is a length in
// the data's unit (USC-HairSalon, which it uses, is in metres) with eq. 2
// read over dis in [0, 1]: the default (`metres`) converts the distance to
// metres and clamps it to [0, 1], so the offset fades over the first metre
// from the scalp (for a head-sized hairstyle: everywhere, strongest at the
// hairline). `normalised` divides by the largest distance instead (the
// offset ramps to 0 at the farthest point, steepest on short hair): hairfab's
// reading before issue 10, kept as an option. Strands of unknown unit are
// taken to be in the unit that makes the hairstyle head-sized
// (assumed_length_unit), and the caller is told which. The scalp is the
// head mesh's faces that lie within scalp_band of a strand root when a
// head is given (and has such faces), else the strand roots themselves (as
// a point set).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/printable/contour_points.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// How eq. 2's dis is measured (see above).
enum class ScalpDistance { kMetres, kNormalised };

template <>
struct EnumNames<ScalpDistance> {
  static constexpr std::array<std::pair<ScalpDistance, std::string_view>, 2> kNames{
      {{ScalpDistance::kMetres, "metres"}, {ScalpDistance::kNormalised, "normalised"}}};
};

struct ScalpOffsetOptions {
  double beta_fraction = 0.1;  // beta / scalp longitudinal length (Chen et al.: 1/10)
  bool enabled = true;
  // With a head mesh: a face is scalp when a root lies within this fraction
  // of the scalp longitudinal length of it (roots sit on the scalp, up to
  // the file's precision).
  double scalp_band_fraction = 0.05;
  ScalpDistance distance = ScalpDistance::kMetres;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("beta_fraction", s.beta_fraction,
      {.min = 0, .help = "scalp offset beta / scalp longitudinal length (0 = none)",
       .ref = "Chen et al. eq. 2 (1/10)", .flag = "beta"});
    v("enabled", s.enabled, {.help = "apply the scalp-offset compensation"});
    v("scalp_band_fraction", s.scalp_band_fraction,
      {.min = 0, .min_exclusive = true, .help = "head faces within this fraction of the scalp length of a root are scalp"});
    v("distance", s.distance,
      {.help = "eq. 2's dis: metres (the paper's unit, clamped to [0, 1]) or normalised (by the largest)",
       .ref = "Chen et al. eq. 2 (USC-HairSalon is in metres)"});
  }
  void validate(const std::string& path = "scalp_offset") const;
};

// The scalp's longitudinal length: extent of the roots along z (front-back)
// in the calibrated frame.
double scalp_longitudinal_length(const Strands& calibrated);

// The unit strands of unknown unit are taken to be in for eq. 2: of metres,
// centimetres and millimetres, the first in which the bounding-box diagonal
// is 0.1-3 m (a head of hair), else the one that brings it nearest 0.5 m.
// A known unit is returned as is.
LengthUnit assumed_length_unit(const Strands& strands);

// What compensate_scalp_offset did.
struct ScalpOffsetStats {
  LengthUnit unit = LengthUnit::kUnknown;  // of eq. 2's dis (metres mode)
  bool unit_assumed = false;               // the strands' unit was unknown
  double beta = 0;                         // in strand units
  std::size_t moved_points = 0;            // displaced by more than 0
};

// Moves the points in place. head may be null (the roots stand in for the
// scalp); both inputs in the calibrated frame and the strands' unit.
void compensate_scalp_offset(OrientedPoints& points, const Strands& calibrated,
                             const TriMesh* head, const ScalpOffsetOptions& options = {},
                             ScalpOffsetStats* stats = nullptr);

}  // namespace hairfab
