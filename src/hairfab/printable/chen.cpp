// Chen et al. section 4 pipeline; see chen.h.
#include "hairfab/printable/chen.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/strands/filter.h"
#include "hairfab/strands/quickbundles.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

TriMesh rotate_mesh(const TriMesh& mesh, const Eigen::Matrix3f& rotation) {
  TriMesh out = mesh;
  for (Vec3f& p : out.positions) p = rotation * p;
  for (Vec3f& n : out.normals) n = rotation * n;
  for (Vec3f& d : out.directions) d = rotation * d;
  return out;
}

}  // namespace

void ChenOptions::validate(const std::string& path) const {
  validate_fields(*this, path);
  if (filter_clusters > 0 && filter_feature_points < 2)
    throw InvalidArgument(path + ".filter_feature_points",
                          "must be >= 2 when filtering (filter_clusters > 0), got " +
                              std::to_string(filter_feature_points),
                          InvalidArgument::kSentence);
  calibration.validate(path + ".calibration");
  poisson.validate(path + ".poisson");
}

Strands chen_filter_strands(const Strands& strands, const ChenOptions& options) {
  // Section 4.1, strand filtering: QuickBundles with C clusters, then eq. 1.
  // With fewer than ~2C strands most clusters hold one or two strands and
  // the filter's threshold sigma N / C falls below one strand: it would
  // keep everything at the cost of a clustering, or drop real hair.
  const std::size_t c = options.filter_clusters;
  if (c == 0 || strands.num_strands() < 2 * c) return strands;
  QuickBundlesCountOptions qo;
  qo.num_feature_points = options.filter_feature_points;
  const QuickBundlesResult qb = quickbundles_with_count(strands, c, qo);
  std::size_t dropped = 0;
  Strands kept = filter_small_bundles(strands, qb, options.filter_sigma, &dropped);
  log_debug("chen: filter kept ", kept.num_strands(), " strands, dropped ", dropped, " in ",
            qb.num_clusters(), " clusters");
  return kept;
}

TriMesh reconstruct_chen(const Strands& input, const TriMesh* head, const ChenOptions& options,
                         ChenStats* stats, Report* run) {
  options.validate();
  if (input.empty()) throw InvalidData("strands: the hairstyle has no strands");
  // Only the geometry matters here (attributes are not used), so no full
  // Strands::validate().
  for (std::size_t i = 0; i < input.points.size(); ++i)
    if (!input.points[i].allFinite())
      throw InvalidData("strands: point " + std::to_string(i) + " is not finite (NaN or Inf)");
  if (head) head->validate();
  ChenStats local;
  ChenStats& st = stats ? *stats : local;
  st = ChenStats{};
  st.input_strands = input.num_strands();

  const std::vector<bool> keep = strands_with_extent(input);
  const std::size_t degenerate = std::count(keep.begin(), keep.end(), false);
  Strands strands = degenerate ? input.select(keep) : input;
  // Calibration needs 4 roots, an alpha shape 4 points off a plane.
  if (strands.num_strands() < 4)
    throw InvalidData("strands: Chen et al.'s reconstruction needs at least 4 strands with two "
                      "distinct points, got " +
                      std::to_string(strands.num_strands()) + " of " +
                      std::to_string(input.num_strands()) + " (" + std::to_string(degenerate) +
                      " have no extent)");

  {
    ScopedStage stage(run, "filter");
    strands = chen_filter_strands(strands, options);
    st.filtered_strands = strands.num_strands();
  }
  if (strands.num_strands() < 4)
    throw InvalidData("strands: strand filtering left " + std::to_string(strands.num_strands()) +
                      " strands; lower filter_sigma or filter_clusters");

  // Algorithm 1 line 2: canonical frame (+y up, +z front).
  std::optional<TriMesh> calibrated_head;
  {
    ScopedStage stage(run, "calibrate");
    st.calibration = calibrate(strands, options.calibration);
    strands = rotate_strands(strands, st.calibration.rotation);
    if (head) calibrated_head = rotate_mesh(*head, st.calibration.rotation);
  }

  OrientedPoints points;
  {
    ScopedStage stage(run, "contour");
    ContourResult contour = extract_contour_points(strands, options.contour);
    log_debug("chen: ", contour.contour.size(), " contour points of ", contour.candidate_points,
              " (|B_i| = ", contour.boundary_points[0], ", ", contour.boundary_points[1], ", ",
              contour.boundary_points[2], ")");
    points = std::move(contour.contour);
    st.contour_points = points.size();
  }
  {
    ScopedStage stage(run, "scalp_offset");
    ScalpOffsetStats offset;
    compensate_scalp_offset(points, strands, calibrated_head ? &*calibrated_head : nullptr,
                            options.scalp_offset, &offset);
    st.scalp_offset_unit = unit_name(offset.unit);
    st.scalp_offset_moved = offset.moved_points;
    if (offset.unit_assumed && options.scalp_offset.distance == ScalpDistance::kMetres) {
      log_warning("chen: the strands' unit is unknown; eq. 2 (scalp offset) takes them to be in ",
                  unit_name(offset.unit), " (the unit that makes the hairstyle head-sized); ",
                  "set the unit in the file, or --set chen.scalp_offset.distance=normalised");
      if (run) run->add_event("scalp_offset.assumed_unit", {{"unit", std::string(unit_name(offset.unit))}});
    }
  }
  TriMesh mesh;
  {
    ScopedStage stage(run, "poisson");
    mesh = screened_poisson(points, input.unit, options.poisson);
  }
  // Back to the input's frame (a rotation keeps the faces outward).
  return rotate_mesh(mesh, st.calibration.rotation.transpose());
}

}  // namespace hairfab
