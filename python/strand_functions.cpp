// Strand operations (strands/*.h), the hairstyle generator and the head
// models. Each function's keyword arguments are its options struct's fields
// (bindings.h; hairfab.options("resample") lists them); the GIL is released
// while the library works.
#include <pybind11/stl.h>

#include <cstring>

#include "bindings.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/autofix.h"
#include "hairfab/strands/filter.h"
#include "hairfab/strands/geometric_noise.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/strands/penetration.h"
#include "hairfab/strands/resample.h"
#include "hairfab/strands/smooth.h"
#include "hairfab/strands/strand_stats.h"
#include "hairfab/strands/subsample.h"
#include "hairfab/strands/transform.h"
#include "hairfab/strands/tubify.h"

namespace hairfab::python {
namespace {

// f(strands, **options) -> Strands for an operation `op(strands, options)`.
template <class Options, class Op>
void def_strand_op(py::module_& m, const char* name, Op op, const char* doc) {
  register_options(name, {option_group<Options>()});
  m.def(
      name,
      [op](const Strands& strands, py::kwargs kwargs) {
        Options options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        py::gil_scoped_release release;
        return Strands(op(strands, options));
      },
      py::arg("strands"), doc);
}

Eigen::Matrix4d matrix4_from(py::handle value) {
  const auto a = double_array(value, {4, 4}, "matrix");
  std::vector<double> row_major(a.data(), a.data() + 16);
  return matrix_from_row_major(row_major);
}

// Per-strand measures (strand_stats.h) as numpy arrays, one entry per strand.
py::dict measures_dict(const std::vector<StrandMeasures>& ms) {
  py::dict out;
  auto column = [&](const char* key, auto get) {
    py::array_t<double> a(py::ssize_t(ms.size()));
    double* p = a.mutable_data();
    for (std::size_t i = 0; i < ms.size(); ++i) p[i] = double(get(ms[i]));
    out[key] = a;
  };
  column("num_points", [](const StrandMeasures& s) { return s.num_points; });
  column("num_segments", [](const StrandMeasures& s) { return s.num_segments; });
  column("length", [](const StrandMeasures& s) { return s.length; });
  column("min_segment_length", [](const StrandMeasures& s) { return s.min_segment_length; });
  column("max_segment_length", [](const StrandMeasures& s) { return s.max_segment_length; });
  column("num_zero_length_segments", [](const StrandMeasures& s) { return s.num_zero_length_segments; });
  column("num_curvature_points", [](const StrandMeasures& s) { return s.num_curvature_points; });
  column("mean_curvature", [](const StrandMeasures& s) { return s.mean_curvature; });
  column("max_curvature", [](const StrandMeasures& s) { return s.max_curvature; });
  column("mean_turning_angle", [](const StrandMeasures& s) { return s.mean_turning_angle; });
  column("max_turning_angle", [](const StrandMeasures& s) { return s.max_turning_angle; });
  column("turning_angle_sum", [](const StrandMeasures& s) { return s.turning_angle_sum; });
  return out;
}

}  // namespace

void bind_strands(py::module_& m) {
  def_strand_op<ResampleOptions>(
      m, "resample", [](const Strands& s, const ResampleOptions& o) { return resample(s, o); },
      "Resamples every strand to uniform spacing (strands/resample.h).");
  def_strand_op<SmoothOptions>(
      m, "smooth", [](const Strands& s, const SmoothOptions& o) { return smooth_strands(s, o); },
      "Smooths the strands along their length; roots stay (strands/smooth.h).");
  def_strand_op<SubsampleOptions>(
      m, "subsample", [](const Strands& s, const SubsampleOptions& o) { return subsample(s, o); },
      "Keeps a count, a fraction or every k-th strand (strands/subsample.h).");
  def_strand_op<FilterOptions>(
      m, "filter", [](const Strands& s, const FilterOptions& o) { return filter_strands(s, o).strands; },
      "Keeps the strands whose key (length, curvature, ...) lies in [min, max] (strands/filter.h).");
  def_strand_op<GeometricNoiseOptions>(
      m, "geometric_noise", [](const Strands& s, const GeometricNoiseOptions& o) { return add_geometric_noise(s, o); },
      "Bonneel et al. 2009 eq. 1 geometric noise (strands/geometric_noise.h).");

  register_options("transform", {option_group<TransformOptions>()});
  m.def(
      "transform",
      [](const Strands& strands, py::handle matrix, std::optional<std::string> to_unit, py::kwargs kwargs) {
        TransformOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        // The library's order (transform.h): the explicit matrix is applied last.
        Eigen::Matrix4d M = transform_matrix(options);
        if (!matrix.is_none()) M = matrix4_from(matrix) * M;
        std::optional<LengthUnit> unit;
        if (to_unit) {
          unit = parse_unit(*to_unit);
          if (!unit) throw InvalidArgument("to_unit", "expects mm, cm, m or in, got '" + *to_unit + "'");
        }
        py::gil_scoped_release release;
        Strands out = transform_strands(strands, M);
        if (unit) convert_units(out, *unit);
        return out;
      },
      py::arg("strands"), py::arg("matrix") = py::none(), py::arg("to_unit") = py::none(),
      "Scales, rotates, translates (options) then applies a 4x4 affine matrix (row-major array) and converts "
      "to to_unit (strands/transform.h).");

  register_options("autofix", {option_group<AutofixOptions>()});
  m.def(
      "autofix",
      [](const Strands& strands, const TriMesh* head, py::kwargs kwargs) {
        AutofixOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        AutofixReport report;
        Strands out;
        {
          py::gil_scoped_release release;
          std::optional<MeshDistance> scalp;
          if (head) scalp.emplace(*head);
          options.scalp = scalp ? &*scalp : nullptr;
          out = autofix(strands, options, &report);
        }
        return py::make_tuple(std::move(out), report_dict(report));
      },
      py::arg("strands"), py::arg("head") = py::none(),
      "Repairs NaN/duplicate points, drops empty strands, orders strands root first (strands/autofix.h); "
      "head: an optional scalp mesh. Returns (strands, report).");

  register_options("penetration", {option_group<PenetrationOptions>()});
  m.def(
      "penetration",
      [](const Strands& strands, const TriMesh& head, bool fix, py::kwargs kwargs) {
        PenetrationOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        PenetrationReport report;
        Strands out;
        {
          py::gil_scoped_release release;
          const MeshDistance distance(head);
          if (fix) {
            out = strands;
            report = push_out_penetrations(out, distance, options);
          } else {
            report = find_penetrations(strands, distance, options);
          }
        }
        if (fix) return py::object(py::make_tuple(std::move(out), report_dict(report)));
        return report_dict(report);
      },
      py::arg("strands"), py::arg("head"), py::arg("fix") = false,
      "Strand points inside (or within margin of) a head mesh (strands/penetration.h): the report; with "
      "fix=True, (strands pushed out, report).");

  register_options("tubify", {option_group<TubifyOptions>()});
  m.def(
      "tubify",
      [](const Strands& strands, py::kwargs kwargs) {
        TubifyOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        py::gil_scoped_release release;
        return tubify(strands, options);
      },
      py::arg("strands"), "Every strand as a closed tube (Chen et al.'s naive baseline; strands/tubify.h).");

  m.def(
      "stats",
      [](const Strands& strands) {
        StrandStats stats;
        {
          py::gil_scoped_release release;
          stats = compute_strand_stats(strands);
        }
        py::dict out = py_from_json(to_json(strand_stats_fields(stats)));
        out["unit"] = std::string(unit_name(stats.unit));
        return out;
      },
      py::arg("strands"),
      "Counts, length and segment distributions, curvature (strands/strand_stats.h) as a flat dict "
      "(\"strand_length.mean\", ...); lengths in the strands' unit, angles in degrees.");
  m.def(
      "measure",
      [](const Strands& strands) {
        std::vector<StrandMeasures> ms;
        {
          py::gil_scoped_release release;
          ms = measure_strands(strands);
        }
        return measures_dict(ms);
      },
      py::arg("strands"),
      "Per-strand measures as arrays of one entry per strand: length, mean_curvature (1/unit), "
      "max_turning_angle (degrees), ... (strands/strand_stats.h).");

  register_options("generate", {option_group<HairstyleOptions>(), option_group<ParametricHeadOptions>("head_options")});
  m.def(
      "generate",
      [](const TriMesh* head, py::kwargs kwargs) {
        const auto groups = split_kwargs(kwargs, {"head_options"});
        HairstyleOptions options;
        apply_options(options, group_json(groups, ""), "");
        if (head) {
          MeshHeadOptions head_options;
          apply_options(head_options, group_json(groups, "head_options"), "head_options");
          py::gil_scoped_release release;
          return generate_hairstyle(options, *head, head_options);
        }
        ParametricHeadOptions head_options;
        apply_options(head_options, group_json(groups, "head_options"), "head_options");
        py::gil_scoped_release release;
        return generate_hairstyle(options, ParametricHead(head_options));
      },
      py::arg("head") = py::none(),
      "Grows a procedural hairstyle (strands/hairstyle_generator.h), in cm, +y up, +z front: on the built-in "
      "parametric head, or on `head` (a TriMesh). head_options: ParametricHeadOptions (or MeshHeadOptions "
      "with a head mesh).");

  register_options("head_mesh", {option_group<ParametricHeadOptions>()});
  m.def(
      "head_mesh",
      [](int resolution, py::kwargs kwargs) {
        ParametricHeadOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        if (resolution < 1 || resolution > 512)
          throw InvalidArgument("resolution", "must be in [1, 512], got " + std::to_string(resolution),
                                InvalidArgument::kSentence);
        py::gil_scoped_release release;
        return ParametricHead(options).mesh(resolution);
      },
      py::arg("resolution") = 48,
      "The built-in parametric head as a closed mesh (cm; 20 resolution^2 faces), the head generate() grows on.");
}

}  // namespace hairfab::python
