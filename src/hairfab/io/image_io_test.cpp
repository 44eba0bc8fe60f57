#include "hairfab/io/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "hairfab/io/byte_reader.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

// Every value an exact 8-bit level k / 255.
Image quantized_gradient(int w, int h, int c) {
  Image img(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k)
        img.at(x, y, k) = static_cast<float>((x * 7 + y * 13 + k * 101) % 256) / 255.f;
  return img;
}

TEST(ImageIo, PngRoundTripOfQuantizedValuesIsExact) {
  testing::TempDir dir;
  for (int c : {1, 3, 4}) {
    Image img = quantized_gradient(37, 23, c);
    write_image(img, dir / ("g" + std::to_string(c) + ".png"));
    Image back = read_image(dir / ("g" + std::to_string(c) + ".png"));
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.channels, c);
    EXPECT_EQ(back.data, img.data) << c << " channels";
  }
}

TEST(ImageIo, ExrRoundTripIsBitExact) {
  testing::TempDir dir;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3.f, 40.f);
  for (int c : {1, 3, 4}) {
    Image img(19, 11, c);
    for (float& v : img.data) v = u(rng);
    img.data[0] = 1e-30f;
    img.data[1] = 65504.f * 4;  // beyond half range: must be stored as float
    const auto path = dir / ("r" + std::to_string(c) + ".EXR");  // extension case-insensitive
    write_image(img, path);
    Image back = read_image(path);
    ASSERT_EQ(back.channels, c);
    ASSERT_EQ(back.width, 19);
    EXPECT_EQ(back.data, img.data) << c << " channels";
  }
}

TEST(ImageIo, SixteenBitPngReadsAsFractionsOf65535) {
  testing::TempDir dir;
  cv::Mat m(4, 5, CV_16UC3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x)  // BGR on OpenCV's side
      m.at<cv::Vec3w>(y, x) =
          cv::Vec3w(std::uint16_t(1000 * x), std::uint16_t(65535 - y), std::uint16_t(x * y * 3001));
  ASSERT_TRUE(cv::imwrite((dir / "d.png").string(), m));
  Image img = read_image(dir / "d.png");
  ASSERT_EQ(img.channels, 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      EXPECT_EQ(img.at(x, y, 0), float(x * y * 3001) / 65535.f);  // R was OpenCV's third
      EXPECT_EQ(img.at(x, y, 1), float(65535 - y) / 65535.f);
      EXPECT_EQ(img.at(x, y, 2), float(1000 * x) / 65535.f);
    }
}

TEST(ImageIo, GrayscaleStaysOneChannel) {
  testing::TempDir dir;
  Image img = quantized_gradient(8, 3, 1);
  write_image(img, dir / "gray.png");
  cv::Mat raw = cv::imread((dir / "gray.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.channels(), 1);
  Image back = read_image(dir / "gray.png");
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.data, img.data);
}

TEST(ImageIo, RgbaChannelOrderIsRgba) {
  testing::TempDir dir;
  Image img(2, 1, 4);
  img.at(0, 0, 0) = 1.f;                         // red
  img.at(0, 0, 3) = 128.f / 255.f;               // half transparent
  img.at(1, 0, 2) = 1.f, img.at(1, 0, 3) = 1.f;  // opaque blue
  write_image(img, dir / "red.png");
  // Other tools see red as red: OpenCV's BGRA puts it in its third channel.
  cv::Mat raw = cv::imread((dir / "red.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.channels(), 4);
  EXPECT_EQ(raw.at<cv::Vec4b>(0, 0), cv::Vec4b(0, 0, 255, 128));
  Image back = read_image(dir / "red.png");
  EXPECT_EQ(back.at(0, 0, 0), 1.f);
  EXPECT_EQ(back.at(0, 0, 1), 0.f);
  EXPECT_EQ(back.at(0, 0, 2), 0.f);
  EXPECT_EQ(back.at(0, 0, 3), 128.f / 255.f);
  EXPECT_EQ(back.at(1, 0, 2), 1.f);
  EXPECT_EQ(back.at(1, 0, 0), 0.f);
}

TEST(ImageIo, EightBitWritesClampAndRound) {
  testing::TempDir dir;
  Image img(5, 1, 1);
  img.data = {-1.f, 2.f, std::numeric_limits<float>::quiet_NaN(), 0.5f, 0.998f};
  write_image(img, dir / "c.png");
  Image back = read_image(dir / "c.png");
  std::vector<float> expected = {0.f, 1.f, 0.f, 128.f / 255.f, 254.f / 255.f};
  EXPECT_EQ(back.data, expected);
}

TEST(ImageIo, JpegRoundTripIsClose) {
  testing::TempDir dir;
  Image img(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      img.at(x, y, 0) = x / 31.f;
      img.at(x, y, 1) = y / 31.f;
      img.at(x, y, 2) = 0.5f;
    }
  write_image(img, dir / "s.jpeg");
  Image back = read_image(dir / "s.jpeg");
  ASSERT_EQ(back.channels, 3);
  double max_err = 0;
  for (std::size_t i = 0; i < img.data.size(); ++i)
    max_err = std::max(max_err, double(std::abs(back.data[i] - img.data[i])));
  EXPECT_LT(max_err, 0.05);
  Image rgba(4, 4, 4);
  EXPECT_THROW(write_image(rgba, dir / "a.jpg"), IoError);
}

TEST(ImageIo, BadInputsAreIoErrors) {
  testing::TempDir dir;
  auto expect_io_error = [&](auto&& fn, const std::filesystem::path& path) {
    try {
      fn();
      ADD_FAILURE() << "no error for " << path;
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), path.string());
    }
  };
  const auto missing = dir / "missing.png";
  expect_io_error([&] { read_image(missing); }, missing);
  const auto garbage = dir / "garbage.png";
  write_bytes_atomically(garbage, "this is not a png at all, just some text bytes\n");
  expect_io_error([&] { read_image(garbage); }, garbage);
  const auto empty = dir / "empty.exr";
  write_bytes_atomically(empty, "");
  expect_io_error([&] { read_image(empty); }, empty);
  const auto bmp = dir / "x.bmp";
  write_bytes_atomically(bmp, "BM");
  expect_io_error([&] { read_image(bmp); }, bmp);
  expect_io_error([&] { write_image(Image(2, 2, 3), bmp); }, bmp);
  const auto zero = dir / "zero.png";
  expect_io_error([&] { write_image(Image(), zero); }, zero);
  Image bad(2, 2, 3);
  bad.data.pop_back();
  expect_io_error([&] { write_image(bad, zero); }, zero);
  const auto no_folder = dir / "no/such/folder/x.png";
  expect_io_error([&] { write_image(Image(2, 2, 3), no_folder); }, no_folder);
}

TEST(ImageIo, TruncatedPngIsSafe) {
  testing::TempDir dir;
  write_image(quantized_gradient(16, 16, 3), dir / "full.png");
  std::vector<char> bytes = read_file_bytes(dir / "full.png");
  const auto path = dir / "cut.png";
  testing::expect_truncations_are_safe(
      bytes,
      [&](std::span<const char> b) {
        write_bytes_atomically(path, std::string_view(b.data(), b.size()));
        Image img = read_image(path);
        EXPECT_EQ(img.data.size(), 16u * 16u * 3u);
      },
      /*step=*/7);
}

}  // namespace
}  // namespace hairfab::io
