// The strand operations that read strands, change them and write strands:
// resample, smooth, subsample, filter, transform, autofix. Each parses flags
// into the library's options struct (whose defaults are shown by --help) and
// calls one library function.
#include <iostream>

#include "command.h"
#include "hairfab/strands/autofix.h"
#include "hairfab/strands/filter.h"
#include "hairfab/strands/resample.h"
#include "hairfab/strands/smooth.h"
#include "hairfab/strands/subsample.h"
#include "hairfab/strands/transform.h"
#include "hairfab/spatial/mesh_distance.h"

namespace hairfab::cli {

Command make_resample_command() {
  struct Opts {
    StrandInput in;
    StrandOutput out;
    ResampleOptions resample;
    double segment_length = 0;
    std::size_t points = 0;
    bool chord = false;
  };
  auto o = std::make_shared<Opts>();
  return {"resample", "Resample strands to a segment length or a point count", [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            auto* seg = app.add_option("--segment-length", o->segment_length,
                                       "Target segment length, in the file's unit");
            auto* pts = app.add_option("--points", o->points, "Fixed number of points per strand");
            seg->excludes(pts);
            app.add_option("--min-segments", o->resample.min_segments,
                           "With --segment-length: at least this many segments per strand")
                ->capture_default_str();
            app.add_flag("--chord", o->chord, "Place points by chord length instead of arc length");
            return [o] {
              if (o->points) {
                o->resample.mode = ResampleMode::kPointCount;
                o->resample.num_points = o->points;
              } else if (o->segment_length != 0) {
                o->resample.segment_length = o->segment_length;
              } else {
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
    std::string method = "laplacian";
  };
  auto o = std::make_shared<Opts>();
  return {"smooth", "Smooth strands along their length (roots stay fixed)", [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            app.add_option("--method", o->method, "laplacian or gaussian")
                ->check(CLI::IsMember({"laplacian", "gaussian"}))
                ->capture_default_str();
            app.add_option("--iterations", o->smooth.iterations, "Number of passes")
                ->capture_default_str();
            app.add_option("--strength", o->smooth.strength, "Laplacian step size in (0, 1]")
                ->capture_default_str();
            app.add_option("--sigma", o->smooth.sigma,
                           "Gaussian std dev in the file's unit (0: twice the mean segment length)")
                ->capture_default_str();
            app.add_flag("--fix-tip", o->smooth.fix_tip, "Keep the tips fixed too");
            app.add_flag("--preserve-lengths", o->smooth.preserve_segment_lengths,
                         "Restore the original segment lengths after smoothing");
            return [o] {
              o->smooth.method =
                  o->method == "gaussian" ? SmoothMethod::kGaussian : SmoothMethod::kLaplacian;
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
    std::string method = "spread";
  };
  auto o = std::make_shared<Opts>();
  return {"subsample", "Keep a subset of the strands (spread out, random or every k-th)",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            app.add_option("--method", o->method, "spread, random or every")
                ->check(CLI::IsMember({"spread", "random", "every"}))
                ->capture_default_str();
            app.add_option("--count", o->sub.count, "Strands to keep (0: use --fraction)")
                ->capture_default_str();
            app.add_option("--fraction", o->sub.fraction, "Share of strands to keep, in (0, 1]")
                ->capture_default_str();
            app.add_option("--every", o->sub.every, "With --method every: keep every k-th strand")
                ->capture_default_str();
            app.add_option("--seed", o->sub.seed, "Random seed")->capture_default_str();
            return [o] {
              o->sub.method = o->method == "random"  ? SubsampleMethod::kRandom
                              : o->method == "every" ? SubsampleMethod::kEveryKth
                                                     : SubsampleMethod::kSpread;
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
    std::string key = "length";
  };
  auto o = std::make_shared<Opts>();
  return {"filter", "Keep strands whose per-strand measure lies in [--min, --max]",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            app.add_option("--key", o->key,
                           "length, points, segments, mean-curvature, max-curvature, "
                           "max-turning-angle (degrees), turning-angle-sum, min-segment-length")
                ->capture_default_str();
            app.add_option("--min", o->filter.min, "Inclusive lower bound (default: none)");
            app.add_option("--max", o->filter.max, "Inclusive upper bound (default: none)");
            app.add_flag("--invert", o->filter.invert, "Drop the strands in range instead");
            return [o] {
              auto key = parse_filter_key(o->key);
              if (!key) throw UsageError("--key: unknown measure '" + o->key + "'");
              o->filter.key = *key;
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
    std::string scale, translate, rotate, euler, to_unit, set_unit;
    std::vector<double> matrix;
  };
  auto o = std::make_shared<Opts>();
  return {"transform", "Scale, rotate, translate, apply a 4x4 matrix or convert units",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            app.add_option("--scale", o->scale, "Uniform factor s or per-axis sx,sy,sz");
            app.add_option("--rotate", o->rotate, "Axis-angle ax,ay,az,degrees");
            app.add_option("--euler", o->euler, "Euler angles x,y,z in degrees (R = Rz Ry Rx)");
            app.add_option("--translate", o->translate, "Offset x,y,z in the file's unit");
            app.add_option("--matrix", o->matrix, "4x4 matrix, 16 numbers row-major")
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
              if (!o->matrix.empty()) {
                s = transform_strands(s, matrix_from_row_major(o->matrix));
              } else {
                TransformOptions t;
                if (!o->scale.empty()) {
                  Eigen::Vector3d v = parse_vec3(o->scale, "--scale");
                  t.scale_xyz = v;
                }
                if (!o->euler.empty()) t.euler_degrees = parse_vec3(o->euler, "--euler");
                if (!o->translate.empty()) t.translate = parse_vec3(o->translate, "--translate");
                if (!o->rotate.empty()) {
                  auto last = o->rotate.rfind(',');
                  if (last == std::string::npos)
                    throw UsageError("--rotate: expected ax,ay,az,degrees");
                  t.rotate_axis = parse_vec3(o->rotate.substr(0, last), "--rotate");
                  Eigen::Vector3d deg = parse_vec3(o->rotate.substr(last + 1), "--rotate");
                  t.rotate_degrees = deg.x();
                }
                s = transform_strands(s, t);
              }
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
    bool keep_order = false, keep_short = false;
  };
  auto o = std::make_shared<Opts>();
  return {"autofix",
          "Drop NaN/duplicate points and zero-length segments, reorder strands root first",
          [o](CLI::App& app) {
            o->in.add(app);
            o->out.add(app);
            app.add_option("--epsilon", o->fix.epsilon,
                           "Points closer than this (file units) count as duplicates")
                ->capture_default_str();
            app.add_flag("--keep-order", o->keep_order, "Do not reorder strands root first");
            app.add_flag("--keep-short", o->keep_short, "Keep strands left with a single point");
            return [o] {
              if (o->keep_order) o->fix.root_order = RootOrder::kKeep;
              o->fix.drop_short_strands = !o->keep_short;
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
