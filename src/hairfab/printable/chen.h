// Chen et al., "3D printed hair modeling from strand-level hairstyles"
// (section 4): strand filtering (QuickBundles with cutoff C, eq. 1),
// calibration, contour points (Algorithm 1), scalp-offset compensation
// (eq. 2) and screened Poisson reconstruction. Remeshing, repair, the
// direction field and the printability check are the shared tail of every
// method (make_printable.h).
#pragma once

#include <cstddef>
#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/printable/calibration.h"
#include "hairfab/printable/contour_points.h"
#include "hairfab/geometry/poisson.h"
#include "hairfab/printable/scalp_offset.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/report.h"

namespace hairfab {

struct ChenOptions {
  // Strand filtering (section 4.1): QuickBundles with K feature points and
  // cutoff C clusters, then clusters with W_c <= sigma * N / C are dropped.
  std::size_t filter_feature_points = 5;  // K = 5
  std::size_t filter_clusters = 400;      // C = 400 (for ~10k strands); 0 = no filtering
  double filter_sigma = 0.2;              // sigma = 0.2
  CalibrationOptions calibration;
  ContourOptions contour;
  ScalpOffsetOptions scalp_offset;
  PoissonOptions poisson;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("filter_feature_points", s.filter_feature_points,
      {.help = "QuickBundles feature points K per strand (>= 2 when filtering)", .ref = "Chen et al. sec. 4.1: K = 5"});
    v("filter_clusters", s.filter_clusters,
      {.help = "QuickBundles clusters C of the strand filter (0 = no filtering)",
       .ref = "Chen et al. sec. 4.1: C = 400 for ~10k strands"});
    v("filter_sigma", s.filter_sigma,
      {.min = 0, .help = "drop clusters with W_c <= sigma N / C", .ref = "Chen et al. eq. 1: sigma = 0.2"});
    v("calibration", s.calibration);
    v("contour", s.contour);
    v("scalp_offset", s.scalp_offset);
    v("poisson", s.poisson);
  }
  // The fields (nested ones included), and K >= 2 when filtering.
  void validate(const std::string& path = "chen") const;
};

// What reconstruct_chen did (PrintableReport::chen).
struct ChenStats {
  std::size_t input_strands = 0;
  std::size_t filtered_strands = 0;  // kept by eq. 1
  std::size_t contour_points = 0;
  Calibration calibration;
  std::string scalp_offset_unit;         // of eq. 2's dis ("m", ...; assumed when the strands' is unknown)
  std::size_t scalp_offset_moved = 0;    // contour points eq. 2 displaced

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("input_strands", s.input_strands);
    v("filtered_strands", s.filtered_strands);
    v("contour_points", s.contour_points);
    v("calibration_up", s.calibration.up);
    v("calibration_front", s.calibration.front);
    v("calibration_detected", s.calibration.detected);
    v("scalp_offset_unit", s.scalp_offset_unit);
    v("scalp_offset_moved", s.scalp_offset_moved);
  }
};

// Section 4.1's strand filter: QuickBundles with filter_clusters clusters
// of filter_feature_points points, then eq. 1 drops the clusters with
// W_c <= sigma N / C (flyaways). Hairstyles of fewer than 2 C strands are
// returned whole (most clusters would hold one or two strands). The
// strands as given (no calibration needed: the clustering is rotation
// invariant).
Strands chen_filter_strands(const Strands& strands, const ChenOptions& options);

// Poisson surface of the hairstyle, in the input's frame and unit (the
// calibration is undone), closed but not yet remeshed or repaired. head: the
// head mesh in the strands' frame and unit, or null. Stage times (filter,
// calibrate, contour, scalp_offset, poisson) are appended to run->stages.
// Throws InvalidArgument for bad options and InvalidData
// for unusable strands (empty, all degenerate, NaN).
TriMesh reconstruct_chen(const Strands& strands, const TriMesh* head, const ChenOptions& options,
                         ChenStats* stats = nullptr, Report* run = nullptr);

}  // namespace hairfab
