// hairfab stylize --mesh PROXY --scene DIR -o OUT: multi-view stylization of
// the hair's color and geometry on a proxy mesh (Echevarria et al. 2014,
// stylize/stylize_mesh.h). The scene is a capture folder
// (io/capture_folder.h: sparse/0, images/, masks/), what `hairfab capture`
// writes and what COLMAP writes for real photos.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "hairfab/io/capture_folder.h"
#include "hairfab/io/image_io.h"
#include "hairfab/stylize/contact_sheet.h"
#include "hairfab/stylize/stylize_mesh.h"
#include "hairfab/util/json.h"
#include "option_flags.h"

namespace hairfab::cli {

Command make_stylize_command() {
  struct Opts {
    std::string mesh, scene, masks, output, preview, report, profile = "box", to;
    StylizeMeshOptions settings;
  };
  auto o = std::make_shared<Opts>();
  return {"stylize",
          "Stylize the hair of a proxy mesh from calibrated photos: colors and sculpted wisps "
          "(Echevarria et al. 2014)",
          [o](CLI::App& app) {
            app.add_option("--mesh", o->mesh,
                           "Closed head+hair proxy (ply, obj, stl, 3mf); hair = its PLY hair_mask "
                           "(hairfab printable --merge-head writes it)")
                ->required();
            app.add_option("--scene", o->scene, "Capture folder: sparse/0 (COLMAP text or binary), images/, masks/")
                ->required();
            app.add_option("--masks", o->masks, "Hair masks folder (default: SCENE/masks when it exists)");
            app.add_option("-o,--output", o->output, "Stylized mesh (ply or 3mf carry the colors; obj, stl)")
                ->required();
            app.add_option("--to", o->to, "Output format (default: from the extension)");
            app.add_option("--profile", o->profile,
                           "Wisp profile: box, sine, or a file of profile values over the wisp's width")
                ->capture_default_str();
            app.add_option("--preview", o->preview, "Contact sheet PNG: each view beside the stylized mesh");
            app.add_option("--report", o->report, "Write stage timings, counts, printability and options (JSON)");
            // --iterations --sigma-t --shock-radius --phi --gamma --height --no-geometry --blend
            // --hair-mask-from-views; the rest by --set (gathering.tau=0.05, bands.dog_sigma_px=6).
            bind_option_flags(app, o->settings);
            bind_set_flag(app, o->settings, "stylize");
            return [o] {
              namespace fs = std::filesystem;
              if (const auto p = parse_enum<WispProfile>(o->profile); p && *p != WispProfile::kCurve) {
                o->settings.displacement.profile = *p;
              } else {
                o->settings.displacement.profile = WispProfile::kCurve;
                o->settings.displacement.curve = read_wisp_profile(o->profile);
              }
              const std::optional<io::MeshFormat> format = mesh_format_flag(o->to, "--to");
              TriMesh proxy = io::read_mesh(o->mesh);
              io::CaptureFolderOptions co;
              co.masks_dir = o->masks;
              const io::CaptureFolder capture = io::read_capture_folder(o->scene, co);
              std::vector<Camera> cameras;
              for (const View& v : capture.scene.views) cameras.push_back(v.camera);
              say(o->mesh + ": " + std::to_string(proxy.num_vertices()) + " vertices (" +
                  (proxy.hair_mask.empty() ? std::string("no hair_mask: all of it is hair")
                                           : std::string("hair_mask")) +
                  "); " + o->scene + ": " + std::to_string(cameras.size()) + " views, " +
                  std::to_string(capture.num_masks()) + " masks");
              const StylizeMeshResult result =
                  stylize_mesh(proxy, cameras, capture.images, capture.masks, o->settings);
              const StylizeMeshReport& r = result.report;
              for (const ReportEvent& e : r.run.events)
                if (e.code == "views.no_hair")
                  say("warning: " + capture.scene.views[std::size_t(e.number("view"))].image_name +
                      " sees no hair of the proxy (empty mask or another framing); the other views are used");
              io::write_mesh(result.mesh, o->output, format);
              if (!o->preview.empty()) {
                io::write_linear_image(stylize_contact_sheet(result.mesh, cameras, capture.images), o->preview);
                say("wrote " + o->preview);
              }
              if (!o->report.empty()) write_json_file(to_json(r), o->report);
              const std::int64_t unseen = r.run.counter("unseen_hair_vertices");
              char line[512];
              std::snprintf(line, sizeof line,
                            "wrote %s (%zu vertices, %lld hair; %lld hair vertices unseen; %lld limited; "
                            "max displacement %.2f mm; %s; %.1f s)",
                            o->output.c_str(), result.mesh.num_vertices(),
                            static_cast<long long>(r.run.counter("hair_vertices")), static_cast<long long>(unseen),
                            static_cast<long long>(r.run.counter("limited_vertices")),
                            std::isnan(r.run.metric("max_displacement_mm")) ? 0.0 : r.run.metric("max_displacement_mm"),
                            r.check.printable() ? "printable" : "NOT printable", r.total_seconds);
              say(line);
              if (!r.check.printable()) {
                for (const std::string& p : r.check.problems) say("  " + p);
                return 1;
              }
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
