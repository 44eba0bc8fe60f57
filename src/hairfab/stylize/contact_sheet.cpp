#include "hairfab/stylize/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include "hairfab/render/mesh_renderer.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// The photo at w x h (area averaged), decoded to linear RGB.
Image resample_linear_rgb(const Image& photo, int w, int h) {
  const Image small = resize_area(photo, w, h);
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = srgb_to_linear(small.at(x, y, small.channels >= 3 ? c : 0));
  return out;
}

}  // namespace

Image stylize_contact_sheet(const TriMesh& mesh, std::span<const Camera> cameras, std::span<const Image> photos,
                            const ContactSheetOptions& options) {
  if (cameras.empty()) throw InvalidArgument("cameras", "no views to show");
  if (photos.size() != cameras.size())
    throw InvalidArgument("photos", std::to_string(photos.size()) + " photos for " +
                                        std::to_string(cameras.size()) + " cameras");
  if (options.max_views < 1 || options.tile_height < 8)
    throw InvalidArgument("contact_sheet", "max_views must be >= 1 and tile_height >= 8");
  const std::size_t shown = std::min<std::size_t>(cameras.size(), std::size_t(options.max_views));
  std::vector<std::size_t> picks(shown);
  for (std::size_t i = 0; i < shown; ++i) picks[i] = i * cameras.size() / shown;
  // Tiles share one width: the widest aspect among the shown views.
  int tile_width = 8;
  for (std::size_t j : picks)
    tile_width = std::max(tile_width, int(std::lround(double(options.tile_height) * cameras[j].width /
                                                      cameras[j].height)));
  // Pairs (photo | render) side by side, two pairs per row beyond four views.
  const int columns = shown > 4 ? 2 : 1, rows = int((shown + columns - 1) / columns);
  Image sheet(2 * columns * tile_width, rows * options.tile_height, 3);
  std::fill(sheet.data.begin(), sheet.data.end(), 1.f);
  MeshRenderOptions ro;
  ro.samples_per_pixel = 2;
  for (std::size_t i = 0; i < shown; ++i) {
    const std::size_t j = picks[i];
    const double s = double(options.tile_height) / cameras[j].height;
    const Camera small = cameras[j].resized(std::max(1, int(std::lround(cameras[j].width * s))),
                                            std::max(1, int(std::lround(cameras[j].height * s))));
    const Image photo = resample_linear_rgb(photos[j], small.width, small.height);
    const Image render = render_mesh(mesh, small, ro);
    const int x0 = int(i % columns) * 2 * tile_width, y0 = int(i / columns) * options.tile_height;
    for (int y = 0; y < std::min(small.height, options.tile_height); ++y)
      for (int x = 0; x < std::min(small.width, tile_width); ++x)
        for (int c = 0; c < 3; ++c) {
          sheet.at(x0 + x, y0 + y, c) = photo.at(x, y, c);
          sheet.at(x0 + tile_width + x, y0 + y, c) = render.at(x, y, c);
        }
  }
  return sheet;
}

}  // namespace hairfab
