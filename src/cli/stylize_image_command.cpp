// hairfab stylize-image IMAGE -o OUT [--mask M] [--iterations N] [--orientation O.exr]:
// Echevarria et al. 2014's 2D stylization filter (stylize/stylize_image.h)
// on one photograph. The orientation map (angle, anisotropy, valid) of the
// input is the structure tensor's (orient/structure_tensor.h).
#include <cstdio>

#include "command.h"
#include "hairfab/io/image_io.h"
#include "hairfab/stylize/stylize_image.h"
#include "hairfab/util/json.h"
#include "hairfab/util/timer.h"
#include "option_flags.h"

namespace hairfab::cli {

Command make_stylize_image_command() {
  struct Opts {
    std::string input, output, mask, orientation, report;
    StylizeImageOptions settings;
  };
  auto o = std::make_shared<Opts>();
  return {"stylize-image",
          "Stylize the hair of one photo: structure tensor, flow-guided smoothing and shock filter "
          "(Echevarria et al. 2014, section 6.1)",
          [o](CLI::App& app) {
            app.add_option("image", o->input, "Photo (png, jpg or exr)")->required();
            app.add_option("-o,--output", o->output, "Stylized image (png, jpg or exr)")->required();
            app.add_option("--mask", o->mask, "Hair mask (white = hair; the rest is left as it is)");
            app.add_option("--orientation", o->orientation,
                           "Also write the input's orientation map (angle, anisotropy, valid) as EXR");
            app.add_option("--report", o->report, "Write the stage timings and options (JSON)");
            // --iterations; the rest by --set (lic.sigma_t=6, shock.radius=2, tensor.sigma_d=3).
            bind_option_flags(app, o->settings);
            bind_set_flag(app, o->settings, "stylize");
            return [o] {
              const Image image = io::read_image(o->input);
              std::optional<Image> mask;
              if (!o->mask.empty()) {
                Image m = io::read_image(o->mask);
                if (m.width != image.width || m.height != image.height)
                  throw InvalidArgument("--mask", o->mask + " is " + std::to_string(m.width) + "x" +
                                                      std::to_string(m.height) + ", the image " +
                                                      std::to_string(image.width) + "x" +
                                                      std::to_string(image.height));
                // The first channel decides (a gray or an RGB mask).
                Image one(m.width, m.height, 1);
                for (int y = 0; y < m.height; ++y)
                  for (int x = 0; x < m.width; ++x) one.at(x, y) = m.at(x, y, 0);
                mask = std::move(one);
              }
              Report report;
              Timer timer;
              const Image out = stylize_image(image, o->settings, mask ? &*mask : nullptr, &report);
              io::write_image(out, o->output);
              if (!o->orientation.empty()) {
                io::write_image(orientation_map(structure_tensor(image, o->settings.tensor)), o->orientation);
                say("wrote " + o->orientation);
              }
              if (!o->report.empty()) {
                Json j = to_json(report);
                j["options"] = to_json(o->settings);
                write_json_file(j, o->report);
              }
              say("wrote " + o->output + " (" + std::to_string(image.width) + "x" + std::to_string(image.height) +
                  ", " + std::to_string(o->settings.iterations) + " iterations, " + std::to_string(timer.seconds()) +
                  " s)");
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
