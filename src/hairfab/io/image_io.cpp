// Image files through OpenCV's imgcodecs (Debian's OpenCV 4.6).
//
// Debian builds OpenCV with OpenEXR but, since OpenCV 4.2 (CVE hardening),
// EXR decoding and encoding stay disabled unless the environment variable
// OPENCV_IO_ENABLE_OPENEXR is set when OpenCV first consults it. We set it
// (without overwriting a user's explicit choice) before the first imread or
// imwrite.
#include "hairfab/io/image_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

enum class ImageFormat { kPng, kJpeg, kExr };

void enable_openexr() {
  static std::once_flag once;
  std::call_once(once, [] { ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", /*overwrite=*/0); });
}

ImageFormat format_from_path(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return ImageFormat::kPng;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::kJpeg;
  if (ext == ".exr") return ImageFormat::kExr;
  throw IoError(path.string(), "unsupported image extension '" + path.extension().string() +
                                   "' (expected .png, .jpg, .jpeg or .exr)");
}

// Copies a decoded OpenCV image into interleaved RGB(A) floats, dividing by
// `max` (a division, not a multiplication by 1 / max, so that sample k gives
// exactly the float k / 255.f a caller computes).
template <typename T>
void copy_to_rgb(const cv::Mat& m, float max, Image& out) {
  const int c = out.channels;
  // OpenCV stores colour as BGR(A); swap the first and third channels.
  const int order[4] = {c >= 3 ? 2 : 0, 1, c >= 3 ? 0 : 2, 3};
  for (int y = 0; y < m.rows; ++y) {
    const T* row = m.ptr<T>(y);
    float* dst = out.data.data() + static_cast<std::size_t>(y) * out.width * c;
    for (int x = 0; x < m.cols; ++x)
      for (int k = 0; k < c; ++k) dst[x * c + k] = static_cast<float>(row[x * c + order[k]]) / max;
  }
}

std::uint8_t quantize_8bit(float v) {
  if (!(v > 0.f)) return 0;  // also NaN
  if (v >= 1.f) return 255;
  return static_cast<std::uint8_t>(v * 255.f + 0.5f);
}

}  // namespace

Image read_image(const std::filesystem::path& path) {
  const std::string name = path.string();
  const ImageFormat format = format_from_path(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(name, "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(name, "not a regular file");
  enable_openexr();
  cv::Mat m;
  try {
    m = cv::imread(name, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw IoError(name, std::string("OpenCV could not decode the image: ") + e.what());
  }
  if (m.empty()) {
    std::string reason = "cannot decode the image (damaged, empty or not an image)";
    if (format == ImageFormat::kExr)
      reason += "; EXR needs OpenCV with OpenEXR and OPENCV_IO_ENABLE_OPENEXR not set to 0";
    throw IoError(name, reason);
  }
  if (m.rows <= 0 || m.cols <= 0 || m.dims != 2) throw IoError(name, "the image has no pixels");
  const int channels = m.channels();
  if (channels != 1 && channels != 3 && channels != 4)
    throw IoError(
        name, "unsupported channel count " + std::to_string(channels) + " (expected 1, 3 or 4)");
  Image out(m.cols, m.rows, channels);
  switch (m.depth()) {
    case CV_8U:
      copy_to_rgb<std::uint8_t>(m, 255.f, out);
      break;
    case CV_16U:
      copy_to_rgb<std::uint16_t>(m, 65535.f, out);
      break;
    case CV_32F:
      copy_to_rgb<float>(m, 1.f, out);
      break;
    default:
      throw IoError(name, "unsupported sample type (OpenCV depth " + std::to_string(m.depth()) +
                              "); expected 8/16-bit integers or 32-bit floats");
  }
  return out;
}

void write_image(const Image& image, const std::filesystem::path& path) {
  const std::string name = path.string();
  const ImageFormat format = format_from_path(path);
  const int c = image.channels;
  if (image.width <= 0 || image.height <= 0)
    throw IoError(name, "cannot write an empty image (" + std::to_string(image.width) + "x" +
                            std::to_string(image.height) + ")");
  if (c != 1 && c != 3 && c != 4)
    throw IoError(name, "cannot write " + std::to_string(c) + " channels (expected 1, 3 or 4)");
  if (format == ImageFormat::kJpeg && c == 4)
    throw IoError(name, "JPEG has no alpha channel; write RGB or use .png/.exr");
  if (image.data.size() != static_cast<std::size_t>(image.width) * image.height * c)
    throw IoError(name, "image data holds " + std::to_string(image.data.size()) +
                            " values, expected width * height * channels");

  const int order[4] = {c >= 3 ? 2 : 0, 1, c >= 3 ? 0 : 2, 3};  // RGB(A) -> BGR(A)
  const bool is_float = format == ImageFormat::kExr;
  cv::Mat m(image.height, image.width, CV_MAKETYPE(is_float ? CV_32F : CV_8U, c));
  for (int y = 0; y < image.height; ++y) {
    const float* src = image.data.data() + static_cast<std::size_t>(y) * image.width * c;
    for (int x = 0; x < image.width; ++x)
      for (int k = 0; k < c; ++k) {
        float v = src[x * c + order[k]];
        if (is_float)
          m.ptr<float>(y)[x * c + k] = v;
        else
          m.ptr<std::uint8_t>(y)[x * c + k] = quantize_8bit(v);
      }
  }
  std::vector<int> params;
  if (format == ImageFormat::kExr)
    params = {cv::IMWRITE_EXR_TYPE, cv::IMWRITE_EXR_TYPE_FLOAT};
  else if (format == ImageFormat::kJpeg)
    params = {cv::IMWRITE_JPEG_QUALITY, 95};
  enable_openexr();
  // OpenCV writes by file name: give it the temporary, which ends in the
  // target's extension so that imwrite picks the same encoder.
  write_file_atomically(path, [&](const std::filesystem::path& temp) {
    bool ok = false;
    try {
      ok = cv::imwrite(temp.string(), m, params);
    } catch (const cv::Exception& e) {
      throw IoError(name, std::string("OpenCV could not write the image: ") + e.what());
    }
    if (!ok) throw IoError(name, "OpenCV could not encode or write the image");
  });
}

void write_linear_image(const Image& linear, const std::filesystem::path& path, float exposure) {
  const bool exr = format_from_path(path) == ImageFormat::kExr;
  Image rgb(linear.width, linear.height, 3);
  for (int y = 0; y < linear.height; ++y)
    for (int x = 0; x < linear.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = exposure * linear.at(x, y, std::min(c, linear.channels - 1));
        rgb.at(x, y, c) = exr ? v : linear_to_srgb(std::clamp(v, 0.f, 1.f));
      }
  write_image(rgb, path);
}

}  // namespace hairfab::io
