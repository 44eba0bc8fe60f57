// hairfab check MESH: the checks a print service runs. Exit 0 only when the
// mesh is printable, 1 otherwise (the report says why).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command.h"
#include "hairfab/geometry/printability.h"

namespace hairfab::cli {

Command make_check_command() {
  struct Opts {
    std::string mesh, from;
    bool json = false, skip_intersections = false;
  };
  auto o = std::make_shared<Opts>();
  return {"check",
          "Printability: closed, manifold, oriented, positive volume, no self-intersections",
          [o](CLI::App& app) {
            app.add_option("mesh", o->mesh, "Mesh to check (ply|obj|stl|3mf)")->required();
            app.add_option("--from", o->from, "Mesh format, overriding the extension");
            app.add_flag("--json", o->json, "Print JSON instead of a table");
            app.add_flag("--no-self-intersections", o->skip_intersections,
                         "Skip the (slowest) self-intersection test");
            return [o] {
              TriMesh m = io::read_mesh(o->mesh, mesh_format_flag(o->from, "--from"));
              PrintabilityOptions opts;
              opts.check_self_intersections = !o->skip_intersections;
              PrintabilityReport r = check_printability(m, opts);
              nlohmann::ordered_json j;
              j["printable"] = r.printable();
              j["closed"] = r.closed;
              j["edge_manifold"] = r.edge_manifold;
              j["vertex_manifold"] = r.vertex_manifold;
              j["oriented"] = r.oriented;
              j["positive_volume"] = r.positive_volume;
              j["no_self_intersections"] = r.no_self_intersections;
              j["no_degenerate_faces"] = r.no_degenerate_faces;
              j["shells"] = r.shells;
              j["volume"] = r.volume;
              j["area"] = r.area;
              j["boundary_edges"] = r.boundary_edges;
              j["non_manifold_edges"] = r.non_manifold_edges;
              j["non_manifold_vertices"] = r.non_manifold_vertices;
              j["inconsistent_edges"] = r.inconsistent_edges;
              j["degenerate_faces"] = r.degenerate_faces;
              j["self_intersecting_pairs"] = r.self_intersecting_pairs;
              j["problems"] = r.problems;
              if (o->json) {
                std::printf("%s\n", j.dump(2).c_str());
              } else {
                std::printf("%s: %s\n", o->mesh.c_str(), r.printable() ? "printable" : "NOT printable");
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
