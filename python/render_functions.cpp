// hairfab.render (render/hair_renderer.h,
// mesh_renderer.h, framing.h) and hairfab.capture (render/capture_rig.h,
// synthetic_capture.h), as `hairfab render` and `hairfab capture` do them.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <filesystem>

#include "bindings.h"
#include "hairfab/render/capture_rig.h"
#include "hairfab/render/framing.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/mesh_renderer.h"
#include "hairfab/render/synthetic_capture.h"
#include "hairfab/util/timer.h"

namespace hairfab::python {
namespace {

namespace fs = std::filesystem;

// The camera of a render: the given one, or one framing [lo, hi] from a
// named side ("front", "back", "left", "right", "top") or a direction.
Camera render_camera(const std::optional<Camera>& camera, py::handle view, int width, int height,
                     const FramingOptions& framing, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  if (camera) return *camera;
  Eigen::Vector3d direction;
  if (py::isinstance<py::str>(view)) {
    const auto d = view_direction(view.cast<std::string>());
    if (!d)
      throw InvalidArgument("view", "expects front, back, left, right, top or a direction (x, y, z), got '" +
                                        view.cast<std::string>() + "'");
    direction = *d;
  } else {
    const auto a = double_array(view, {3}, "view");
    direction = {a.at(0), a.at(1), a.at(2)};
  }
  return frame_box(lo, hi, direction, width, height, framing);
}

py::array rgb_of(Image&& image) {
  if (image.channels == 3) return image_to_array(std::move(image));
  Image rgb(image.width, image.height, 3);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = image.at(x, y, std::min(c, image.channels - 1));
  return image_to_array(std::move(rgb));
}

}  // namespace

void bind_render(py::module_& m) {
  register_options("render", {option_group<HairRenderOptions>(), option_group<HairSceneOptions>("scene"),
                              option_group<FramingOptions>("framing")});
  register_options("render_mesh", {option_group<MeshRenderOptions>(), option_group<FramingOptions>("framing")});
  m.def(
      "render",
      [](py::object subject, const TriMesh* head, std::optional<Camera> camera, py::object view, int width, int height,
         bool return_alpha, py::kwargs kwargs) {
        if (py::isinstance<TriMesh>(subject)) {
          if (head) throw InvalidArgument("head", "applies to strands, not meshes");
          const auto groups = split_kwargs(kwargs, {"framing"});
          MeshRenderOptions options;
          apply_options(options, group_json(groups, ""), "");
          FramingOptions framing;
          apply_options(framing, group_json(groups, "framing"), "framing");
          const TriMesh& mesh = subject.cast<const TriMesh&>();
          const auto [lo, hi] = mesh.bounds();
          const Camera cam = render_camera(camera, view, width, height, framing, lo.cast<double>(), hi.cast<double>());
          Image image;
          {
            py::gil_scoped_release release;
            image = render_mesh(mesh, cam, options);
          }
          Image alpha(image.width, image.height, 1);
          for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) alpha.at(x, y) = image.at(x, y, 3);
          py::array rgb = rgb_of(std::move(image));
          if (return_alpha) return py::object(py::make_tuple(rgb, image_to_array(std::move(alpha))));
          return py::object(rgb);
        }
        const Strands& strands = subject.cast<const Strands&>();
        const auto groups = split_kwargs(kwargs, {"scene", "framing"});
        HairRenderOptions options;
        apply_options(options, group_json(groups, ""), "");
        HairSceneOptions scene_options;
        apply_options(scene_options, group_json(groups, "scene"), "scene");
        FramingOptions framing;
        apply_options(framing, group_json(groups, "framing"), "framing");
        HairImage image;
        {
          py::gil_scoped_release release;
          const HairScene scene(strands, head, scene_options);
          const auto [lo, hi] = scene.bounds();
          Camera cam;
          {
            py::gil_scoped_acquire acquire;  // the view may be a Python sequence
            cam = render_camera(camera, view, width, height, framing, lo.cast<double>(), hi.cast<double>());
          }
          image = render_hair(scene, cam, options);
        }
        py::array rgb = image_to_array(std::move(image.color));
        if (return_alpha) return py::object(py::make_tuple(rgb, image_to_array(std::move(image.hair_alpha))));
        return py::object(rgb);
      },
      py::arg("subject"), py::arg("head") = py::none(), py::arg("camera") = py::none(), py::arg("view") = "front",
      py::arg("width") = 640, py::arg("height") = 480, py::arg("return_alpha") = false,
      R"(Renders Strands (flash-lit hair: dual scattering or path tracing, Marschner or Chiang fibres, optional
head mesh) or a TriMesh (preview) into a linear RGB float32 array of shape (height, width, 3).

camera: a Camera, or None to frame the subject from `view` (front, back, left, right, top or a
direction) at width x height. Options: hairfab.options('render') for strands (fibre geometry under
scene=..., framing under framing=...), hairfab.options('render_mesh') for meshes. The fibre radius
defaults to Bonneel et al.'s 120 um, as `hairfab render`. return_alpha=True: (rgb, coverage (H, W)).)");

  register_options("capture", {option_group<SyntheticCaptureOptions>(), option_group<CaptureRigOptions>("cameras"),
                               option_group<HairSceneOptions>("scene")});
  m.def(
      "capture",
      [](const Strands& strands, const fs::path& output, const TriMesh* head, const std::string& rig_name,
         py::kwargs kwargs) {
        const auto rig = parse_capture_rig(rig_name);
        if (!rig) throw InvalidArgument("rig", "expects ring8, tpose32 or dome40, got '" + rig_name + "'");
        const auto groups = split_kwargs(kwargs, {"cameras", "scene"});
        SyntheticCaptureOptions options;
        apply_options(options, group_json(groups, ""), "");
        CaptureRigOptions rig_options;
        apply_options(rig_options, group_json(groups, "cameras"), "cameras");
        HairSceneOptions scene_options;
        apply_options(scene_options, group_json(groups, "scene"), "scene");
        if (strands.empty()) throw InvalidData("capture: the strands are empty");

        Scene cameras;
        double seconds = 0;
        {
          py::gil_scoped_release release;
          const HairScene scene(strands, head, scene_options);
          // Frame the hair and the head together.
          const auto [lo, hi] = scene.bounds();
          cameras = make_capture_rig(*rig, lo.cast<double>(), hi.cast<double>(), rig_options);
          const Timer timer;
          write_synthetic_capture(scene, strands, head, cameras, options, output);  // as `hairfab capture`
          seconds = timer.seconds();
        }
        py::dict summary;
        summary["directory"] = output;
        summary["rig"] = std::string(capture_rig_name(*rig));
        summary["views"] = cameras.views.size();
        summary["width"] = rig_options.width;
        summary["height"] = rig_options.height;
        summary["images"] = options.render_images;
        summary["samples_per_pixel"] = options.render.samples_per_pixel_for(options.render.integrator);
        summary["strands"] = strands.num_strands();
        summary["seconds"] = seconds;
        summary["scene"] = cameras;
        return summary;
      },
      py::arg("strands"), py::arg("output"), py::arg("head") = py::none(), py::arg("rig") = "ring8",
      R"(Writes a synthetic multi-view capture of the strands into the folder `output`, as `hairfab capture`:
images/ (flash-lit sRGB PNG), masks/, depth/, normals/, orientation/ (EXR ground truth), sparse/0/ (COLMAP
text cameras), strands.data and head.obj. rig: ring8, tpose32 or dome40. Options:
hairfab.options('capture'): the photographs' (render.*), the cameras' (cameras=..., e.g. width, height)
and the fibres' (scene=...). Returns a summary dict whose 'scene' is the rig as a Scene.)");
}

}  // namespace hairfab::python
