// hairfab printable: strands -> printable hair mesh (Chen et al. and the
// methods compared with it), one file or a whole database (--batch).
// hairfab compare: the fidelity metrics of any mesh against strands.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "hairfab/io/dir_field.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/util/json.h"
#include "json_table.h"
#include "option_flags.h"

namespace hairfab::cli {

namespace fs = std::filesystem;

namespace {

// The file and batch flags; every pipeline option is a declared field of
// PrintableOptions, bound by bind_option_flags (option_flags.h).
struct PrintableFlags {
  std::string input, output, to, head, report, batch;
  StrandReadFlags read;
  bool dir = false, ascii = false;
  PrintableOptions options;
};

fs::path dir_path(const fs::path& mesh_path) {
  fs::path p = mesh_path;
  return p.replace_extension(".dir");
}

// One conversion: returns the report; throws on failure (after filling it).
TriMesh convert_one(const fs::path& in, const StrandReadFlags& read, const TriMesh* head,
                    const PrintableOptions& options, PrintableReport& report) {
  const Strands strands = read.read(in);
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

  Json results = Json::array();
  std::size_t ok = 0, failed = 0, skipped = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const fs::path& in = inputs[i];
    Json entry;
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
      const TriMesh mesh = convert_one(in, f.read, head, options, report);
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
  Json j;
  j["method"] = std::string(method_name(options.method));
  j["inputs"] = inputs.size();
  j["ok"] = ok;
  j["failed"] = failed;
  j["skipped"] = skipped;
  j["results"] = results;
  const fs::path report_path = f.report.empty() ? out_dir / "batch_report.json" : fs::path(f.report);
  write_json_file(j, report_path);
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
            f->read.add(app);
            app.add_option("-o,--output", f->output, "Output mesh (stl|ply|obj|3mf); with --batch a folder")
                ->required();
            app.add_option("--to", f->to, "Output mesh format, overriding the extension (batch: stl)");
            app.add_flag("--ascii", f->ascii, "Write PLY/STL as ascii");
            app.add_option("--head", f->head, "Head mesh in the strands' frame (scalp offset; --merge-head)");
            bind_option_flags(app, f->options);
            // The method's own message ("unknown method") before the generic one.
            app.get_option("--method")->check(
                [](const std::string& name) {
                  return parse_method(name) ? std::string()
                                            : "unknown method '" + name + "' (" + enum_choices<PrintableMethod>() + ")";
                },
                "");
            bind_set_flag(app, f->options, "printable");
            app.add_option("--report", f->report, "Write the pipeline report (JSON)");
            app.add_flag("--dir", f->dir, "Also write the direction field as OUTPUT.dir (Chen's database format)");
            app.add_option("--batch", f->batch, "Convert every strand file of this folder into -o FOLDER");
            const CLI::Option* faces = app.get_option("--faces");
            const CLI::Option* edge = app.get_option("--edge");
            return [f, faces, edge] {
              if (f->batch.empty() == f->input.empty())
                throw UsageError(f->batch.empty() ? "printable: give an input file or --batch DIR"
                                                  : "printable: give an input file or --batch, not both");
              if (faces->count() > 0 && edge->count() > 0) throw UsageError("give --faces or --edge, not both");
              if (f->options.merge_head && f->head.empty()) throw UsageError("--merge-head needs --head HEAD");
              const PrintableOptions& options = f->options;
              options.validate();
              std::optional<TriMesh> head;
              if (!f->head.empty()) head = io::read_mesh(f->head);
              if (!f->batch.empty()) return run_batch(*f, options, head ? &*head : nullptr);

              PrintableReport report;
              try {
                const TriMesh mesh = convert_one(f->input, f->read, head ? &*head : nullptr, options, report);
                write_outputs(mesh, f->output, *f);
                if (!f->report.empty()) write_json_file(to_json(report), f->report);
                say("wrote " + f->output + " (" + std::to_string(mesh.num_faces()) + " faces" +
                    (f->dir ? ", " + dir_path(f->output).string() : std::string()) + ")");
                std::printf("%s\n", summary(mesh, report).c_str());
              } catch (const NotPrintableError&) {
                if (!f->report.empty()) write_json_file(to_json(report), f->report);
                throw;
              }
              return 0;
            };
          }};
}

Command make_compare_command() {
  struct Opts {
    std::string mesh, strands, report;
    StrandReadFlags read;
    bool json = false;
    FidelityOptions fidelity;
  };
  auto o = std::make_shared<Opts>();
  return {"compare", "Fidelity of a mesh to strands (Chen et al.'s distance, reverse, Hausdorff, directions)",
          [o](CLI::App& app) {
            app.add_option("mesh", o->mesh, "Mesh (ply|obj|stl|3mf)")->required();
            app.add_option("strands", o->strands, "Strand file the mesh was made from")->required();
            o->read.add(app, "Strand format, overriding the extension");
            bind_option_flags(app, o->fidelity);
            bind_set_flag(app, o->fidelity, "compare");
            app.add_flag("--json", o->json, "Print JSON instead of a table");
            app.add_option("--report", o->report, "Also write the metrics as JSON to this file");
            return [o] {
              o->fidelity.validate();
              const TriMesh mesh = io::read_mesh(o->mesh);
              const Strands strands = o->read.read(o->strands);
              const Json j = to_json(measure_fidelity(mesh, strands, o->fidelity));
              if (o->json) std::printf("%s\n", j.dump(2).c_str());
              else print_json_table(j);
              if (!o->report.empty()) write_json_file(j, o->report);
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
