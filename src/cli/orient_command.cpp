// hairfab orient IMAGE|CAPTURE_DIR -o OUT [--mask M] [--orientations 180] [--levels 3] [--set key=value]:
// the multi-resolution orientation fields of Luo et al. 2012 section 2
// (orient/orientation_field.h: a bank of oriented DoG filters, Paris et al.
// 2004) of one photo or of every photo of a capture folder (io/
// capture_folder.h, its hair masks included). OUT is a folder: OUT/NAME.exr
// is level 0 (full resolution) and OUT/NAME_l1.exr, OUT/NAME_l2.exr ... the
// coarser levels, each 3 channels (angle in [0, pi) counter-clockwise on
// screen, confidence in [0, 1], valid), NAME the photo's file stem.
#include <filesystem>

#include "command.h"
#include "hairfab/io/capture_folder.h"
#include "hairfab/io/image_io.h"
#include "hairfab/orient/orientation_field.h"
#include "hairfab/util/timer.h"
#include "option_flags.h"

namespace hairfab::cli {
namespace {

namespace fs = std::filesystem;

// The first channel of a mask file, checked against the photo's size.
Image read_mask(const std::string& path, const Image& image) {
  const Image m = io::read_image(path);
  if (m.width != image.width || m.height != image.height)
    throw InvalidArgument("--mask", path + " is " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                                        ", the image " + std::to_string(image.width) + "x" +
                                        std::to_string(image.height));
  Image one(m.width, m.height, 1);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) one.at(x, y) = m.at(x, y, 0);
  return one;
}

// Writes the levels of one photo as OUT/NAME.exr, OUT/NAME_l1.exr, ...
void write_levels(const std::vector<Image>& levels, const fs::path& out, const std::string& name) {
  for (std::size_t l = 0; l < levels.size(); ++l)
    io::write_image(levels[l], out / (name + (l == 0 ? "" : "_l" + std::to_string(l)) + ".exr"));
}

}  // namespace

Command make_orient_command() {
  struct Opts {
    std::string input, output, mask;
    OrientationFieldOptions settings;
  };
  auto o = std::make_shared<Opts>();
  return {"orient",
          "Orientation fields of a photo or a capture folder: 180 oriented DoG filters on a 3-level pyramid "
          "(Luo et al. 2012, section 2)",
          [o](CLI::App& app) {
            app.add_option("input", o->input, "Photo (png, jpg or exr) or capture folder (sparse/, images/, masks/)")
                ->required();
            app.add_option("-o,--output", o->output,
                           "Output folder: NAME.exr (full resolution) and NAME_l1.exr, NAME_l2.exr ... per photo")
                ->required();
            app.add_option("--mask", o->mask,
                           "Hair mask of the photo (white = hair), or the masks folder of a capture "
                           "(default: its masks/)");
            // --orientations, --levels; the filter sigmas by --set (orient.sigma_along_px=3).
            bind_option_flags(app, o->settings);
            bind_set_flag(app, o->settings, "orient");
            return [o] {
              const fs::path out = o->output;
              if (fs::exists(out) && !fs::is_directory(out))
                throw UsageError("-o: " + o->output + " exists and is not a folder");
              Timer total;
              if (fs::is_directory(o->input)) {
                io::CaptureFolderOptions read;
                read.masks_dir = o->mask;
                // The photos one at a time: a capture's images may not all fit in memory.
                read.read_images = false;
                read.read_masks = false;
                const io::CaptureFolder capture = io::read_capture_folder(o->input, read);
                const fs::path masks = !o->mask.empty() ? fs::path(o->mask) : fs::path(o->input) / "masks";
                fs::create_directories(out);
                const std::size_t n = capture.scene.views.size();
                for (std::size_t i = 0; i < n; ++i) {
                  Timer timer;
                  const std::string& name = capture.scene.views[i].image_name;
                  const Image image = io::read_image(fs::path(o->input) / "images" / name);
                  std::optional<Image> mask;
                  for (const fs::path& m : {masks / name, (masks / name).replace_extension(".png")})
                    if (!mask && fs::is_regular_file(m)) mask = read_mask(m.string(), image);
                  if (!o->mask.empty() && !mask)
                    throw IoError((masks / name).string(), "no mask for this photo in the masks folder given");
                  const std::string stem = fs::path(name).stem().string();
                  write_levels(orientation_pyramid(image, mask ? &*mask : nullptr, o->settings), out, stem);
                  say("view " + std::to_string(i + 1) + "/" + std::to_string(n) + " (" + name + ", " +
                      std::to_string(image.width) + "x" + std::to_string(image.height) + (mask ? ", masked" : "") +
                      "): " + std::to_string(timer.seconds()) + " s");
                }
                say("wrote " + std::to_string(n) + " views x " + std::to_string(o->settings.levels) +
                    " levels to " + o->output + " (" + std::to_string(total.seconds()) + " s)");
                return 0;
              }
              const Image image = io::read_image(o->input);
              std::optional<Image> mask;
              if (!o->mask.empty()) mask = read_mask(o->mask, image);
              const std::vector<Image> levels = orientation_pyramid(image, mask ? &*mask : nullptr, o->settings);
              fs::create_directories(out);
              const std::string stem = fs::path(o->input).stem().string();
              write_levels(levels, out, stem);
              say("wrote " + (out / (stem + ".exr")).string() +
                  (levels.size() > 1 ? " and " + std::to_string(levels.size() - 1) + " coarser levels" : "") + " (" +
                  std::to_string(image.width) + "x" + std::to_string(image.height) + ", " +
                  std::to_string(total.seconds()) + " s)");
              return 0;
            };
          }};
}

}  // namespace hairfab::cli
