#include "hairfab/stylize/shock_filter.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "hairfab/orient/structure_tensor.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

Image shock_filter(const Image& image, int value_channel, const Image& tensor, const ShockOptions& options,
                   const Image* mask) {
  validate_fields(options, "shock");
  require_same_size(image, tensor, "tensor", 3);
  if (mask) require_same_size(image, *mask, "mask", 1);
  if (value_channel < 0 || value_channel >= image.channels)
    throw InvalidArgument("value_channel", "must be in [0, " + std::to_string(image.channels - 1) + "], got " +
                                               std::to_string(value_channel));
  if (!(options.radius > 0)) return image;
  const int w = image.width, h = image.height, nc = image.channels;
  // LoG of the value channel: Gaussian, then the 3x3 Laplacian.
  cv::Mat value(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) value.at<float>(y, x) = image.at(x, y, value_channel);
  cv::Mat blurred, log;
  cv::GaussianBlur(value, blurred, cv::Size(0, 0), options.sigma_g, options.sigma_g, cv::BORDER_REPLICATE);
  cv::Laplacian(blurred, log, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);

  const int steps = int(std::ceil(options.radius));
  const float step = float(options.radius) / float(steps);
  auto hair = [&](float x, float y) { return in_mask(mask, w, h, x, y); };
  Image out = image;
  parallel_for(0, std::size_t(h), [&](std::size_t row) {
    const int y0 = int(row);
    std::vector<float> sample(nc), best(nc);
    for (int x0 = 0; x0 < w; ++x0) {
      if (mask && !(mask->at(x0, y0) > 0.5f)) continue;
      const float l = log.at<float>(y0, x0);
      if (l == 0.f) continue;
      const bool dilate = l < 0.f;
      const Eigen::Vector2f g = orientation_at(tensor, float(x0), float(y0)).gradient;
      for (int c = 0; c < nc; ++c) best[c] = image.at(x0, y0, c);
      for (int k = -steps; k <= steps; ++k) {
        if (k == 0) continue;
        const float x = float(x0) + float(k) * step * g.x(), y = float(y0) + float(k) * step * g.y();
        if (!hair(x, y)) continue;
        sample_bilinear(image, x, y, sample.data());
        const float v = sample[value_channel], b = best[value_channel];
        if (dilate ? v > b : v < b) best = sample;
      }
      for (int c = 0; c < nc; ++c) out.at(x0, y0, c) = best[c];
    }
  });
  return out;
}

}  // namespace hairfab
