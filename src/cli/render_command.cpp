// hairfab render INPUT -o OUT.(png|exr): a picture of strands (path-traced
// hair, Marschner or Chiang fibres, flash-lit, optional head) or of a mesh
// (per-vertex colours, headlight + shadowed key light) from a named view,
// an explicit camera or a view of a COLMAP scene.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "command.h"
#include "hair_flags.h"
#include "hairfab/core/image.h"
#include "hairfab/io/colmap.h"
#include "hairfab/io/image_io.h"
#include "hairfab/render/dual_scattering.h"
#include "hairfab/render/framing.h"
#include "hairfab/render/hair_renderer.h"
#include "hairfab/render/mesh_renderer.h"
#include "option_flags.h"

namespace hairfab::cli {
namespace {

// What `hairfab render` sets from declared fields: the hair render (model,
// integrator, lights, samples, exposure, seed), the fibres (radius, curve),
// the framing (field of view) and the mesh preview (shadows, shading).
// --set takes their dotted paths (render.marschner.eta=1.6).
struct RenderSettings {
  HairRenderOptions render;
  HairSceneOptions scene;
  FramingOptions framing;
  MeshRenderOptions mesh_render;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("render", s.render);
    v("scene", s.scene);
    v("framing", s.framing);
    v("mesh_render", s.mesh_render);
  }
};

// The camera of a render: a view of a COLMAP scene, an explicit one, or one
// framing [lo, hi] from a named side (FramingOptions, whose --fov is bound
// from its declaration).
struct CameraFlags {
  std::string res = "640x480", view = "front", camera, target, scene;

  void add(CLI::App& app) {
    app.add_option("--res", res, "Resolution WIDTHxHEIGHT")->capture_default_str();
    app.add_option("--view", view,
                   "front|back|left|right|top (framed on the input), or with --scene the index "
                   "of a view")
        ->capture_default_str();
    app.add_option("--camera", camera, "Camera position x,y,z (looks at --target)");
    app.add_option("--target", target, "Point the --camera looks at (default: the centre)");
    app.add_option("--scene", scene,
                   "COLMAP model folder (cameras.bin, images.bin or cameras.txt, images.txt): "
                   "render view --view N with its camera");
  }

  // Checks what can be checked before the input is read.
  void check() const {
    parse_resolution(res);
    if (!scene.empty() && !camera.empty()) throw UsageError("--scene and --camera exclude each other");
    if (scene.empty() && camera.empty() && !view_direction(view))
      throw UsageError("--view: expected front, back, left, right or top, got '" + view + "'");
    if (!scene.empty()) view_index();
  }

  std::size_t view_index() const {
    char* end = nullptr;
    const unsigned long v = std::strtoul(view.c_str(), &end, 10);
    if (view.empty() || *end != '\0' || view[0] == '-')
      throw UsageError("--view: with --scene, the index of a view, got '" + view + "'");
    return v;
  }

  Camera make(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
              const FramingOptions& framing) const {
    const auto [w, h] = parse_resolution(res);
    if (!scene.empty()) {
      const Scene sc = io::read_colmap_model(scene);
      const std::size_t index = view_index();
      if (index >= sc.views.size())
        throw UsageError("--view: index " + std::to_string(index) + " is out of range, " + scene +
                         " has " + std::to_string(sc.views.size()) + " views");
      return sc.views[index].camera;
    }
    if (!camera.empty()) {
      const Eigen::Vector3d eye = parse_vec3(camera, "--camera");
      const Eigen::Vector3d at = target.empty() ? Eigen::Vector3d(0.5 * (lo + hi))
                                                : parse_vec3(target, "--target");
      if (!((eye - at).norm() > 0)) throw UsageError("--camera equals --target");
      return Camera::look_at(eye, at, framing.up, framing.vertical_fov_deg, w, h);
    }
    return frame_box(lo, hi, *view_direction(view), w, h, framing);
  }
};

}  // namespace

Command make_render_command() {
  struct Opts {
    std::string input, output, mask, background, head;
    StrandReadFlags read;  // its --from also names a mesh format
    RenderSettings settings;
    CameraFlags camera;
    HairLookFlags look;
  };
  auto o = std::make_shared<Opts>();
  return {"render",
          "Render strands (path-traced hair, flash-lit) or a mesh (preview) to PNG or EXR",
          [o](CLI::App& app) {
            app.add_option("input", o->input, "Strand file or mesh")->required();
            o->read.add(app, "Input format, overriding the extension (strands or mesh)");
            app.add_option("-o,--output", o->output,
                           "Image: .png (sRGB, 8 bit) or .exr (linear float)")
                ->required();
            o->camera.add(app);
            // --model, --integrator, --flash-elevation, --spp, --bounces,
            // --exposure, --seed, --curve, --radius, --fov, --no-shadows, --flat.
            bind_option_flags(app, o->settings);
            bind_set_flag(app, o->settings, "render");
            app.add_option("--background", o->background,
                           "Background colour #rrggbb (default: blue for strands, as Bonneel et "
                           "al.'s dataset; white for meshes)");
            app.add_option("--mask", o->mask,
                           "Also write the coverage as a gray image (strands: the hair mask)");
            app.add_option("--head", o->head, "Strands: a head mesh to render with the hair");
            o->look.add(app);
            return [o, &app] {
              o->camera.check();
              RenderSettings& st = o->settings;
              std::optional<Eigen::Vector3f> background;
              if (!o->background.empty()) background = parse_color(o->background, "--background");
              // PLY and OBJ hold either: their content decides (a point
              // list read with --points-per-strand is strands).
              bool mesh_input = o->read.from == "stl" || o->read.from == "3mf";
              if (!mesh_input && o->read.points_per_strand == 0 &&
                  (o->read.from.empty() || o->read.from == "ply" || o->read.from == "obj"))
                mesh_input = io::detect_content(o->input) == io::FileContent::kMesh;
              else if (!mesh_input)
                strand_format_flag(o->read.from, "--from");  // names a bad --from

              if (mesh_input) {
                if (!o->head.empty()) throw UsageError("--head applies to strands, not meshes");
                for (const std::string& flag : o->look.given(app))
                  throw UsageError(flag + " applies to strands, not meshes");
                MeshRenderOptions& ro = st.mesh_render;
                // --spp is the hair render's field; a mesh takes it when given.
                if (st.render.samples_per_pixel) {
                  if (*st.render.samples_per_pixel > 1024)
                    throw UsageError("--spp: at most 1024 for meshes");
                  ro.samples_per_pixel = *st.render.samples_per_pixel;
                }
                if (background) ro.background = *background;
                if (!o->look.color.empty()) ro.base_color = parse_color(o->look.color, "--color");
                const TriMesh mesh = io::read_mesh(o->input, mesh_format_flag(o->read.from, "--from"));
                const auto [lo, hi] = mesh.bounds();
                const Camera camera =
                    o->camera.make(lo.cast<double>(), hi.cast<double>(), st.framing);
                const Image image = render_mesh(mesh, camera, ro);
                Image alpha(image.width, image.height, 1);
                for (int y = 0; y < image.height; ++y)
                  for (int x = 0; x < image.width; ++x) alpha.at(x, y) = image.at(x, y, 3);
                io::write_linear_image(image, o->output, st.render.exposure);
                if (!o->mask.empty()) io::write_image(alpha, o->mask);
                say("wrote " + o->output + " (" + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + ", " + std::to_string(mesh.num_faces()) +
                    " faces)");
                return 0;
              }

              HairRenderOptions& ho = st.render;
              if (background) ho.background = *background;
              o->look.apply(ho);
              const Strands strands =
                  o->look.prepare(o->read.read(o->input), ho.seed);
              std::optional<TriMesh> head;
              if (!o->head.empty()) head = io::read_mesh(o->head);
              const HairScene scene(strands, head ? &*head : nullptr, st.scene);
              const auto [lo, hi] = scene.bounds();
              const Camera camera =
                  o->camera.make(lo.cast<double>(), hi.cast<double>(), st.framing);
              const HairImage image = render_hair(scene, camera, ho);
              io::write_linear_image(image.color, o->output);  // exposure is in the render
              if (!o->mask.empty()) io::write_image(image.hair_alpha, o->mask);
              say("wrote " + o->output + " (" + std::to_string(camera.width) + "x" +
                  std::to_string(camera.height) + ", " + std::to_string(scene.num_segments()) +
                  " fibre segments, " + std::to_string(ho.samples_per_pixel_for(ho.integrator)) +
                  " spp)");
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
