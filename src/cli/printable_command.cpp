// hairfab printable: strands -> printable hair mesh (Chen et al. and the
// methods compared with it), one file or a whole database (--batch).
// hairfab compare: the fidelity metrics of any mesh against strands.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "command.h"
#include "hairfab/io/dir_field.h"
#include "hairfab/printable/make_printable.h"
#include "report_json.h"

namespace hairfab::cli {

namespace fs = std::filesystem;

namespace {

void write_json(const nlohmann::ordered_json& j, const fs::path& path) {
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw IoError(path.string(), "cannot write the report");
}

struct PrintableFlags {
  std::string input, output, from, to, method = "chen", head, report, batch;
  std::string height = "200mm", min_wall = "0.8mm", alpha, offset, edge;
  std::string up, front;
  std::size_t faces = 0;
  int poisson_depth = 0, poisson_threads = -1, remesh_iterations = 0;
  double beta = -1;
  double max_thin = -1;
  bool merge_head = false, no_remesh = false, dir = false, ascii = false, no_thickness = false;

  PrintableOptions options() const {
    PrintableOptions o;
    const auto m = parse_method(method);
    if (!m) throw UsageError("--method: unknown method '" + method + "' (chen, wrap, voxel or sdf)");
    o.method = *m;
    o.print_height_mm = parse_length_mm(height, "--height");
    o.min_wall_mm = parse_length_mm(min_wall, "--min-wall");
    o.check_thickness = !no_thickness;
    if (max_thin >= 0) {
      if (max_thin > 1) throw UsageError("--max-thin: must be a fraction in [0, 1]");
      o.max_thin_fraction = max_thin;
    }
    // The wrap's offset follows the minimum wall (0.7 x, see WrapOptions):
    // a lone strand's tube is then at least one printable wall thick.
    o.wrap.offset_mm = offset.empty() ? 0.7 * o.min_wall_mm : parse_length_mm(offset, "--offset");
    if (!alpha.empty()) o.wrap.alpha_mm = parse_length_mm(alpha, "--alpha");
    if (faces > 0 && !edge.empty()) throw UsageError("give --faces or --edge, not both");
    if (faces > 0) {
      if (faces < 100 || faces > 10'000'000) throw UsageError("--faces: must be in [100, 10000000]");
      o.remeshing.target_faces = faces;
    }
    if (!edge.empty()) o.remesh_edge_mm = parse_length_mm(edge, "--edge");
    o.remesh = !no_remesh;
    if (poisson_depth != 0) o.chen.poisson.depth = poisson_depth;
    if (beta >= 0) o.chen.scalp_offset.beta_fraction = beta;
    if (poisson_threads >= 0) o.chen.poisson.threads = poisson_threads;
    if (remesh_iterations != 0) o.remeshing.iterations = remesh_iterations;
    o.merge_head = merge_head;
    if (merge_head && head.empty()) throw UsageError("--merge-head needs --head HEAD");
    o.chen.calibration.up = up;
    o.chen.calibration.front = front;
    try {
      o.validate();
    } catch (const InvalidArgument& e) {
      throw UsageError(e.what());
    }
    return o;
  }
};

fs::path dir_path(const fs::path& mesh_path) {
  fs::path p = mesh_path;
  return p.replace_extension(".dir");
}

// One conversion: returns the report; throws on failure (after filling it).
TriMesh convert_one(const fs::path& in, const std::string& from, const TriMesh* head,
                    const PrintableOptions& options, PrintableReport& report) {
  const Strands strands = io::read_strands(in, strand_format_flag(from, "--from"));
  say(in.string() + ": " + std::to_string(strands.num_strands()) + " strands, method " +
      std::string(method_name(options.method)));
  return make_printable(strands, head, options, &report);
}

void write_outputs(const TriMesh& mesh, const fs::path& out, const PrintableFlags& f) {
  io::write_mesh(mesh, out, mesh_format_flag(f.to, "--to"), {.ascii = f.ascii});
  if (f.dir) io::write_direction_field(mesh.directions, dir_path(out));
}

std::string summary(const TriMesh& mesh, const PrintableReport& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu faces, %zu shell(s), printable, %.2f s", mesh.num_faces(),
                r.check.shells, r.total_seconds);
  std::string s = buf;
  if (r.fidelity) {
    std::snprintf(buf, sizeof buf, ", strand-surface distance mean %.4g std %.4g", r.fidelity->mean_distance,
                  r.fidelity->std_distance);
    s += buf;
  }
  return s;
}

int run_batch(const PrintableFlags& f, const PrintableOptions& options, const TriMesh* head) {
  const fs::path in_dir = f.batch, out_dir = f.output;
  if (!fs::is_directory(in_dir)) throw UsageError("--batch: '" + f.batch + "' is not a directory");
  fs::create_directories(out_dir);
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(in_dir))
    if (e.is_regular_file() && io::strand_format_from_path(e.path())) inputs.push_back(e.path());
  std::sort(inputs.begin(), inputs.end());
  const std::string ext = f.to.empty() ? "stl" : f.to;
  if (!io::parse_mesh_format(ext)) throw UsageError("--to: unknown mesh format '" + ext + "'");

  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  std::size_t ok = 0, failed = 0, skipped = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const fs::path& in = inputs[i];
    nlohmann::ordered_json entry;
    entry["input"] = in.filename().string();
    // .ply and .obj hold meshes as often as strands (heads beside hair).
    if (io::detect_content(in) == io::FileContent::kMesh) {
      entry["status"] = "skipped";
      entry["reason"] = "a mesh, not strands";
      ++skipped;
      results.push_back(entry);
      continue;
    }
    say("[" + std::to_string(i + 1) + "/" + std::to_string(inputs.size()) + "] " + in.filename().string());
    PrintableReport report;
    try {
      const TriMesh mesh = convert_one(in, f.from, head, options, report);
      const fs::path out = out_dir / (in.stem().string() + "." + ext);
      write_outputs(mesh, out, f);
      entry["status"] = "ok";
      entry["output"] = out.filename().string();
      entry["report"] = to_json(report);
      ++ok;
    } catch (const Error& e) {
      entry["status"] = "failed";
      entry["reason"] = e.what();
      if (report.input_strands > 0) entry["report"] = to_json(report);
      log_warning(in.string(), ": ", e.what());
      ++failed;
    }
    results.push_back(entry);
  }
  nlohmann::ordered_json j;
  j["method"] = std::string(method_name(options.method));
  j["inputs"] = inputs.size();
  j["ok"] = ok;
  j["failed"] = failed;
  j["skipped"] = skipped;
  j["results"] = results;
  const fs::path report_path = f.report.empty() ? out_dir / "batch_report.json" : fs::path(f.report);
  write_json(j, report_path);
  std::printf("%zu converted, %zu failed, %zu skipped (report: %s)\n", ok, failed, skipped,
              report_path.string().c_str());
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command make_printable_command() {
  auto f = std::make_shared<PrintableFlags>();
  return {"printable", "Strands -> closed, 2-manifold, printable hair mesh with direction field",
          [f](CLI::App& app) {
            app.add_option("input", f->input, "Input strand file (data|hair|tfx|bin|ply|obj|npy)");
            app.add_option("--from", f->from, "Input format, overriding the extension");
            app.add_option("-o,--output", f->output, "Output mesh (stl|ply|obj|3mf); with --batch a folder")
                ->required();
            app.add_option("--to", f->to, "Output mesh format, overriding the extension (batch: stl)");
            app.add_flag("--ascii", f->ascii, "Write PLY/STL as ascii");
            app.add_option("--method", f->method, "chen (Chen et al.), wrap (alpha wrap), voxel or sdf (baselines)")
                ->capture_default_str();
            app.add_option("--head", f->head, "Head mesh in the strands' frame (scalp offset; --merge-head)");
            app.add_flag("--merge-head", f->merge_head, "Unite hair and (closed) head into one solid");
            app.add_option("--faces", f->faces, "Target face count of the remeshing (default 100000)");
            app.add_option("--edge", f->edge, "Target edge length at print size instead, e.g. 1mm");
            app.add_flag("--no-remesh", f->no_remesh, "Keep the reconstruction's own triangles");
            app.add_option("--height", f->height, "Print height of the hairstyle (y extent), e.g. 200mm")
                ->capture_default_str();
            app.add_option("--min-wall", f->min_wall, "Thinnest printable wall at print size")
                ->capture_default_str();
            app.add_option("--max-thin", f->max_thin, "Largest area fraction allowed below --min-wall (0.05)");
            app.add_flag("--no-thickness", f->no_thickness, "Skip the wall-thickness check");
            app.add_option("--alpha", f->alpha, "wrap: alpha at print size (default 3mm)");
            app.add_option("--offset", f->offset, "wrap: offset at print size (default 0.7 x --min-wall)");
            app.add_option("--up", f->up, "chen: the input's up axis (+x..-z), default detected");
            app.add_option("--front", f->front, "chen: the input's front axis, default detected");
            app.add_option("--beta", f->beta, "chen: scalp offset beta / scalp length (eq. 2; default 0.1, 0 = none)");
            app.add_option("--poisson-depth", f->poisson_depth, "chen: Poisson octree depth in [5, 12] (default 8)");
            app.add_option("--poisson-threads", f->poisson_threads, "chen: Poisson solver threads (0 = all cores; default 1)");
            app.add_option("--remesh-iterations", f->remesh_iterations, "Isotropic remeshing iterations in [1, 50] (default 3)");
            app.add_option("--report", f->report, "Write the pipeline report (JSON)");
            app.add_flag("--dir", f->dir, "Also write the direction field as OUTPUT.dir (Chen's database format)");
            app.add_option("--batch", f->batch, "Convert every strand file of this folder into -o FOLDER");
            return [f] {
              if (f->batch.empty() == f->input.empty())
                throw UsageError(f->batch.empty() ? "printable: give an input file or --batch DIR"
                                                  : "printable: give an input file or --batch, not both");
              const PrintableOptions options = f->options();
              std::optional<TriMesh> head;
              if (!f->head.empty()) head = io::read_mesh(f->head);
              if (!f->batch.empty()) return run_batch(*f, options, head ? &*head : nullptr);

              PrintableReport report;
              try {
                const TriMesh mesh = convert_one(f->input, f->from, head ? &*head : nullptr, options, report);
                write_outputs(mesh, f->output, *f);
                if (!f->report.empty()) write_json(to_json(report), f->report);
                say("wrote " + f->output + " (" + std::to_string(mesh.num_faces()) + " faces" +
                    (f->dir ? ", " + dir_path(f->output).string() : std::string()) + ")");
                std::printf("%s\n", summary(mesh, report).c_str());
              } catch (const NotPrintableError&) {
                if (!f->report.empty()) write_json(to_json(report), f->report);
                throw;
              }
              return 0;
            };
          }};
}

Command make_compare_command() {
  struct Opts {
    std::string mesh, strands, from, report;
    bool json = false;
    FidelityOptions fidelity;
  };
  auto o = std::make_shared<Opts>();
  return {"compare", "Fidelity of a mesh to strands (Chen et al.'s distance, reverse, Hausdorff, directions)",
          [o](CLI::App& app) {
            app.add_option("mesh", o->mesh, "Mesh (ply|obj|stl|3mf)")->required();
            app.add_option("strands", o->strands, "Strand file the mesh was made from")->required();
            app.add_option("--from", o->from, "Strand format, overriding the extension");
            app.add_option("--max-points", o->fidelity.max_strand_points,
                           "Evaluate at most this many strand points (0 = all)")
                ->capture_default_str();
            app.add_flag("--json", o->json, "Print JSON instead of a table");
            app.add_option("--report", o->report, "Also write the metrics as JSON to this file");
            return [o] {
              const TriMesh mesh = io::read_mesh(o->mesh);
              const Strands strands = io::read_strands(o->strands, strand_format_flag(o->from, "--from"));
              const nlohmann::ordered_json j = to_json(measure_fidelity(mesh, strands, o->fidelity));
              if (o->json) std::printf("%s\n", j.dump(2).c_str());
              else print_json_table(j);
              if (!o->report.empty()) write_json(j, o->report);
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
