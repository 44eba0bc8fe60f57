// hairfab convert IN -o OUT: between any two strand formats, or any two mesh
// formats; the unit can be converted on the way.
#include "command.h"

namespace hairfab::cli {
namespace {

struct ConvertOptions {
  StrandInput input;
  StrandOutput output;
  std::string unit;  // declare the input unit (files without one)
};

int run_convert(const ConvertOptions& o) {
  bool mesh_in = o.input.flags.from.empty() &&
                 io::detect_content(o.input.path) == io::FileContent::kMesh;
  if (mesh_in) {
    TriMesh m = io::read_mesh(o.input.path);
    if (!o.unit.empty()) m.unit = *parse_unit(o.unit);
    io::write_mesh(m, o.output.path, mesh_format_flag(o.output.to, "--to"),
                   {.ascii = o.output.ascii});
    say("wrote " + o.output.path + " (" + std::to_string(m.num_vertices()) + " vertices, " +
        std::to_string(m.num_faces()) + " faces)");
    return 0;
  }
  Strands s = o.input.read();
  if (!o.unit.empty()) s.unit = *parse_unit(o.unit);
  o.output.write(s);
  return 0;
}

}  // namespace

Command make_convert_command() {
  auto opts = std::make_shared<ConvertOptions>();
  return {"convert", "Convert strands or meshes between formats", [opts](CLI::App& app) {
            opts->input.add(app, "input strand file or mesh");
            opts->output.add(app);
            app.add_option("--unit", opts->unit, "Declare the input's length unit (mm|cm|m|in)")
                ->check(CLI::IsMember({"mm", "cm", "m", "in"}));
            return [opts] { return run_convert(*opts); };
          }};
}

}  // namespace hairfab::cli
