// hairfab capture STRANDS -o DIR --rig ring8|tpose32|dome40: a synthetic
// multi-view capture of a hairstyle (render/capture_rig.h,
// render/synthetic_capture.h) written as a folder that COLMAP and hairfab's
// multi-view pipelines read:
//
//   DIR/images/view_XXX.png       photograph (dual scattering), sRGB 8 bit: flash-lit,
//                                 or under one fixed area light (--light fixed); against
//                                 blue, or a textured backdrop and head that SfM can
//                                 match (--backdrop textured; render/capture_studio.h)
//   DIR/masks/view_XXX.png        hair mask (pixel-centre ray hits a fibre first), 0/255
//   DIR/depth/view_XXX.exr        camera-space z of the hair surface, strands' unit, 0 = none
//   DIR/normals/view_XXX.exr      world-space unit normal of the hair surface, 0 = none
//   DIR/orientation/view_XXX.exr  (angle in [0, pi), confidence, valid): projected tangent
//   DIR/sparse/0/cameras.txt, images.txt, points3D.txt   COLMAP text model (PINHOLE),
//                                 NAME relative to DIR/images
//   DIR/strands.data              the ground-truth strands (USC-HairSalon .data)
//   DIR/head.obj                  the head, when --head is given
//
// The writer lives here rather than in render/synthetic_capture.cpp because
// the render layer does not link hairfab::io.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

#include "command.h"
#include "hair_flags.h"
#include "hairfab/io/colmap.h"
#include "hairfab/io/image_io.h"
#include "hairfab/render/capture_rig.h"
#include "hairfab/render/synthetic_capture.h"
#include "hairfab/util/timer.h"
#include "option_flags.h"

namespace hairfab::cli {
namespace {

// What `hairfab capture` sets from declared fields: the photographs (the
// hair render: model, integrator, lights, samples, exposure, seed; whether
// to take them), the fibres (radius, curve) and the rig (field of view,
// margin, elevations...). --set takes their dotted paths
// (rig.ring_high_elevation_deg=60, capture.render.chiang.beta_m=0.2).
struct CaptureSettings {
  SyntheticCaptureOptions capture;
  HairSceneOptions scene;
  CaptureRigOptions rig;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("capture", s.capture);
    v("scene", s.scene);
    v("rig", s.rig);
  }
};

}  // namespace

Command make_capture_command() {
  struct Opts {
    StrandInput input;
    std::string head, output, rig = "ring8", res;
    CaptureSettings settings;
    HairLookFlags look;
  };
  auto o = std::make_shared<Opts>();
  o->res = std::to_string(o->settings.rig.width) + "x" + std::to_string(o->settings.rig.height);
  return {"capture",
          "Synthetic multi-view capture: photographs, masks, depth, normals, orientation maps "
          "and COLMAP cameras of a hairstyle",
          [o](CLI::App& app) {
            o->input.add(app, "Strand file (the ground truth)");
            app.add_option("--head", o->head, "Head mesh, rendered and written as head.obj");
            app.add_option("-o,--output", o->output, "Output folder")->required();
            app.add_option("--rig", o->rig,
                           "ring8 (Echevarria et al. 2014: front, back, sides at 0 and 45 deg), "
                           "tpose32 (Luo et al. 2012: 8 T groups of 4, 10 deg apart), dome40 "
                           "(40 views on a hemisphere)")
                ->capture_default_str();
            // rig.width and rig.height in one flag.
            app.add_option("--res", o->res, "Resolution WIDTHxHEIGHT")->capture_default_str();
            // --fov, --spp, --model, --integrator, --bounces, --exposure,
            // --flash-elevation, --seed, --curve, --radius, --no-images,
            // --light, --backdrop.
            bind_option_flags(app, o->settings);
            bind_set_flag(app, o->settings, "capture");
            // rig.position_jitter_deg and rig.rotation_jitter_deg in one flag.
            app.add_option_function<std::string>(
                "--jitter",
                [o](const std::string& text) {
                  detail::set_from_flag("--jitter", [&] {
                    set_field(o->settings.rig, "position_jitter_deg", text, "rig");
                    set_field(o->settings.rig, "rotation_jitter_deg", text, "rig");
                  });
                },
                "Camera noise bound in degrees: each camera moves on its sphere and turns by at "
                "most "
                "this much (seeded; default 0)");
            o->look.add(app);
            return [o, &app] {
              const auto rig = parse_capture_rig(o->rig);
              if (!rig)
                throw UsageError("--rig: expected " + enum_choices<CaptureRig>() + ", got '" +
                                 o->rig + "'");
              CaptureSettings& st = o->settings;
              if (app.count("--res") > 0)
                std::tie(st.rig.width, st.rig.height) = parse_resolution(o->res);
              o->look.apply(st.capture.render);
              st.rig.seed = st.capture.render.seed;
              st.rig.validate();
              st.capture.validate();

              const Strands strands = o->look.prepare(o->input.read(), st.capture.render.seed);
              if (strands.empty())
                throw InvalidData("capture: " + o->input.path + " has no strands");
              std::optional<TriMesh> head;
              if (!o->head.empty()) head = io::read_mesh(o->head);
              const HairScene scene(strands, head ? &*head : nullptr, st.scene);
              // Frame the hair and the head together.
              const auto [lo, hi] = scene.bounds();
              const Scene cameras =
                  make_capture_rig(*rig, lo.cast<double>(), hi.cast<double>(), st.rig);

              Timer timer;
              write_synthetic_capture(scene, strands, head ? &*head : nullptr, cameras, st.capture,
                                      o->output);
              say("wrote " + o->output + ": " + std::to_string(cameras.views.size()) + " views (" +
                  std::string(capture_rig_name(*rig)) + ", " + std::to_string(st.rig.width) + "x" +
                  std::to_string(st.rig.height) + ", " +
                  std::to_string(
                      st.capture.render.samples_per_pixel_for(st.capture.render.integrator)) +
                  " spp) of " + std::to_string(strands.num_strands()) + " strands in " +
                  std::to_string(timer.seconds()) + " s");
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
