#include "hairfab/stylize/line_integral_convolution.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hairfab/orient/structure_tensor.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

Image line_integral_convolution(const Image& image, const Image& tensor, const LicOptions& options,
                                const Image* mask) {
  validate_fields(options, "lic");
  require_same_size(image, tensor, "tensor", 3);
  if (mask) require_same_size(image, *mask, "mask", 1);
  if (!(options.sigma_t > 0)) return image;
  const int w = image.width, h = image.height, nc = image.channels;
  const float step = float(options.step_px);
  auto inside = [&](float x, float y) { return in_mask(mask, w, h, x, y); };
  Image out = image;
  parallel_for(0, std::size_t(h), [&](std::size_t row) {
    const int y0 = int(row);
    std::vector<float> sum(nc), sample(nc);
    for (int x0 = 0; x0 < w; ++x0) {
      if (mask && !(mask->at(x0, y0) > 0.5f)) continue;
      const LocalOrientation o = orientation_at(tensor, float(x0), float(y0));
      const float a = options.adapt_to_anisotropy ? o.anisotropy : 1.f;
      const float sigma = float(options.sigma_t) * (options.adapt_to_anisotropy ? 0.25f * (1 + a) * (1 + a) : 1.f);
      const int l = int(std::ceil(2.f * sigma / step));
      const float inv_two_sigma2 = 1.f / (2.f * sigma * sigma);
      float weight = 1.f;  // G(0)
      for (int c = 0; c < nc; ++c) sum[c] = image.at(x0, y0, c);
      for (const float sign : {1.f, -1.f}) {
        float x = float(x0), y = float(y0);
        Eigen::Vector2f previous = sign * o.tangent;
        for (int k = 1; k <= l; ++k) {
          // RK2 (midpoint); the tangent is a line field, so each lookup is
          // turned to continue the previous step's direction.
          auto along = [&](float px, float py) {
            Eigen::Vector2f t = orientation_at(tensor, px, py).tangent;
            return t.dot(previous) < 0.f ? Eigen::Vector2f(-t) : t;
          };
          const Eigen::Vector2f t1 = along(x, y);
          const float mx = x + 0.5f * step * t1.x(), my = y + 0.5f * step * t1.y();
          if (!inside(mx, my)) break;
          const Eigen::Vector2f t2 = along(mx, my);
          x += step * t2.x(), y += step * t2.y();
          if (!inside(x, y)) break;
          previous = t2;
          const float d = float(k) * step;
          const float g = std::exp(-d * d * inv_two_sigma2);
          sample_bilinear(image, x, y, sample.data());
          for (int c = 0; c < nc; ++c) sum[c] += g * sample[c];
          weight += g;
        }
      }
      for (int c = 0; c < nc; ++c) out.at(x0, y0, c) = sum[c] / weight;
    }
  });
  return out;
}

}  // namespace hairfab
