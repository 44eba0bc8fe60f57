// Scoring a reconstruction against a synthetic capture's truth (issue 12's
// evaluation; lengths in mm through the strands' unit):
//   depth        Luo et al. 2012 sec. 6's protocol: each reference's depth
//                map against the truth depth of the same view, where both
//                have hair: mean and median |error|; coverage = the truth
//                hair pixels that got a depth.
//   points       distance of each reconstructed point to the nearest truth
//                strand polyline (mean, median, 90th percentile) and the
//                angle of its 3D direction to that strand's tangent;
//   completeness the truth surface (the truth depth maps of the references
//                lifted to 3D: the hair a camera sees, which is what stereo
//                can reconstruct) within 2 and 5 mm of a reconstructed point;
//   P / R / F1   of oriented points at (2 mm, 20 deg), (3 mm, 30 deg),
//                (4 mm, 40 deg), the protocol of NeuralHaircut (Sklyarova et
//                al. 2023) and GaussianHaircut (Zakharov et al. 2024): a
//                reconstructed point is correct when a truth surface point
//                lies within the distance with a tangent within the angle;
//                a truth surface point is recalled the same way.
//   orientation  the 2D fields against the capture's truth orientation maps:
//                the share of pixels (truth confidence > 0.5) within 10 deg.
#pragma once

#include <array>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/strands.h"
#include "hairfab/mvs/depth_fusion.h"

namespace hairfab {

struct ErrorSummary {
  double mean = 0, median = 0, p90 = 0;
  std::size_t count = 0;
};
ErrorSummary summarize_errors(std::vector<double> errors);

// |estimate - truth| over the pixels where both are > 0, appended to
// `errors` (in the images' unit times `scale`); returns (truth pixels,
// covered truth pixels). Sizes must match.
std::pair<std::size_t, std::size_t> depth_errors(const Image& estimate, const Image& truth, double scale,
                                                 std::vector<double>& errors);

// Angles (deg) between two (angle, confidence, valid) fields where the truth
// has confidence > min_truth_confidence and the estimate is valid.
std::vector<double> orientation_errors_deg(const Image& estimate, const Image& truth, double min_truth_confidence = 0.5);

struct OrientedSample {
  Eigen::Vector3f position, tangent;
};

// The truth strands as a point set for nearest-polyline queries.
class StrandDistance {
 public:
  explicit StrandDistance(const Strands& strands);
  ~StrandDistance();
  StrandDistance(const StrandDistance&) = delete;
  StrandDistance& operator=(const StrandDistance&) = delete;
  // Distance from p to the nearest strand segment and that segment's unit tangent.
  double distance(const Eigen::Vector3f& p, Eigen::Vector3f* tangent = nullptr) const;

 private:
  struct Impl;
  Impl* impl_;
};

struct PrecisionRecall {
  double distance_mm = 0, angle_deg = 0, precision = 0, recall = 0, f1 = 0;
};

struct PointScores {
  ErrorSummary distance_mm;       // points to strands
  ErrorSummary angle_deg;         // directions to strand tangents
  double completeness_2mm = 0, completeness_5mm = 0;
  std::vector<PrecisionRecall> pr;  // the three thresholds above
};

// Truth surface samples: each truth depth map (per reference) lifted with
// its camera, tangents from the nearest strand; every `stride`-th pixel.
std::vector<OrientedSample> truth_surface(const std::vector<Camera>& cameras, const std::vector<Image>& truth_depths,
                                          const StrandDistance& strands, int stride = 2);

PointScores score_points(const std::vector<HairPoint>& points, const StrandDistance& strands,
                         const std::vector<OrientedSample>& surface, double mm_per_unit);

}  // namespace hairfab
