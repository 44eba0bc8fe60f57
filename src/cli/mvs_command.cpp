// hairfab mvs CAPTURE -o OUT: multi-view hair capture with orientation
// fields (Luo et al. 2012, mvs/reconstruct_hair.h). CAPTURE is a capture
// folder (io/capture_folder.h: sparse/0, images/, masks/), what `hairfab
// capture` writes and what COLMAP writes for real (undistorted) photos.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "command.h"
#include "hairfab/io/image_io.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/mvs/hair_points_ply.h"
#include "hairfab/mvs/mvs_evaluation.h"
#include "hairfab/mvs/reconstruct_hair.h"
#include "hairfab/util/json.h"
#include "option_flags.h"

namespace hairfab::cli {
namespace {

std::vector<int> parse_view_list(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end || v < 0 || v > 1'000'000)
      throw InvalidArgument("--views", "'" + item + "' is not a view index");
    out.push_back(int(v));
  }
  return out;
}

}  // namespace

Command make_mvs_command() {
  struct Opts {
    std::string capture, output, masks, views, depth_range, truth, report, ablate = "none", oracle, head,
        strands_format = "data";
    bool grow = false;
    MvsOptions settings;
  };
  auto o = std::make_shared<Opts>();
  return {"mvs",
          "Hair geometry with 3D orientations from calibrated photos: orientation-field stereo "
          "(Luo et al. 2012)",
          [o](CLI::App& app) {
            app.add_option("capture", o->capture, "Capture folder: sparse/0 (COLMAP text or binary), images/, masks/")
                ->required();
            app.add_option("-o,--output", o->output,
                           "Output folder: orientation/*.exr, depth/*.exr (fused), depth_raw/*.exr, points.ply, mesh.ply (the "
                           "Poisson template of the points fitted to the depth maps)")
                ->required();
            app.add_option("--masks", o->masks, "Hair masks folder (default: CAPTURE/masks)");
            app.add_option("--views", o->views, "Only these views (comma-separated indices; default all)");
            app.add_option("--depth-range", o->depth_range, "NEAR,FAR camera depth of every sweep (default: the masks' visual hull)");
            app.add_option("--truth", o->truth, "Score against this synthetic capture's truth (hairfab capture's folder)");
            app.add_option("--oracle", o->oracle,
                           "Use this capture's truth orientation maps instead of the filter bank (evaluation)");
            app.add_option("--ablate", o->ablate,
                           "none, noagg (no aggregation), norefine, onelevel, notemplate (mesh.ply: the Poisson "
                           "template, not fitted)")
                ->capture_default_str();
            app.add_option("--report", o->report, "Write stage times, counts and metrics (JSON)");
            app.add_flag("--grow-strands", o->grow,
                         "Grow strands from the scalp along the 3D orientation field (needs --head): OUT/strands.FORMAT");
            app.add_option("--head", o->head, "Head mesh in the capture's frame (+y up), for --grow-strands");
            app.add_option("--strands-format", o->strands_format, "Format of OUT/strands.* (data|hair|tfx|bin|ply|obj|npy)")
                ->capture_default_str();
            // --method --scale --labels; the rest by --set (depth.smoothness.lambda=0.5, groups.max_baseline_deg=30).
            bind_option_flags(app, o->settings);
            bind_set_flag(app, o->settings, "mvs");
            return [o] {
              namespace fs = std::filesystem;
              if (o->ablate == "noagg") o->settings.depth.aggregation.enabled = false;
              else if (o->ablate == "norefine") o->settings.depth.refinement.enabled = false;
              else if (o->ablate == "onelevel") o->settings.orientation.levels = 1;
              else if (o->ablate == "notemplate") o->settings.template_fit.enabled = false;
              else if (o->ablate != "none")
                throw InvalidArgument("--ablate", "must be none, noagg, norefine, onelevel or notemplate, got '" +
                                                      o->ablate + "'");
              if (o->grow && o->head.empty())
                throw InvalidArgument("--grow-strands", "needs --head HEAD_MESH (the scalp the strands grow from)");
              if (!o->grow && !o->head.empty())
                throw InvalidArgument("--head", "is only used with --grow-strands");
              const std::optional<io::StrandFormat> strands_format =
                  o->grow ? strand_format_flag(o->strands_format, "--strands-format") : std::nullopt;
              const TriMesh head = o->grow ? io::read_mesh(o->head) : TriMesh();
              if (!o->depth_range.empty()) {
                double near = 0, far = 0;
                char tail = 0;
                if (std::sscanf(o->depth_range.c_str(), "%lf,%lf%c", &near, &far, &tail) != 2)
                  throw InvalidArgument("--depth-range", "expects NEAR,FAR, got '" + o->depth_range + "'");
                if (!(near > 0 && far > near && std::isfinite(far)))
                  throw InvalidArgument("--depth-range", "needs 0 < NEAR < FAR, got '" + o->depth_range + "'");
                o->settings.near = near, o->settings.far = far;
              }
              const MvsInput input = read_mvs_capture(
                  o->capture, o->masks, o->views.empty() ? std::vector<int>{} : parse_view_list(o->views), o->oracle);
              say(o->capture + ": " + std::to_string(input.scene.views.size()) + " views with masks" +
                  (o->oracle.empty() ? "" : " (oracle orientations from " + o->oracle + ")"));
              MvsResult result = reconstruct_hair(input, o->settings, [](const std::string& stage, std::size_t done,
                                                                          std::size_t total) {
                say("mvs: " + stage + " " + std::to_string(done) + "/" + std::to_string(total));
              });
              fs::create_directories(fs::path(o->output) / "orientation");
              fs::create_directories(fs::path(o->output) / "depth");
              fs::create_directories(fs::path(o->output) / "depth_raw");
              for (std::size_t i = 0; i < result.scene.views.size(); ++i) {
                const std::string stem = fs::path(result.scene.views[i].image_name).stem().string();
                io::write_image(result.orientations[i], fs::path(o->output) / "orientation" / (stem + ".exr"));
                if (!result.depths[i].empty()) {
                  io::write_image(result.depths[i], fs::path(o->output) / "depth" / (stem + ".exr"));
                  io::write_image(result.raw_depths[i], fs::path(o->output) / "depth_raw" / (stem + ".exr"));
                }
              }
              write_hair_points(result.points, input.unit, fs::path(o->output) / "points.ply");
              if (!result.mesh.positions.empty())
                io::write_mesh(result.mesh, (fs::path(o->output) / "mesh.ply").string());
              if (o->grow) {
                GrowStrandsReport gr;
                const Strands strands = grow_strands(result.points, head, input.unit, o->settings.strands, &gr);
                const fs::path path = fs::path(o->output) / ("strands." + o->strands_format);
                io::write_strands(strands, path, strands_format);
                result.report.set_counter("strands.grown", std::int64_t(gr.grown));
                result.report.set_counter("strands.seeds", std::int64_t(gr.seeds));
                result.report.set_metric("strands.mean_length", gr.mean_length);
                say("wrote " + path.string() + " (" + std::to_string(strands.num_strands()) + " strands from " +
                    std::to_string(gr.seeds) + " scalp seeds)");
              }
              if (!o->truth.empty()) {
                evaluate_mvs(result, read_mvs_truth(o->truth, input.scene));
                const Report& r = result.report;
                char line[512];
                std::snprintf(line, sizeof line,
                              "truth: depth mean %.2f median %.2f mm (coverage %.0f %%; before fusion %.2f / %.2f mm); points median %.2f mm, "
                              "completeness 5 mm %.0f %%; direction median %.1f deg; 2D within 10 deg %.0f %%; "
                              "mesh depth mean %.2f median %.2f mm (coverage %.0f %%)",
                              r.metric("depth.mean_mm"), r.metric("depth.median_mm"), 100 * r.metric("depth.coverage"),
                              r.metric("depth_raw.mean_mm"), r.metric("depth_raw.median_mm"),
                              r.metric("points.median_mm"), 100 * r.metric("completeness.5mm"),
                              r.metric("direction.median_deg"), 100 * r.metric("orientation.within_10deg"),
                              r.metric("depth_template.mean_mm"), r.metric("depth_template.median_mm"),
                              100 * r.metric("depth_template.coverage"));
                say(line);
              }
              if (!o->report.empty()) write_json_file(to_json(result.report), o->report);
              say("wrote " + o->output + " (" + std::to_string(result.groups.size()) + " depth maps, " +
                  std::to_string(result.points.size()) + " points, " + std::to_string(result.mesh.num_vertices()) +
                  " mesh vertices; " + std::to_string(result.report.total_stage_seconds()) + " s)");
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
