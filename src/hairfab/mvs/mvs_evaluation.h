// `hairfab mvs --truth CAPTURE`: the scores of mvs_metrics.h for a
// reconstruction of a synthetic capture (`hairfab capture` writes the truth
// beside the photos: depth/NAME.exr, orientation/NAME.exr, strands.data),
// written into the run's Report as metrics:
//   depth.mean_mm depth.median_mm depth.coverage (the fused depth maps)
//   depth_raw.mean_mm depth_raw.median_mm depth_raw.coverage (before fusion)
//   points.mean_mm points.median_mm points.p90_mm
//   completeness.2mm completeness.5mm
//   direction.mean_deg direction.median_deg
//   orientation.within_10deg orientation.median_deg (the 2D fields)
//   pr.D_A.precision / .recall / .f1 for (D, A) = (2, 20), (3, 30), (4, 40)
// and, when the result has a mesh (Luo sec. 4's "final geometry"), the mesh
// scored like the depth maps: its depth rendered into each reference
// (template_fit.h's render_mesh_depth) against the truth there, its
// vertices' distance to the truth strands, and the truth surface's distance
// to it:
//   depth_template.mean_mm .median_mm .coverage          the output mesh
//   template.mean_mm .median_mm .p90_mm                  (the fitted template,
//   template.completeness.2mm .5mm                        or the Poisson one
//                                                         without the fit)
//   depth_poisson.* poisson.*                            the same of the Poisson
//                                                         template, when the fit ran
#pragma once

#include <filesystem>
#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/core/strands.h"
#include "hairfab/mvs/reconstruct_hair.h"

namespace hairfab {

struct MvsTruth {
  std::vector<Image> depths;        // per view, full size
  std::vector<Image> orientations;  // per view, full size
  Strands strands;
  double mm_per_unit = 10;
};

// Reads the truth of every view of `scene` (by image name stem). Throws
// IoError naming a missing file, InvalidArgument when the strands have no
// unit and `mm_per_unit` is not given (> 0).
MvsTruth read_mvs_truth(const std::filesystem::path& capture_dir, const Scene& scene, double mm_per_unit = 0);

// Adds the metrics above to result.report.
void evaluate_mvs(MvsResult& result, const MvsTruth& truth);

}  // namespace hairfab
