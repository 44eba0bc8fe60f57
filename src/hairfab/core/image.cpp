#include "hairfab/core/image.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab {

float srgb_to_linear(float v) {
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float v) {
  if (v <= 0.f) return 0.f;
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}

void require_same_size(const Image& image, const Image& other, const char* name, int channels) {
  if (image.empty() || image.width <= 0 || image.height <= 0) throw InvalidArgument("image", "is empty");
  if (other.width != image.width || other.height != image.height || other.channels != channels)
    throw InvalidArgument(name, "must be " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                    " with " + std::to_string(channels) + " channel(s), got " +
                                    std::to_string(other.width) + "x" + std::to_string(other.height) + " with " +
                                    std::to_string(other.channels));
}

bool in_mask(const Image* mask, int width, int height, float x, float y) {
  if (!(x >= 0.f && y >= 0.f && x <= float(width - 1) && y <= float(height - 1))) return false;
  return !mask || mask->at(int(x + 0.5f), int(y + 0.5f)) > 0.5f;
}

void sample_bilinear(const Image& image, float x, float y, float* out) {
  const float cx = std::clamp(x, 0.f, float(image.width - 1));
  const float cy = std::clamp(y, 0.f, float(image.height - 1));
  const int x0 = std::min(int(cx), image.width - 1), y0 = std::min(int(cy), image.height - 1);
  const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
  const float ax = cx - float(x0), ay = cy - float(y0);
  for (int c = 0; c < image.channels; ++c) {
    const float top = (1 - ax) * image.at(x0, y0, c) + ax * image.at(x1, y0, c);
    const float bottom = (1 - ax) * image.at(x0, y1, c) + ax * image.at(x1, y1, c);
    out[c] = (1 - ay) * top + ay * bottom;
  }
}

Image resize_area(const Image& image, int width, int height) {
  if (width < 1 || height < 1) throw InvalidArgument("resize_area", "the size must be at least 1x1");
  Image out(width, height, image.channels);
  const double sx = double(image.width) / width, sy = double(image.height) / height;
  for (int y = 0; y < height; ++y) {
    const int y0 = std::min(int(y * sy), image.height - 1), y1 = std::max(y0 + 1, std::min(int((y + 1) * sy), image.height));
    for (int x = 0; x < width; ++x) {
      const int x0 = std::min(int(x * sx), image.width - 1), x1 = std::max(x0 + 1, std::min(int((x + 1) * sx), image.width));
      const float inv = 1.f / float((y1 - y0) * (x1 - x0));
      for (int c = 0; c < image.channels; ++c) {
        float sum = 0.f;
        for (int yy = y0; yy < y1; ++yy)
          for (int xx = x0; xx < x1; ++xx) sum += image.at(xx, yy, c);
        out.at(x, y, c) = sum * inv;
      }
    }
  }
  return out;
}

}  // namespace hairfab
