#include "hairfab/mvs/mvs_evaluation.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "hairfab/io/image_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/mvs/mvs_metrics.h"
#include "hairfab/mvs/template_fit.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

// The metrics of a mesh (header), keys `depth_NAME.*` and `NAME.*`.
void score_mesh(Report& report, const std::string& name, const TriMesh& mesh, const std::vector<Camera>& cameras,
                const std::vector<Image>& truth_depths, const StrandDistance& strands,
                const std::vector<OrientedSample>& surface, double mm_per_unit) {
  const RayCaster caster(mesh);
  std::vector<double> errors;
  std::size_t truth_pixels = 0, covered = 0;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const auto [t, c] = depth_errors(render_mesh_depth(caster, cameras[k]), truth_depths[k], mm_per_unit, errors);
    truth_pixels += t, covered += c;
  }
  const ErrorSummary depth = summarize_errors(std::move(errors));
  report.set_metric("depth_" + name + ".mean_mm", depth.mean);
  report.set_metric("depth_" + name + ".median_mm", depth.median);
  report.set_metric("depth_" + name + ".coverage", truth_pixels ? double(covered) / double(truth_pixels) : 0.0);
  std::vector<double> vertex(mesh.num_vertices());
  parallel_for(0, vertex.size(), [&](std::size_t i) { vertex[i] = strands.distance(mesh.positions[i]) * mm_per_unit; });
  const ErrorSummary v = summarize_errors(std::move(vertex));
  report.set_metric(name + ".mean_mm", v.mean);
  report.set_metric(name + ".median_mm", v.median);
  report.set_metric(name + ".p90_mm", v.p90);
  const MeshDistance distance(mesh);
  std::vector<unsigned char> within2(surface.size()), within5(surface.size());
  parallel_for(0, surface.size(), [&](std::size_t i) {
    const auto c = distance.closest_within(surface[i].position, float(5 / mm_per_unit));
    within5[i] = c.has_value();
    within2[i] = c && c->distance * mm_per_unit <= 2;
  });
  const double count = std::max<std::size_t>(1, surface.size());
  report.set_metric(name + ".completeness.2mm", double(std::count(within2.begin(), within2.end(), 1)) / count);
  report.set_metric(name + ".completeness.5mm", double(std::count(within5.begin(), within5.end(), 1)) / count);
}

}  // namespace

MvsTruth read_mvs_truth(const std::filesystem::path& dir, const Scene& scene, double mm_per_unit) {
  MvsTruth truth;
  for (const auto& v : scene.views) {
    const std::string stem = std::filesystem::path(v.image_name).stem().string();
    truth.depths.push_back(io::read_image(dir / "depth" / (stem + ".exr")));
    truth.orientations.push_back(io::read_image(dir / "orientation" / (stem + ".exr")));
    if (truth.depths.back().width != v.camera.width || truth.depths.back().height != v.camera.height)
      throw InvalidArgument("truth", "depth/" + stem + ".exr is not the size of its camera");
  }
  truth.strands = io::read_strands(dir / "strands.data");
  const double unit_mm = millimeters_per(truth.strands.unit);
  truth.mm_per_unit = mm_per_unit > 0 ? mm_per_unit : unit_mm > 0 ? unit_mm : 10.0;  // capture's hair: cm
  return truth;
}

void evaluate_mvs(MvsResult& result, const MvsTruth& truth) {
  Report& report = result.report;
  const std::size_t n = result.scene.views.size();
  std::vector<double> errors, raw_errors, angles;
  std::size_t truth_pixels = 0, covered = 0, raw_covered = 0;
  std::vector<Camera> ref_cameras;
  std::vector<Image> ref_truth;
  for (std::size_t i = 0; i < n; ++i) {
    const Camera& c = result.scene.views[i].camera;
    // Truth at working size: nearest-sample (depth must not be averaged
    // across the hair's edge with the background's 0).
    auto at_size = [&](const Image& full) {
      if (full.width == c.width && full.height == c.height) return full;
      Image out(c.width, c.height, full.channels, 0.f);
      for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x) {
          const int sx = std::min(full.width - 1, int((x + 0.5) * full.width / c.width));
          const int sy = std::min(full.height - 1, int((y + 0.5) * full.height / c.height));
          for (int k = 0; k < full.channels; ++k) out.at(x, y, k) = full.at(sx, sy, k);
        }
      return out;
    };
    const Image orient = at_size(truth.orientations[i]);
    const auto e = orientation_errors_deg(result.orientations[i], orient);
    angles.insert(angles.end(), e.begin(), e.end());
    if (result.depths[i].empty()) continue;
    Image td = at_size(truth.depths[i]);
    const auto [t, cov] = depth_errors(result.depths[i], td, truth.mm_per_unit, errors);
    truth_pixels += t, covered += cov;
    if (i < result.raw_depths.size() && !result.raw_depths[i].empty())
      raw_covered += depth_errors(result.raw_depths[i], td, truth.mm_per_unit, raw_errors).second;
    ref_cameras.push_back(c);
    ref_truth.push_back(std::move(td));
  }
  const ErrorSummary depth = summarize_errors(errors);
  report.set_metric("depth.mean_mm", depth.mean);
  report.set_metric("depth.median_mm", depth.median);
  report.set_metric("depth.coverage", truth_pixels ? double(covered) / double(truth_pixels) : 0.0);
  const ErrorSummary raw = summarize_errors(raw_errors);
  report.set_metric("depth_raw.mean_mm", raw.mean);
  report.set_metric("depth_raw.median_mm", raw.median);
  report.set_metric("depth_raw.coverage", truth_pixels ? double(raw_covered) / double(truth_pixels) : 0.0);
  const ErrorSummary orient = summarize_errors(angles);
  std::size_t within = 0;
  for (double a : angles) within += a <= 10;
  report.set_metric("orientation.median_deg", orient.median);
  report.set_metric("orientation.within_10deg", angles.empty() ? 0.0 : double(within) / double(angles.size()));

  const StrandDistance strands(truth.strands);
  const auto surface = truth_surface(ref_cameras, ref_truth, strands, 2);
  const PointScores s = score_points(result.points, strands, surface, truth.mm_per_unit);
  report.set_metric("points.mean_mm", s.distance_mm.mean);
  report.set_metric("points.median_mm", s.distance_mm.median);
  report.set_metric("points.p90_mm", s.distance_mm.p90);
  report.set_metric("completeness.2mm", s.completeness_2mm);
  report.set_metric("completeness.5mm", s.completeness_5mm);
  report.set_metric("direction.mean_deg", s.angle_deg.mean);
  report.set_metric("direction.median_deg", s.angle_deg.median);
  for (const auto& pr : s.pr) {
    char key[64];
    std::snprintf(key, sizeof key, "pr.%g_%g", pr.distance_mm, pr.angle_deg);
    report.set_metric(std::string(key) + ".precision", pr.precision);
    report.set_metric(std::string(key) + ".recall", pr.recall);
    report.set_metric(std::string(key) + ".f1", pr.f1);
  }
  if (!result.mesh.faces.empty())
    score_mesh(report, "template", result.mesh, ref_cameras, ref_truth, strands, surface, truth.mm_per_unit);
  if (!result.poisson.faces.empty())
    score_mesh(report, "poisson", result.poisson, ref_cameras, ref_truth, strands, surface, truth.mm_per_unit);
}

}  // namespace hairfab
