// The strand operations that read strands, change them and write strands:
// resample, smooth, subsample, filter, transform, autofix. Each binds the
// flags declared on the library's options struct (option_flags.h: the
// defaults, ranges and units --help shows are the library's) plus --set for
// every other field, and calls one library function.
#include <iostream>

#include "command.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/strands/autofix.h"
#include "hairfab/strands/filter.h"
#include "hairfab/strands/resample.h"
#include "hairfab/strands/smooth.h"
#include "hairfab/strands/subsample.h"
#include "hairfab/strands/transform.h"
#include "option_flags.h"

namespace hairfab::cli {

Command make_resample_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    ResampleOptions resample;
    bool chord = false;
  };
  auto o = std::make_shared<Opts>();
  return {"resample", "Resample strands to a segment length or a point count", [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            bind_option_flags(app, o->resample);
            bind_set_flag(app, o->resample, "resample");
            app.get_option("--segment-length")->excludes(app.get_option("--points"));
            app.add_flag("--chord", o->chord, "Place points by chord length instead of arc length");
            return [o, &app] {
              // The flag given picks the target (mode is a field of its own).
              if (app.count("--points") > 0) {
                o->resample.mode = ResampleMode::kPointCount;
              } else if (app.count("--segment-length") == 0 && app.count("--set") == 0) {
                throw UsageError("resample: give --segment-length L or --points N");
              }
              if (o->chord) o->resample.spacing = ResampleSpacing::kChord;
              o->out.write(resample(o->in.read(), o->resample));
              return 0;
            };
          }};
}

Command make_smooth_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    SmoothOptions smooth;
  };
  auto o = std::make_shared<Opts>();
  return {"smooth", "Smooth strands along their length (roots stay fixed)", [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            bind_option_flags(app, o->smooth);
            bind_set_flag(app, o->smooth, "smooth");
            return [o] {
              o->out.write(smooth_strands(o->in.read(), o->smooth));
              return 0;
            };
          }};
}

Command make_subsample_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    SubsampleOptions sub;
  };
  auto o = std::make_shared<Opts>();
  return {"subsample", "Keep a subset of the strands (spread out, random or every k-th)",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            bind_option_flags(app, o->sub);
            bind_set_flag(app, o->sub, "subsample");
            return [o] {
              o->out.write(subsample(o->in.read(), o->sub));
              return 0;
            };
          }};
}

Command make_filter_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    FilterOptions filter;
  };
  auto o = std::make_shared<Opts>();
  return {"filter", "Keep strands whose per-strand measure lies in [--min, --max]",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            bind_option_flags(app, o->filter);
            bind_set_flag(app, o->filter, "filter");
            return [o] {
              FilterResult r = filter_strands(o->in.read(), o->filter);
              say("kept " + std::to_string(r.num_kept) + " strands, dropped " +
                  std::to_string(r.num_dropped));
              o->out.write(r.strands);
              return 0;
            };
          }};
}

Command make_transform_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    TransformOptions transform;
    std::string scale, rotate, to_unit, set_unit;
    std::vector<double> matrix;
  };
  auto o = std::make_shared<Opts>();
  return {"transform", "Scale, rotate, translate, apply a 4x4 matrix or convert units",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            bind_option_flags(app, o->transform);  // --euler, --translate
            bind_set_flag(app, o->transform, "transform");
            // One flag, two fields: a factor s (scale_xyz = s,s,s) or sx,sy,sz.
            app.add_option("--scale", o->scale, "Uniform factor s or per-axis sx,sy,sz");
            // One flag, two fields: rotate_axis and rotate_degrees.
            app.add_option("--rotate", o->rotate, "Axis-angle ax,ay,az,degrees");
            app.add_option("--matrix", o->matrix, "4x4 matrix, 16 numbers row-major (applied last)")
                ->expected(16)
                ->delimiter(',');
            app.add_option("--set-unit", o->set_unit, "Declare the input unit (mm|cm|m|in)");
            app.add_option("--to-unit", o->to_unit, "Convert to this unit (mm|cm|m|in)");
            return [o] {
              Strands s = o->in.read();
              auto unit_flag = [](const std::string& v, const char* flag) {
                auto u = parse_unit(v);
                if (!u || *u == LengthUnit::kUnknown)
                  throw UsageError(std::string(flag) + ": unknown unit '" + v + "' (mm|cm|m|in)");
                return *u;
              };
              if (!o->set_unit.empty()) s.unit = unit_flag(o->set_unit, "--set-unit");
              TransformOptions& t = o->transform;
              if (!o->scale.empty()) t.scale_xyz = parse_vec3(o->scale, "--scale");
              if (!o->rotate.empty()) {
                auto last = o->rotate.rfind(',');
                if (last == std::string::npos)
                  throw UsageError("--rotate: expected ax,ay,az,degrees");
                t.rotate_axis = parse_vec3(o->rotate.substr(0, last), "--rotate");
                t.rotate_degrees = parse_vec3(o->rotate.substr(last + 1), "--rotate").x();
              }
              if (!o->matrix.empty()) t.matrix = matrix_from_row_major(o->matrix);
              s = transform_strands(s, t);
              if (!o->to_unit.empty()) {
                if (s.unit == LengthUnit::kUnknown)
                  throw UsageError("--to-unit: the input's unit is unknown; declare it with --set-unit");
                convert_units(s, unit_flag(o->to_unit, "--to-unit"));
              }
              o->out.write(s);
              return 0;
            };
          }};
}

Command make_autofix_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    AutofixOptions fix;
    bool keep_order = false;
  };
  auto o = std::make_shared<Opts>();
  return {"autofix",
          "Drop NaN/duplicate points and zero-length segments, reorder strands root first",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            bind_option_flags(app, o->fix);  // --epsilon, --keep-short
            bind_set_flag(app, o->fix, "autofix");
            app.add_flag("--keep-order", o->keep_order,
                         "Do not reorder strands root first (root_order = keep)");
            return [o] {
              if (o->keep_order) o->fix.root_order = RootOrder::kKeep;
              AutofixReport r;
              Strands s = autofix(o->in.read(), o->fix, &r);
              say("autofix: " + std::to_string(r.non_finite_points) + " non-finite points, " +
                  std::to_string(r.duplicate_points) + " duplicate points, " +
                  std::to_string(r.empty_strands_dropped + r.short_strands_dropped) +
                  " strands dropped, " + std::to_string(r.reversed_strands) + " reversed, " +
                  std::to_string(r.attribute_values_fixed) + " attribute values fixed");
              o->out.write(s);
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
