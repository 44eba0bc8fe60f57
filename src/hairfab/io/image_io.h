// Reading and writing images (PNG, JPEG, OpenEXR) through OpenCV.
//
// Images are hairfab::Image: float, row-major, interleaved RGB(A) channels
// (OpenCV's BGR order is converted). No transfer function is applied in
// either direction: an sRGB-encoded PNG reads as sRGB-encoded values in
// [0, 1]; callers convert with srgb_to_linear / linear_to_srgb (core/image.h)
// where they want linear radiance.
#pragma once

#include <filesystem>

#include "hairfab/core/image.h"

namespace hairfab::io {

// Reads a .png, .jpg/.jpeg or .exr file (extension case-insensitive; the
// decoder is chosen by the file's content).
//   8-bit files   -> value / 255
//   16-bit files  -> value / 65535
//   EXR           -> the stored floats (half or float), unchanged
// Result: width x height x channels with channels 1 (gray), 3 (RGB) or
// 4 (RGBA; a gray+alpha PNG reads as RGBA). EXIF orientation is ignored
// (pixels as stored).
// Throws IoError naming the path: missing file, unsupported extension,
// bytes that do not decode, an empty image, an unsupported channel count or
// sample type.
Image read_image(const std::filesystem::path& path);

// Writes `image` (channels 1, 3 or 4; JPEG: 1 or 3) by extension:
//   .png, .jpg/.jpeg  values clamped to [0, 1] (NaN -> 0), rounded to 8 bits
//   .exr              32-bit float, lossless ZIP compression, values as they are
// Throws IoError naming the path: unsupported extension, empty image, data
// size not width * height * channels, a channel count the format cannot
// hold, or a failed write (missing folder, disk full).
void write_image(const Image& image, const std::filesystem::path& path);

// Writes linear radiance as RGB (the first three channels, a gray image
// repeated, times `exposure`): to .exr as it is, to .png/.jpg sRGB-encoded
// and clamped, as renders and captures are shown. Throws as write_image.
void write_linear_image(const Image& linear, const std::filesystem::path& path,
                        float exposure = 1.f);

}  // namespace hairfab::io
