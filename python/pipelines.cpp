// The printable pipeline (printable/make_printable.h), the printability
// check (geometry/printability.h) and the fidelity metrics
// (printable/metrics.h). Reports come back as dicts through hairfab::to_json,
// with the same keys as the CLI's --report / --json.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/printable/metrics.h"
#include "hairfab/io/capture_folder.h"
#include "hairfab/stylize/stylize_image.h"
#include "hairfab/stylize/stylize_mesh.h"
#include "hairfab/mvs/grow_strands.h"
#include "hairfab/mvs/mvs_evaluation.h"
#include "hairfab/mvs/reconstruct_hair.h"
#include "hairfab/orient/orientation_field.h"

namespace hairfab::python {
namespace fs = std::filesystem;

void bind_pipelines(py::module_& m) {
  register_options("printable", {option_group<PrintableOptions>()});
  m.def(
      "printable",
      [](const Strands& strands, const TriMesh* head, py::kwargs kwargs) {
        PrintableOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        PrintableReport report;
        TriMesh mesh;
        std::optional<std::string> not_printable;
        {
          py::gil_scoped_release release;
          try {
            mesh = make_printable(strands, head, options, &report);
          } catch (const NotPrintableError& e) {
            not_printable = e.what();  // raised below, with the report, once the GIL is back
          }
        }
        if (not_printable) raise_not_printable(*not_printable, report_dict(report));
        return py::make_tuple(std::move(mesh), report_dict(report));
      },
      py::arg("strands"), py::arg("head") = py::none(),
      "Strands (+ head mesh in the same frame) -> (closed 2-manifold printable TriMesh with a direction "
      "field, report dict) (alpha wrap by default, Chen et al. with method='chen'; printable/make_printable.h). Options: hairfab.options('printable'). "
      "Raises NotPrintableError (with .report) when the output fails the check even after repair.");

  register_options("check", {option_group<PrintabilityOptions>()});
  m.def(
      "check",
      [](const TriMesh& mesh, py::kwargs kwargs) {
        PrintabilityOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        PrintabilityReport report;
        {
          py::gil_scoped_release release;
          report = check_printability(mesh, options);
        }
        return report_dict(report);
      },
      py::arg("mesh"),
      "The checks of a print service (closed, manifold, oriented, no self-intersections, wall thickness at "
      "print size) as a dict with 'printable' (geometry/printability.h).");

  register_options("stylize_image", {option_group<StylizeImageOptions>()});
  m.def(
      "stylize_image",
      [](py::handle image, py::object mask, py::kwargs kwargs) {
        StylizeImageOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        const Image input = array_to_image(image, "image");
        std::optional<Image> m;
        if (!mask.is_none()) m = array_to_image(mask, "mask");
        Image out;
        {
          py::gil_scoped_release release;
          out = stylize_image(input, options, m ? &*m : nullptr);
        }
        return image_to_array(std::move(out));
      },
      py::arg("image"), py::arg("mask") = py::none(),
      "Echevarria et al. 2014's 2D stylization (structure tensor, flow-guided LIC, shock filter; "
      "stylize/stylize_image.h) of an (H, W, 3) float image in [0, 1]; mask: (H, W), > 0.5 = hair. "
      "Options: hairfab.options('stylize_image') (iterations=2, lic={'sigma_t': 6}, ...).");
  m.def(
      "orientation_map",
      [](py::handle image, double sigma_d) {
        const Image input = array_to_image(image, "image");
        Image out;
        {
          py::gil_scoped_release release;
          out = orientation_map(structure_tensor(input, {.sigma_d = sigma_d}));
        }
        return image_to_array(std::move(out));
      },
      py::arg("image"), py::arg("sigma_d") = 4.0,
      "(H, W, 3) orientation map (angle in [0, pi) counter-clockwise on screen, anisotropy, valid) of the "
      "smoothed structure tensor (orient/structure_tensor.h), the layout of capture's orientation maps.");

  register_options("stylize", {option_group<StylizeMeshOptions>()});
  m.def(
      "stylize",
      [](const TriMesh& proxy, const fs::path& scene, const std::string& masks, const std::string& profile,
         py::kwargs kwargs) {
        StylizeMeshOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        if (!profile.empty()) {  // as the CLI's --profile: box, sine or a profile file
          if (const auto p = parse_enum<WispProfile>(profile); p && *p != WispProfile::kCurve) {
            options.displacement.profile = *p;
          } else {
            options.displacement.profile = WispProfile::kCurve;
            options.displacement.curve = read_wisp_profile(profile);
          }
        }
        StylizeMeshResult result;
        {
          py::gil_scoped_release release;
          const io::CaptureFolder capture = io::read_capture_folder(scene, {.masks_dir = fs::path(masks)});
          std::vector<Camera> cameras;
          for (const View& v : capture.scene.views) cameras.push_back(v.camera);
          result = stylize_mesh(proxy, cameras, capture.images, capture.masks, options);
        }
        return py::make_tuple(std::move(result.mesh), report_dict(result.report));
      },
      py::arg("mesh"), py::arg("scene"), py::arg("masks") = "", py::arg("profile") = "",
      "Proxy TriMesh (closed; hair = its hair_mask) + capture folder (sparse/0, images/, masks/) -> "
      "(stylized, colored, displaced TriMesh, report dict) (Echevarria et al. 2014; "
      "profile: box, sine or a wisp profile file, as the CLI's --profile; "
      "stylize/stylize_mesh.h). Options: hairfab.options('stylize') (iterations=3, "
      "displacement={'phi_mm': 3}, geometry=False, ...).");

  register_options("orientation_field", {option_group<OrientationFieldOptions>()});
  m.def(
      "orientation_field",
      [](py::handle image, py::handle mask, py::kwargs kwargs) {
        OrientationFieldOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        const Image input = array_to_image(image, "image");
        std::optional<Image> m;
        if (!mask.is_none()) m = array_to_image(mask, "mask");
        std::vector<Image> levels;
        {
          py::gil_scoped_release release;
          levels = orientation_pyramid(input, m ? &*m : nullptr, options);
        }
        py::list out;
        for (Image& level : levels) out.append(image_to_array(std::move(level)));
        return out;
      },
      py::arg("image"), py::arg("mask") = py::none(),
      "List of (H_l, W_l, 3) orientation fields (angle in [0, pi) counter-clockwise on screen, confidence, "
      "valid), level 0 at full size, then halved: Luo et al. 2012's oriented DoG bank "
      "(orient/orientation_field.h). Options: hairfab.options('orientation_field') (orientations=180, levels=3).");

  register_options("mvs", {option_group<MvsOptions>()});
  m.def(
      "mvs",
      // Optional folders as strings: pybind11 turns an empty fs::path default
      // into pathlib's Path('') == '.', which would name the current folder.
      [](const fs::path& capture, const std::string& masks, const std::vector<int>& views, const std::string& truth,
         const std::string& oracle, const TriMesh* head, py::kwargs kwargs) {
        MvsOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        MvsResult result;
        std::optional<Strands> strands;
        LengthUnit unit = LengthUnit::kUnknown;
        {
          py::gil_scoped_release release;
          const MvsInput input = read_mvs_capture(capture, masks, views, oracle);
          unit = input.unit;
          result = reconstruct_hair(input, options);
          if (head) strands = grow_strands(result.points, *head, input.unit, options.strands);
          if (!truth.empty()) evaluate_mvs(result, read_mvs_truth(fs::path(truth), input.scene));
        }
        const std::size_t n = result.points.size();
        py::array_t<float> positions({n, std::size_t(3)}), normals({n, std::size_t(3)}),
            directions({n, std::size_t(3)}), confidence(n);
        py::array_t<std::int32_t> view(n);
        for (std::size_t i = 0; i < n; ++i) {
          const HairPoint& p = result.points[i];
          for (int k = 0; k < 3; ++k) {
            positions.mutable_at(i, k) = p.position[k];
            normals.mutable_at(i, k) = p.normal[k];
            directions.mutable_at(i, k) = p.direction[k];
          }
          confidence.mutable_at(i) = p.confidence;
          view.mutable_at(i) = p.view;
        }
        py::dict out;
        out["positions"] = positions, out["normals"] = normals, out["directions"] = directions;
        out["confidence"] = confidence, out["view"] = view;
        py::list depths;
        for (Image& d : result.depths) {
          if (d.empty()) depths.append(py::none());
          else depths.append(image_to_array(std::move(d)));
        }
        out["depths"] = depths;
        out["mesh"] = std::move(result.mesh);
        out["strands"] = strands ? py::cast(std::move(*strands)) : py::none();
        out["unit"] = std::string(unit_name(unit));
        out["report"] = report_dict(result.report);
        return out;
      },
      py::arg("capture"), py::arg("masks") = "", py::arg("views") = std::vector<int>{}, py::arg("truth") = "",
      py::arg("oracle") = "", py::arg("head") = nullptr,
      "Capture folder (sparse/0, images/, masks/) -> dict of the oriented hair points (positions, normals, "
      "directions, confidence, view: numpy arrays), depths (per view, None for non-references), mesh "
      "(screened Poisson), strands (grown from `head`'s scalp when head is given), report (with the truth "
      "metrics when truth= names a synthetic capture) (Luo et al. 2012; mvs/reconstruct_hair.h). Options: "
      "hairfab.options('mvs') (method='ncc', depth={'labels': 64}, scale=0.5, ...).");

  register_options("compare", {option_group<FidelityOptions>()});
  m.def(
      "compare",
      [](const TriMesh& mesh, const Strands& strands, py::kwargs kwargs) {
        FidelityOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        FidelityMetrics metrics;
        {
          py::gil_scoped_release release;
          metrics = measure_fidelity(mesh, strands, options);
        }
        return report_dict(metrics);
      },
      py::arg("mesh"), py::arg("strands"),
      "Fidelity of a mesh to strands in the same frame: strand-surface distances (Chen et al. sec. 5), "
      "reverse distances, Hausdorff, direction agreement (printable/metrics.h).");
}

}  // namespace hairfab::python
