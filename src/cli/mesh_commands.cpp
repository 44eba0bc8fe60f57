// Commands that meet a mesh: penetration against a head, tubify. Their
// option flags come from the library's declarations (option_flags.h).
#include <cstdio>

#include "command.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/strands/penetration.h"
#include "hairfab/strands/tubify.h"
#include "option_flags.h"

namespace hairfab::cli {

Command make_penetration_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    std::string head;
    PenetrationOptions pen;
    bool fix = false;
  };
  auto o = std::make_shared<Opts>();
  return {"penetration", "Report strand points inside a head mesh; optionally push them out",
          [o](CLI::App& app) {
            o->in.add(app);
            app.add_option("--head", o->head, "Closed head mesh (ply|obj|stl|3mf)")->required();
            bind_option_flags(app, o->pen);  // --margin, --include-roots
            bind_set_flag(app, o->pen, "penetration");
            app.add_flag("--fix", o->fix, "Push penetrating points out (needs -o)");
            o->out.add(app, false);
            return [o] {
              if (o->fix && o->out.path.empty()) throw UsageError("--fix needs -o OUTPUT");
              TriMesh head_mesh = io::read_mesh(o->head);
              MeshDistance head(head_mesh);
              if (!head.is_closed())
                log_warning(o->head, ": the head mesh is not closed; inside/outside is a guess");
              Strands s = o->in.read();
              PenetrationReport r = o->fix ? push_out_penetrations(s, head, o->pen)
                                           : find_penetrations(s, head, o->pen);
              std::printf("points tested        %zu\n", r.num_points_tested);
              std::printf("points inside        %zu\n", r.num_points_inside);
              std::printf("points within margin %zu\n", r.num_points_within_margin);
              std::printf("strands affected     %zu\n", r.num_strands_affected);
              std::printf("max depth            %g\n", r.max_depth);
              if (o->fix) {
                std::printf("points moved         %zu\n", r.num_points_moved);
                o->out.write(s);
              }
              return 0;
            };
          }};
}

Command make_tubify_command() {
  struct Opts {
    StrandInput in;
    std::string out, to;
    bool ascii = false;
    TubifyOptions tube;
  };
  auto o = std::make_shared<Opts>();
  return {"tubify", "Turn strands into closed tube meshes (the naive printable baseline)",
          [o](CLI::App& app) {
            o->in.add(app);
            app.add_option("-o,--output", o->out, "Output mesh (ply|obj|stl|3mf)")->required();
            app.add_option("--to", o->to, "Output mesh format, overriding the extension");
            app.add_flag("--ascii", o->ascii, "Write PLY/STL as ascii");
            bind_option_flags(app, o->tube);  // --sides, --radius, --min-radius
            bind_set_flag(app, o->tube, "tubify");
            return [o] {
              const Strands s = o->in.read();
              if (!o->tube.radius && s.thickness.size() != s.num_points())
                say("tubify: the strands carry no thickness; tube radius " +
                    hairfab::detail::format_number(tubify_auto_radius(s)) + " (" +
                    hairfab::detail::format_number(100 * kTubifyAutoRadiusFraction) +
                    "% of their bounding-box diagonal; --radius sets it)");
              const TriMesh m = tubify(s, o->tube);
              io::write_mesh(m, o->out, mesh_format_flag(o->to, "--to"), {.ascii = o->ascii});
              say("wrote " + o->out + " (" + std::to_string(m.num_vertices()) + " vertices, " +
                  std::to_string(m.num_faces()) + " faces)");
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
