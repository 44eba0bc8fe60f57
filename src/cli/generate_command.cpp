// hairfab generate: procedural hairstyles on the built-in parametric head or
// a given head mesh (the project's embedded default data), and
// hairfab demo: the main job on that data, written into demo_out/.
#include <cstdio>

#include "command.h"
#include "hairfab/mvs/grow_strands.h"
#include "hairfab/mvs/hair_points_ply.h"
#include "hairfab/mvs/mvs_evaluation.h"
#include "hairfab/mvs/reconstruct_hair.h"
#include "hairfab/io/dir_field.h"
#include "hairfab/io/capture_folder.h"
#include "hairfab/io/image_io.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/render/capture_rig.h"
#include "hairfab/render/framing.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/mesh_renderer.h"
#include "hairfab/render/synthetic_capture.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/strands/strand_stats.h"
#include "hairfab/strands/subsample.h"
#include "hairfab/strands/tubify.h"
#include "hairfab/stylize/contact_sheet.h"
#include "hairfab/stylize/stylize_mesh.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/json.h"
#include "hairfab/util/timer.h"
#include "option_flags.h"

namespace hairfab::cli {
namespace {

// What `hairfab generate` and `demo` set: the hairstyle and the built-in
// head it grows on (whose mesh --head-out writes). --set takes their dotted
// paths (hairstyle.length=30, parametric_head.hairline_front_deg=20).
struct GenerateSettings {
  HairstyleOptions hairstyle;
  ParametricHeadOptions parametric_head;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("hairstyle", s.hairstyle);
    v("parametric_head", s.parametric_head);
  }
};

// The demo's hairstyle is wavy (so --help shows that default).
struct DemoSettings : GenerateSettings {
  DemoSettings() { hairstyle.style = HairStyle::kWavy; }
};

template <class Settings>
struct GenerateFlags {
  Settings settings;
  std::string head_in, head_out;

  void add(CLI::App& app, const std::string& command) {
    bind_option_flags(app, settings);
    bind_set_flag(app, settings, command);
    app.add_option("--head", head_in, "Grow on this head mesh instead of the built-in head");
    app.add_option("--head-out", head_out, "Also write the head mesh here (ply|obj|stl|3mf)");
  }

  // Generates on the requested head; fills `head_mesh` with the head.
  Strands generate(TriMesh& head_mesh) const {
    settings.hairstyle.validate();  // before the (costlier) head set-up
    if (!head_in.empty()) {
      head_mesh = io::read_mesh(head_in);
      return generate_hairstyle(settings.hairstyle, head_mesh);
    }
    const ParametricHead head(settings.parametric_head);
    head_mesh = head.mesh();
    return generate_hairstyle(settings.hairstyle, head);
  }
};

}  // namespace

Command make_generate_command() {
  struct Opts {
    GenerateFlags<GenerateSettings> gen;
    StrandOutput out;
  };
  auto o = std::make_shared<Opts>();
  return {"generate", "Grow a procedural hairstyle (cm, +y up, +z front)", [o](CLI::App& app) {
            o->out.add(app);
            o->gen.add(app, "generate");
            return [o] {
              Timer t;
              TriMesh head;
              Strands s = o->gen.generate(head);
              say("generated " + std::to_string(s.num_strands()) + " strands in " +
                  std::to_string(t.seconds()) + " s");
              o->out.write(s);
              if (!o->gen.head_out.empty()) {
                io::write_mesh(head, o->gen.head_out);
                say("wrote " + o->gen.head_out);
              }
              return 0;
            };
          }};
}

Command make_demo_command() {
  struct Opts {
    GenerateFlags<DemoSettings> gen;
    std::string out_dir = "demo_out";
    std::size_t tube_strands = 400;
  };
  auto o = std::make_shared<Opts>();
  return {"demo", "Generate a hairstyle, write it in every format, as a printable mesh and as pictures into "
          "demo_out/",
          [o](CLI::App& app) {
            app.add_option("-o,--output", o->out_dir, "Output folder")->capture_default_str();
            app.add_option("--tube-strands", o->tube_strands,
                           "Strands turned into the tube mesh preview")
                ->capture_default_str();
            o->gen.add(app, "demo");
            return [o] {
              namespace fs = std::filesystem;
              fs::create_directories(o->out_dir);
              const fs::path dir = o->out_dir;
              Timer t;
              TriMesh head;
              Strands s = o->gen.generate(head);
              std::printf("generated %zu strands x %zu points (%s) in %.2f s\n", s.num_strands(),
                          o->gen.settings.hairstyle.points_per_strand,
                          std::string(hair_style_name(o->gen.settings.hairstyle.style)).c_str(),
                          t.seconds());
              for (io::StrandFormat f : io::all_strand_formats()) {
                fs::path p = dir / ("hair." + std::string(io::strand_format_name(f)));
                io::write_strands(s, p, f);
                std::printf("  %-22s %8.1f KiB\n", p.filename().c_str(),
                            fs::file_size(p) / 1024.0);
              }
              io::write_mesh(head, dir / "head.obj");
              io::write_mesh(head, dir / "head.ply");
              std::printf("  %-22s %zu vertices, %zu faces\n", "head.obj / head.ply",
                          head.num_vertices(), head.num_faces());
              SubsampleOptions sub;
              sub.count = std::min(o->tube_strands, s.num_strands());
              Strands few = subsample(s, sub);
              TriMesh tubes = tubify(few, {.radius = 0.05f});
              io::write_mesh(tubes, dir / "tubes.stl");
              std::printf("  %-22s %zu strands as tubes, %zu faces\n", "tubes.stl",
                          few.num_strands(), tubes.num_faces());
              // The main job: the printable hair mesh (Chen et al.) with its
              // direction field and report.
              PrintableReport report;
              const TriMesh printable = make_printable(s, &head, PrintableOptions{}, &report);
              io::write_mesh(printable, dir / "hair_printable.stl");
              io::write_mesh(printable, dir / "hair_printable.ply");  // with the direction field
              io::write_direction_field(printable.directions, dir / "hair_printable.dir");
              write_json_file(to_json(report), dir / "hair_printable_report.json");
              std::printf("  %-22s %zu faces, printable (chen, %.1f s; strand-surface distance std %.3g %s)\n",
                          "hair_printable.stl/ply", printable.num_faces(), report.total_seconds,
                          report.fidelity ? report.fidelity->std_distance : 0.0,
                          std::string(unit_name(s.unit)).c_str());
              // Pictures: the hairstyle path-traced on its head under a flash
              // (Bonneel et al.'s Marschner fibres), and the printable mesh
              // with the head.
              {
                const Timer render_timer;
                const HairScene scene(s, &head);  // Bonneel et al.'s fibre radius
                const auto [lo, hi] = scene.bounds();
                const Eigen::Vector3d three_quarter(0.6, 0.25, 1.0);
                const Camera camera =
                    frame_box(lo.cast<double>(), hi.cast<double>(), three_quarter, 480, 480);
                HairRenderOptions ho;
                ho.samples_per_pixel = 8;
                ho.max_bounces = 8;
                ho.background = Rgb(0.8f, 0.8f, 0.8f);
                io::write_linear_image(render_hair_path(scene, camera, ho).color,
                                   dir / "hair_render.png");
                TriMesh preview = printable;
                preview.colors.assign(preview.num_vertices(), Eigen::Vector3f(0.45f, 0.3f, 0.18f));
                TriMesh skin = head;
                skin.colors.assign(skin.num_vertices(), Eigen::Vector3f(0.75f, 0.55f, 0.45f));
                preview.append(skin);
                io::write_linear_image(render_mesh(preview, camera), dir / "hair_printable_preview.png");
                std::printf("  %-22s path-traced hair, printable mesh preview (%.1f s)\n",
                            "hair_render.png, hair_printable_preview.png", render_timer.seconds());
              }
              // The whole chain of the stylization pipeline (Echevarria et
              // al. 2014): a ring8 capture of the hairstyle (written and read
              // back as a capture folder), the proxy (alpha wrap united with
              // the head, hair_mask from the union), and the stylized,
              // colored, printable figurine mesh with its contact sheet.
              {
                const Timer stylize_timer;
                const HairScene scene(s, &head);
                const auto [lo, hi] = scene.bounds();
                CaptureRigOptions rig_options;
                rig_options.width = 480, rig_options.height = 320;
                const Scene rig = make_capture_rig(CaptureRig::kRing8, lo.cast<double>(), hi.cast<double>(), rig_options);
                write_synthetic_capture(scene, s, &head, rig, SyntheticCaptureOptions{}, dir / "capture");
                const io::CaptureFolder capture = io::read_capture_folder(dir / "capture");
                PrintableOptions proxy_options;
                proxy_options.method = PrintableMethod::kWrap;
                proxy_options.merge_head = true;
                proxy_options.measure = false;
                const TriMesh proxy = make_printable(s, &head, proxy_options);
                io::write_mesh(proxy, dir / "proxy.ply");
                std::vector<Camera> cameras;
                for (const View& v : capture.scene.views) cameras.push_back(v.camera);
                const StylizeMeshResult styl = stylize_mesh(proxy, cameras, capture.images, capture.masks);
                io::write_mesh(styl.mesh, dir / "hair_stylized.ply");
                io::write_mesh(styl.mesh, dir / "hair_stylized.3mf");
                io::write_linear_image(stylize_contact_sheet(styl.mesh, cameras, capture.images, {.max_views = 4}),
                                       dir / "hair_stylized_preview.png");
                write_json_file(to_json(styl.report), dir / "hair_stylized_report.json");
                std::printf("  %-22s capture (8 views), proxy, stylized %s figurine (%zu vertices, %.1f s)\n",
                            "hair_stylized.ply/3mf", styl.report.check.printable() ? "printable" : "NOT printable",
                            styl.mesh.num_vertices(), stylize_timer.seconds());
                if (!styl.report.check.printable()) throw InvalidData("demo: the stylized mesh is not printable");
              }
              // Multi-view hair capture (Luo et al. 2012): a tpose32 capture
              // of the same hairstyle, orientation-field stereo, strands grown
              // from the scalp along the reconstructed 3D orientations, and
              // the printable mesh of those strands with its preview: the
              // chain photos -> hair geometry -> printable.
              {
                const Timer mvs_timer;
                const HairScene scene(s, &head);
                const auto [lo, hi] = scene.bounds();
                CaptureRigOptions rig_options;
                rig_options.width = 324, rig_options.height = 216;
                const Scene rig =
                    make_capture_rig(CaptureRig::kTPose32, lo.cast<double>(), hi.cast<double>(), rig_options);
                SyntheticCaptureOptions capture_options;
                capture_options.render.samples_per_pixel = 2;
                write_synthetic_capture(scene, s, &head, rig, capture_options, dir / "capture_tpose32");
                MvsOptions mvs_options;
                mvs_options.depth.labels = 64;
                const MvsInput input = read_mvs_capture(dir / "capture_tpose32");
                MvsResult mvs = reconstruct_hair(input, mvs_options);
                const Strands grown = grow_strands(mvs.points, head, input.unit, mvs_options.strands);
                evaluate_mvs(mvs, read_mvs_truth(dir / "capture_tpose32", input.scene));
                write_hair_points(mvs.points, input.unit, dir / "mvs_points.ply");
                if (!mvs.mesh.positions.empty()) io::write_mesh(mvs.mesh, dir / "mvs_mesh.ply");
                io::write_strands(grown, dir / "mvs_strands.data");
                write_json_file(to_json(mvs.report), dir / "mvs_report.json");
                PrintableOptions grown_options;
                grown_options.measure = false;
                const TriMesh grown_mesh = make_printable(grown, &head, grown_options);
                io::write_mesh(grown_mesh, dir / "mvs_printable.stl");
                const HairScene grown_scene(grown, &head);
                const Camera camera = frame_box(lo.cast<double>(), hi.cast<double>(),
                                                Eigen::Vector3d(0.6, 0.25, 1.0), 480, 480);
                TriMesh preview = grown_mesh;
                preview.colors.assign(preview.num_vertices(), Eigen::Vector3f(0.45f, 0.3f, 0.18f));
                TriMesh skin = head;
                skin.colors.assign(skin.num_vertices(), Eigen::Vector3f(0.75f, 0.55f, 0.45f));
                preview.append(skin);
                io::write_linear_image(render_mesh(preview, camera), dir / "mvs_printable_preview.png");
                std::printf("  %-22s capture (32 views), %zu oriented points (median %.1f mm from the strands), "
                            "%zu grown strands, printable mesh (%.1f s)\n",
                            "mvs_*.ply/data/stl", mvs.points.size(), mvs.report.metric("points.median_mm"),
                            grown.num_strands(), mvs_timer.seconds());
              }
              StrandStats stats = compute_strand_stats(s);
              std::string table = format_strand_stats(stats, s.unit);
              write_bytes_atomically(dir / "stats.txt", table);
              Json j;
              for (const auto& [name, value] : strand_stats_fields(stats)) j[name] = value;
              write_json_file(j, dir / "stats.json");
              std::printf("%s", table.c_str());
              std::printf("wrote %s/ in %.2f s\n", o->out_dir.c_str(), t.seconds());
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
