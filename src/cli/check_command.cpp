// hairfab check MESH: the checks a print service runs, optionally with the
// wall thickness at print size (--height). Exit 0 only when the mesh is
// printable, 1 otherwise (the report says why), 2 for usage errors.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command.h"
#include "hairfab/geometry/printability.h"
#include "report_json.h"

namespace hairfab::cli {

Command make_check_command() {
  struct Opts {
    std::string mesh, from, height, min_wall = "0.8mm";
    double max_thin = 0.05;
    bool json = false, skip_intersections = false;
  };
  auto o = std::make_shared<Opts>();
  return {"check",
          "Printability: closed, manifold, oriented, positive volume, no self-intersections, "
          "wall thickness at print size",
          [o](CLI::App& app) {
            app.add_option("mesh", o->mesh, "Mesh to check (ply|obj|stl|3mf)")->required();
            app.add_option("--from", o->from, "Mesh format, overriding the extension");
            app.add_option("--height", o->height,
                           "Print height (y extent), e.g. 200mm, 20cm, 200 (mm): checks the wall "
                           "thickness at that size");
            CLI::Option* min_wall =
                app.add_option("--min-wall", o->min_wall,
                               "Minimum printable wall thickness (with --height)")
                    ->capture_default_str();
            CLI::Option* max_thin =
                app.add_option("--max-thin", o->max_thin,
                               "Largest accepted area fraction thinner than --min-wall, in "
                               "[0, 1] (with --height)")
                    ->capture_default_str();
            app.add_flag("--json", o->json, "Print JSON instead of a table");
            app.add_flag("--no-self-intersections", o->skip_intersections,
                         "Skip the (slowest) self-intersection test");
            return [o, min_wall, max_thin] {
              PrintabilityOptions opts;
              opts.check_self_intersections = !o->skip_intersections;
              const bool thickness_flags = min_wall->count() > 0 || max_thin->count() > 0;
              if (!o->height.empty()) {
                opts.print_height_mm = parse_length_mm(o->height, "--height");
                opts.min_wall_mm = parse_length_mm(o->min_wall, "--min-wall");
                if (!(o->max_thin >= 0.0 && o->max_thin <= 1.0))
                  throw UsageError("--max-thin: must be a fraction in [0, 1], got " +
                                   std::to_string(o->max_thin));
                opts.max_thin_fraction = o->max_thin;
              } else if (thickness_flags) {
                throw UsageError("--min-wall and --max-thin need --height (the print size)");
              }
              // Flags are checked before the (possibly large) mesh is read.
              TriMesh m = io::read_mesh(o->mesh, mesh_format_flag(o->from, "--from"));
              const PrintabilityReport r = check_printability(m, opts);
              nlohmann::ordered_json j = to_json(r);
              if (r.thickness_checked) {
                // Thickness settings next to the results, problems last.
                nlohmann::ordered_json problems = j["problems"];
                j.erase("problems");
                j["print_height_mm"] = opts.print_height_mm;
                j["min_wall_mm"] = opts.min_wall_mm;
                j["max_thin_fraction"] = opts.max_thin_fraction;
                j["problems"] = problems;
              }
              if (o->json) {
                std::printf("%s\n", j.dump(2).c_str());
              } else {
                std::printf("%s: %s\n", o->mesh.c_str(),
                            r.printable() ? "printable" : "NOT printable");
                for (auto it = j.begin(); it != j.end(); ++it)
                  if (it.key() != "problems")
                    std::printf("  %-26s %s\n", it.key().c_str(), it.value().dump().c_str());
                for (const auto& p : r.problems) std::printf("  problem: %s\n", p.c_str());
              }
              return r.printable() ? 0 : 1;
            };
          }};
}

}  // namespace hairfab::cli
