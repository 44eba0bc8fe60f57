// hairfab check MESH: the checks a print service runs, optionally with the
// wall thickness at print size (--height). Exit 0 only when the mesh is
// printable, 1 otherwise (the report says why), 2 for usage errors. The
// flags are PrintabilityOptions' declared fields (option_flags.h).
#include <cstdio>

#include "command.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/util/json.h"
#include "json_table.h"
#include "option_flags.h"

namespace hairfab::cli {

Command make_check_command() {
  struct Opts {
    std::string mesh, from;
    bool json = false;
    PrintabilityOptions options;
  };
  auto o = std::make_shared<Opts>();
  return {"check",
          "Printability: closed, manifold, oriented, positive volume, no self-intersections, "
          "wall thickness at print size",
          [o](CLI::App& app) {
            app.add_option("mesh", o->mesh, "Mesh to check (ply|obj|stl|3mf)")->required();
            app.add_option("--from", o->from, "Mesh format, overriding the extension");
            bind_option_flags(app, o->options);
            bind_set_flag(app, o->options, "check");
            app.add_flag("--json", o->json, "Print JSON instead of a table");
            const CLI::Option* min_wall = app.get_option("--min-wall");
            const CLI::Option* max_thin = app.get_option("--max-thin");
            return [o, min_wall, max_thin] {
              const PrintabilityOptions& opts = o->options;
              // The thickness criteria mean something only at a print size.
              if (!(opts.print_height_mm > 0) && (min_wall->count() > 0 || max_thin->count() > 0))
                throw UsageError("--min-wall and --max-thin need --height (the print size)");
              // Flags are checked before the (possibly large) mesh is read.
              opts.validate("check");
              TriMesh m = io::read_mesh(o->mesh, mesh_format_flag(o->from, "--from"));
              const PrintabilityReport r = check_printability(m, opts);
              Json j = to_json(r);
              Json problems = j["problems"];
              j.erase("problems");
              if (r.thickness_checked) {
                // Thickness settings next to the results, problems last.
                j["print_height_mm"] = opts.print_height_mm;
                j["min_wall_mm"] = opts.min_wall_mm;
                j["max_thin_fraction"] = opts.max_thin_fraction;
              }
              if (o->json) {
                j["problems"] = problems;
                std::printf("%s\n", j.dump(2).c_str());
              } else {
                std::printf("%s: %s\n", o->mesh.c_str(), r.printable() ? "printable" : "NOT printable");
                print_json_table(j);
                for (const auto& p : r.problems) std::printf("  problem: %s\n", p.c_str());
              }
              return r.printable() ? 0 : 1;
            };
          }};
}

}  // namespace hairfab::cli
