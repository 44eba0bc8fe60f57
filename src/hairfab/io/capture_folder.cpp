#include "hairfab/io/capture_folder.h"

#include <optional>
#include <string>

#include "hairfab/io/colmap.h"
#include "hairfab/io/image_io.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace fs = std::filesystem;
namespace {

bool has_model(const fs::path& dir) {
  return (fs::exists(dir / "cameras.bin") && fs::exists(dir / "images.bin")) ||
         (fs::exists(dir / "cameras.txt") && fs::exists(dir / "images.txt"));
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// The mask of photo NAME: masks/NAME, else masks/NAME.png (COLMAP's
// ImageReader.mask_path convention), else masks/<NAME with .png>.
std::optional<fs::path> find_mask(const fs::path& masks, const std::string& name) {
  for (const fs::path& p : {masks / name, masks / (name + ".png"), (masks / name).replace_extension(".png")})
    if (fs::is_regular_file(p)) return p;
  return std::nullopt;
}

}  // namespace

std::size_t CaptureFolder::num_masks() const {
  std::size_t n = 0;
  for (const Image& m : masks) n += m.empty() ? 0 : 1;
  return n;
}

CaptureFolder read_capture_folder(const fs::path& dir, const CaptureFolderOptions& options) {
  if (!fs::is_directory(dir)) throw IoError(dir.string(), "is not a folder (a capture: sparse/0, images/, masks/)");
  CaptureFolder out;
  for (const fs::path& candidate : {dir / "sparse" / "0", dir / "sparse", dir}) {
    if (has_model(candidate)) {
      out.model_dir = candidate;
      break;
    }
  }
  if (out.model_dir.empty())
    throw IoError(dir.string(), "holds no COLMAP model (looked in sparse/0, sparse and the folder itself for "
                                "cameras.txt+images.txt or cameras.bin+images.bin)");
  out.scene = read_colmap_model(out.model_dir);
  if (out.scene.views.empty()) throw IoError(out.model_dir.string(), "the model has no images");
  const std::size_t n = out.scene.views.size();
  out.images.resize(n);
  out.masks.resize(n);

  fs::path masks_dir = options.masks_dir;
  if (options.read_masks && !masks_dir.empty() && !fs::is_directory(masks_dir))
    throw IoError(masks_dir.string(), "masks folder does not exist");
  if (masks_dir.empty() && fs::is_directory(dir / "masks")) masks_dir = dir / "masks";

  for (std::size_t i = 0; i < n; ++i) {
    View& view = out.scene.views[i];
    const Camera& cam = view.camera;
    if (options.read_images) {
      const fs::path path = dir / "images" / view.image_name;
      if (!fs::is_regular_file(path))
        throw IoError(path.string(), "photo of image '" + view.image_name + "' of the model is missing");
      out.images[i] = read_image(path);
      if (out.images[i].width != cam.width || out.images[i].height != cam.height)
        throw IoError(path.string(), "is " + size_text(out.images[i].width, out.images[i].height) +
                                         ", its camera " + size_text(cam.width, cam.height));
    }
    if (options.read_masks && !masks_dir.empty()) {
      const std::optional<fs::path> path = find_mask(masks_dir, view.image_name);
      if (!path) continue;
      const Image m = read_image(*path);
      if (m.width != cam.width || m.height != cam.height)
        throw IoError(path->string(), "mask is " + size_text(m.width, m.height) + ", its photo " +
                                          size_text(cam.width, cam.height));
      Image one(m.width, m.height, 1);
      for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) one.at(x, y) = m.at(x, y, 0) > 0.5f ? 1.f : 0.f;
      out.masks[i] = std::move(one);
      view.mask_name = fs::relative(*path, masks_dir).string();
    }
  }
  return out;
}

}  // namespace hairfab::io
