#include "hairfab/stylize/stylize_image.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "hairfab/core/color_space.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr int kValueChannel = 2;  // of the (S cos 2 pi H, S sin 2 pi H, V) image

Eigen::Vector3f rgb_at(const Image& image, int x, int y) {
  if (image.channels < 3) return Eigen::Vector3f::Constant(image.at(x, y, 0));
  return {image.at(x, y, 0), image.at(x, y, 1), image.at(x, y, 2)};
}

// RGB -> (S cos 2 pi H, S sin 2 pi H, V) per pixel.
Image to_hue_circle(const Image& rgb) {
  Image out(rgb.width, rgb.height, 3);
  parallel_for(0, std::size_t(rgb.height), [&](std::size_t y) {
    for (int x = 0; x < rgb.width; ++x) {
      const Eigen::Vector3f disc = rgb_to_hsv_disc(rgb_at(rgb, x, int(y)));
      for (int c = 0; c < 3; ++c) out.at(x, int(y), c) = disc[c];
    }
  });
  return out;
}

// Back to RGB into `out` (channels >= 3).
void from_hue_circle(const Image& circle, Image& out) {
  parallel_for(0, std::size_t(circle.height), [&](std::size_t y) {
    for (int x = 0; x < circle.width; ++x) {
      const Eigen::Vector3f rgb =
          hsv_disc_to_rgb({circle.at(x, int(y), 0), circle.at(x, int(y), 1), circle.at(x, int(y), 2)});
      for (int c = 0; c < 3; ++c) out.at(x, int(y), c) = rgb[c];
    }
  });
}

}  // namespace

Image stylize_image(const Image& rgb, const StylizeImageOptions& options, const Image* mask, Report* report) {
  validate_fields(options, "stylize");
  if (rgb.empty() || rgb.width <= 0 || rgb.height <= 0 || rgb.channels <= 0)
    throw InvalidArgument("image", "is empty");
  if (mask) require_same_size(rgb, *mask, "mask", 1);
  Image out(rgb.width, rgb.height, rgb.channels == 4 ? 4 : 3);
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const Eigen::Vector3f c = rgb_at(rgb, x, y);
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = c[k];
      if (rgb.channels == 4) out.at(x, y, 3) = rgb.at(x, y, 3);
    }
  Image circle = to_hue_circle(out);
  Image tensor;
  for (int i = 0; i < options.iterations; ++i) {
    const std::string n = std::to_string(i + 1);
    {
      std::optional<ScopedStage> stage;  // timed (and logged) only for a caller that asks for a report
      if (report) stage.emplace(report, "tensor_" + n);
      // The structure of the current (already smoothed) colors.
      Image current = out;
      if (i > 0) from_hue_circle(circle, current);
      tensor = structure_tensor(current, options.tensor);
    }
    {
      std::optional<ScopedStage> stage;
      if (report) stage.emplace(report, "lic_" + n);
      circle = line_integral_convolution(circle, tensor, options.lic, mask);
    }
    {
      std::optional<ScopedStage> stage;
      if (report) stage.emplace(report, "shock_" + n);
      circle = shock_filter(circle, kValueChannel, tensor, options.shock, mask);
    }
  }
  if (options.antialias_sigma_px > 0) {
    std::optional<ScopedStage> stage;
    if (report) stage.emplace(report, "antialias");
    LicOptions antialias = options.lic;
    antialias.sigma_t = options.antialias_sigma_px;
    antialias.adapt_to_anisotropy = false;
    circle = line_integral_convolution(circle, tensor, antialias, mask);
  }
  Image result = out;
  from_hue_circle(circle, result);
  // Outside the mask the input stays (the filters left the circle there
  // as it was, but the HSV round trip need not be exact for grays).
  if (mask)
    for (int y = 0; y < rgb.height; ++y)
      for (int x = 0; x < rgb.width; ++x)
        if (!(mask->at(x, y) > 0.5f))
          for (int k = 0; k < 3; ++k) result.at(x, y, k) = out.at(x, y, k);
  return result;
}

}  // namespace hairfab
