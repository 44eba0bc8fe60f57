// Hair appearance from one flash photo (Bonneel et al. 2009; appearance/):
// the colour feature and its earth mover's distance, the database build and
// the estimate, with the CLI's JSON as a dict.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.h"
#include "hairfab/appearance/appearance_database.h"
#include "hairfab/appearance/appearance_estimate.h"
#include "hairfab/appearance/earth_movers_distance.h"
#include "hairfab/appearance/hair_feature.h"

namespace hairfab::python {
namespace fs = std::filesystem;
namespace {

py::dict signature_dict(const ColorSignature& s) {
  py::array_t<float> colors({s.size(), std::size_t(3)}), weights(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    for (int c = 0; c < 3; ++c) colors.mutable_at(k, c) = s.colors[k][c];
    weights.mutable_at(k) = s.weights[k];
  }
  py::dict out;
  out["colors"] = colors, out["weights"] = weights;
  return out;
}

ColorSignature signature_from(py::handle value, const std::string& what) {
  if (!py::isinstance<py::dict>(value))
    throw InvalidArgument(what, "must be a dict with 'colors' (K, 3) and 'weights' (K,)",
                          InvalidArgument::kSentence);
  const py::dict d = py::reinterpret_borrow<py::dict>(value);
  if (!d.contains("colors") || !d.contains("weights"))
    throw InvalidArgument(what, "needs 'colors' and 'weights'", InvalidArgument::kSentence);
  const auto colors = float_rows(d["colors"], 3, what + "['colors']");
  const auto weights = float_rows(d["weights"], 0, what + "['weights']");
  if (colors.shape(0) != weights.shape(0))
    throw InvalidArgument(what, "has as many colours as weights", InvalidArgument::kSentence);
  ColorSignature s;
  for (py::ssize_t k = 0; k < colors.shape(0); ++k) {
    s.colors.emplace_back(colors.at(k, 0), colors.at(k, 1), colors.at(k, 2));
    s.weights.push_back(weights.at(k));
  }
  validate_signature(s, what);
  return s;
}

std::optional<PixelRect> rect_from(py::handle value, const std::string& what) {
  if (value.is_none()) return std::nullopt;
  const auto v = value.cast<std::vector<int>>();
  if (v.size() != 4)
    throw InvalidArgument(what, "must be (x, y, width, height)", InvalidArgument::kSentence);
  return PixelRect{v[0], v[1], v[2], v[3]};
}

}  // namespace

void bind_appearance(py::module_& m) {
  register_options("color_signature", {option_group<HairFeatureOptions>()});
  m.def(
      "color_signature",
      [](py::handle image, py::handle mask, py::kwargs kwargs) {
        HairFeatureOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        const Image rgb = array_to_image(image, "image");
        const Image m = mask.is_none() ? blue_background_mask(rgb) : array_to_image(mask, "mask");
        ColorSignature s;
        {
          py::gil_scoped_release release;
          s = hair_color_signature(rgb, m, options);
        }
        return signature_dict(s);
      },
      py::arg("image"), py::arg("mask") = py::none(),
      "Linear RGB image (H, W, 3) -> {'colors': (K, 3) Lab centres, 'weights': (K,)}: Bonneel et al. "
      "2009's luminance-reweighted colour distribution (k-means, sec. 4.1) of the pixels where mask > 0.5 "
      "(default: the database's blue-background rule). Options: hairfab.options('color_signature').");

  m.def(
      "earth_movers_distance",
      [](py::handle a, py::handle b) {
        return earth_movers_distance(signature_from(a, "a"), signature_from(b, "b"));
      },
      py::arg("a"), py::arg("b"),
      "Exact earth mover's distance between two colour signatures (dicts of color_signature), "
      "Euclidean Lab ground distance (appearance/earth_movers_distance.h).");

  register_options("build_appearance_db", {option_group<AppearanceDatabaseOptions>()});
  m.def(
      "build_appearance_db",
      [](const Strands& strands, const fs::path& output, const TriMesh* head, bool resume,
         const std::string& name, py::kwargs kwargs) {
        AppearanceDatabase db;
        if (resume) {
          db = read_appearance_database(output);
        } else {
          apply_options(db.options, group_json(split_kwargs(kwargs), ""), "");
          db.hairstyle.name = name.empty() ? output.stem().string() : name;
          db.hairstyle.strands = strands.num_strands();
          db.hairstyle.points = strands.num_points();
          db.hairstyle.fingerprint = appearance_fingerprint(strands);
        }
        Report report;
        {
          py::gil_scoped_release release;
          AppearanceBuildCallbacks callbacks;
          callbacks.checkpoint = [&](const AppearanceDatabase& d) {
            write_appearance_database(d, output);
          };
          build_appearance_database(db, strands, head, callbacks, &report);
        }
        return report_dict(report);
      },
      py::arg("strands"), py::arg("output"), py::arg("head") = nullptr, py::arg("resume") = false,
      py::arg("name") = "",
      "Render the appearance database of a hairstyle into `output` (.hfdb; resumable with "
      "resume=True, which keeps the file's options) -> report dict (Bonneel et al. 2009 sec. 4.2; "
      "appearance/appearance_database.h). Options: hairfab.options('build_appearance_db') "
      "(samples=5000, configurations=24, width=640, height=480, ...).");

  m.def(
      "read_appearance_db",
      [](const fs::path& path) {
        const AppearanceDatabase db = read_appearance_database(path);
        const std::size_t n = db.samples.size();
        py::array_t<float> params({n, std::size_t(6)});
        py::array_t<std::int32_t> configuration(n);
        for (std::size_t i = 0; i < n; ++i) {
          const AppearanceParams& p = db.samples[i].params;
          const float v[6] = {p.eumelanin_hat, p.pheomelanin_hat, p.alpha_r_deg,
                              p.alpha_tt_deg,  p.alpha_trt_deg,   p.noise};
          for (int k = 0; k < 6; ++k) params.mutable_at(i, k) = v[k];
          configuration.mutable_at(i) = db.samples[i].configuration;
        }
        py::dict out;
        out["format_version"] = db.format_version;
        out["renderer_version"] = db.renderer_version;
        out["hairstyle"] = py_from_json(to_json(db.hairstyle));
        out["options"] = py_from_json(to_json(db.options));
        out["complete"] = db.complete();
        out["params"] = params;  // eumelanin_hat, pheomelanin_hat, alpha_r/tt/trt_deg, noise
        out["configuration"] = configuration;
        py::list features;
        for (const AppearanceSample& s : db.samples) features.append(signature_dict(s.feature));
        out["features"] = features;
        return out;
      },
      py::arg("path"),
      "An appearance database (.hfdb) -> dict: header (hairstyle, options, versions), params (N, 6: "
      "eumelanin_hat, pheomelanin_hat, alpha_r_deg, alpha_tt_deg, alpha_trt_deg, noise), "
      "configuration (N,), features (colour signatures).");

  register_options("estimate_appearance", {option_group<PhotoPreprocessOptions>("photo"),
                                           option_group<AppearanceRefineOptions>("refine")});
  m.def(
      "estimate_appearance",
      [](py::handle image_in, const std::vector<std::string>& databases, py::handle mask,
         py::handle mask_rect, py::handle gray_card, bool linear, std::size_t top_k, bool refine,
         const std::string& hair, const std::string& head, py::kwargs kwargs) {
        const auto groups = split_kwargs(kwargs, {"photo", "refine"});
        AppearanceEstimateRequest request;
        if (!group_json(groups, "").empty()) throw_undeclared("estimate_appearance (use photo= or refine=)");
        apply_options(request.photo_options, group_json(groups, "photo"), "photo");
        apply_options(request.refine_options, group_json(groups, "refine"), "refine");
        const Image image = array_to_image(image_in, "image");
        std::optional<Image> m;
        if (!mask.is_none()) m = array_to_image(mask, "mask");
        request.photo = &image;
        request.encoding = linear ? PhotoEncoding::kLinear : PhotoEncoding::kSrgb;
        request.mask = m ? &*m : nullptr;
        request.mask_rect = rect_from(mask_rect, "mask_rect");
        request.gray_card = rect_from(gray_card, "gray_card");
        request.top_k = top_k;
        request.refine = refine;
        request.hairstyle = [&](const AppearanceDatabase& db) {
          return read_appearance_hairstyle(db, hair, head);
        };
        Json j;
        {
          py::gil_scoped_release release;
          std::vector<AppearanceDatabase> dbs;
          for (const std::string& path : databases) dbs.push_back(read_appearance_database(path));
          const AppearanceEstimate e = estimate_appearance(dbs, request);
          j = appearance_estimate_json(e, dbs, databases, hair, head);
        }
        return py_from_json(j);
      },
      py::arg("image"), py::arg("databases"), py::arg("mask") = py::none(),
      py::arg("mask_rect") = py::none(), py::arg("gray_card") = py::none(), py::arg("linear") = false,
      py::arg("top_k") = 5, py::arg("refine") = false, py::arg("hair") = "", py::arg("head") = "",
      "image: the photo (H, W, 3; sRGB-encoded unless linear=True) + database paths -> the estimate as a dict, "
      "the JSON of `hairfab appearance estimate` (Bonneel et al. 2009 sec. 4.3-4.4; "
      "appearance/appearance_estimate.h). mask: hair mask of the photo's size, or mask_rect "
      "(x, y, w, h) for GrabCut; gray_card (x, y, w, h). Options: hairfab.options('estimate_appearance') "
      "(photo={...}, refine={'max_evaluations': 120, ...}).");
}

}  // namespace hairfab::python
