// Image: a dense float image, row-major, interleaved channels.
// Values are whatever the producer says: linear radiance for renders and EXR,
// [0, 1] for 8/16-bit files read as such (see io/image_io.h).
#pragma once

#include <cstddef>
#include <vector>

namespace hairfab {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;  // height * width * channels

  Image() = default;
  Image(int w, int h, int c, float fill = 0.f)
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c, fill) {}

  float& at(int x, int y, int c = 0) {
    return data[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  float at(int x, int y, int c = 0) const {
    return data[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  bool empty() const { return data.empty(); }
};

// Bilinear sample of every channel at (x, y) in index space (the centre of
// pixel (i, j) at (i, j)), clamped to the image: out[c] for c < channels.
// The image must not be empty.
void sample_bilinear(const Image& image, float x, float y, float* out);

// Throws InvalidArgument naming `name` unless `other` has `image`'s width
// and height and `channels` channels (a guide, tensor or mask image), or
// `image` is empty.
void require_same_size(const Image& image, const Image& other, const char* name, int channels);

// Whether (x, y) in index space lies within a width x height image and,
// with a mask (1 channel, that size), on a pixel whose mask is > 0.5: where
// a filter guided by a hair mask may sample.
bool in_mask(const Image* mask, int width, int height, float x, float y);

// The image resampled to width x height (each at least 1) by area
// averaging: every output pixel is the mean of the input pixels its
// footprint covers (a box filter; no aliasing when shrinking). All channels.
Image resize_area(const Image& image, int width, int height);

// sRGB transfer functions (IEC 61966-2-1).
float srgb_to_linear(float v);
float linear_to_srgb(float v);

}  // namespace hairfab
