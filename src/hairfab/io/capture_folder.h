// Calibrated photos as a folder: what `hairfab capture` writes and what
// COLMAP writes for real photos (docs/render.md "Capture folder"):
//
//   DIR/sparse/0/   (or DIR/sparse/, or DIR itself) a COLMAP model, text or
//                   binary (io/colmap.h read_colmap_model)
//   DIR/images/     the photos, by the model's image NAME
//   DIR/masks/      optional hair masks, by NAME (or NAME with its extension
//                   replaced by .png: COLMAP's own mask convention is
//                   NAME.png, which is also looked for)
//
// The multi-view pipelines (stylize, mvs) read their input through this.
#pragma once

#include <filesystem>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"

namespace hairfab::io {

struct CaptureFolderOptions {
  // Where the masks are: empty = DIR/masks when it exists (no masks
  // otherwise); given = that folder, which must exist.
  std::filesystem::path masks_dir;
  bool read_masks = true;
  bool read_images = true;  // false: cameras only (images stay empty)
};

struct CaptureFolder {
  Scene scene;                  // one View per photo, in the model's IMAGE_ID order
  std::vector<Image> images;    // per view: the photo as stored (sRGB-encoded values in [0, 1])
  std::vector<Image> masks;     // per view: 1 channel {0, 1} (> 0.5 of the first channel), or empty
  std::filesystem::path model_dir;  // the folder the model was read from
  std::size_t num_masks() const;
};

// Reads the model, then every photo and mask. Throws IoError naming the
// file: no model (naming the three places looked in), a missing photo, an
// image whose size is not its camera's ("images/view_003.png is 640x480,
// its camera 320x240"), a mask of another size than its photo, the masks
// folder given but missing; the readers' errors.
CaptureFolder read_capture_folder(const std::filesystem::path& dir, const CaptureFolderOptions& options = {});

}  // namespace hairfab::io
