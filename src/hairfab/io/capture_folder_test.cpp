#include "hairfab/io/capture_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "hairfab/io/colmap.h"
#include "hairfab/io/colmap_binary.h"
#include "hairfab/io/image_io.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

namespace fs = std::filesystem;

Scene two_views() {
  Scene s;
  for (int i = 0; i < 2; ++i) {
    View v;
    v.camera = Camera::look_at({4.0 * i - 2, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40, 24, 16);
    v.image_name = "view_" + std::to_string(i) + ".png";
    s.views.push_back(v);
  }
  return s;
}

Image gray(int w, int h, int c, float value) {
  Image im(w, h, c);
  std::fill(im.data.begin(), im.data.end(), value);
  return im;
}

void write_folder(const fs::path& dir, bool binary = false) {
  const Scene s = two_views();
  if (binary) {
    fs::create_directories(dir / "sparse" / "0");
    write_colmap_binary(s, dir / "sparse" / "0");
  } else {
    write_colmap_text(s, dir / "sparse" / "0");
  }
  fs::create_directories(dir / "images");
  fs::create_directories(dir / "masks");
  for (const View& v : s.views) write_image(gray(24, 16, 3, 0.5f), dir / "images" / v.image_name);
  write_image(gray(24, 16, 1, 1.f), dir / "masks" / "view_1.png");
}

std::string error_of(const fs::path& dir, const CaptureFolderOptions& o = {}) {
  try {
    read_capture_folder(dir, o);
  } catch (const IoError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CaptureFolder, ReadsTheModelPhotosAndMasksTextOrBinary) {
  for (bool binary : {false, true}) {
    testing::TempDir dir;
    write_folder(dir.path(), binary);
    const CaptureFolder c = read_capture_folder(dir.path());
    ASSERT_EQ(c.scene.views.size(), 2u);
    EXPECT_EQ(c.model_dir, dir.path() / "sparse" / "0");
    EXPECT_EQ(c.images[0].width, 24);
    EXPECT_NEAR(c.images[1].at(3, 4, 1), 0.5f, 1.f / 255);
    EXPECT_TRUE(c.masks[0].empty());  // view_0 has no mask
    ASSERT_FALSE(c.masks[1].empty());
    EXPECT_EQ(c.masks[1].channels, 1);
    EXPECT_EQ(c.masks[1].at(5, 5), 1.f);
    EXPECT_EQ(c.num_masks(), 1u);
    EXPECT_EQ(c.scene.views[1].mask_name, "view_1.png");
    // Cameras only, no masks.
    const CaptureFolder cams = read_capture_folder(dir.path(), {.read_masks = false, .read_images = false});
    EXPECT_TRUE(cams.images[0].empty());
    EXPECT_EQ(cams.num_masks(), 0u);
  }
}

TEST(CaptureFolder, ColmapMaskNamingIsFound) {
  testing::TempDir dir;
  write_folder(dir.path());
  fs::remove(dir.path() / "masks" / "view_1.png");
  // COLMAP's ImageReader convention: masks/NAME.png.
  write_image(gray(24, 16, 1, 1.f), dir.path() / "masks" / "view_0.png.png");
  const CaptureFolder c = read_capture_folder(dir.path());
  EXPECT_FALSE(c.masks[0].empty());
  EXPECT_TRUE(c.masks[1].empty());
}

TEST(CaptureFolder, BadFoldersAreNamedInTheError) {
  testing::TempDir dir;
  EXPECT_NE(error_of(dir.path() / "nope").find("is not a folder"), std::string::npos);
  EXPECT_NE(error_of(dir.path()).find("holds no COLMAP model"), std::string::npos);
  write_folder(dir.path());
  write_image(gray(20, 20, 3, 0.5f), dir.path() / "images" / "view_1.png");
  EXPECT_NE(error_of(dir.path()).find("is 20x20, its camera 24x16"), std::string::npos) << error_of(dir.path());
  fs::remove(dir.path() / "images" / "view_1.png");
  EXPECT_NE(error_of(dir.path()).find("view_1.png"), std::string::npos);
  EXPECT_NE(error_of(dir.path()).find("missing"), std::string::npos);
  write_image(gray(24, 16, 3, 0.5f), dir.path() / "images" / "view_1.png");
  write_image(gray(12, 8, 1, 1.f), dir.path() / "masks" / "view_1.png");
  EXPECT_NE(error_of(dir.path()).find("mask is 12x8"), std::string::npos);
  EXPECT_NE(error_of(dir.path(), {.masks_dir = dir.path() / "elsewhere"}).find("masks folder does not exist"),
            std::string::npos);
}

}  // namespace
}  // namespace hairfab::io
