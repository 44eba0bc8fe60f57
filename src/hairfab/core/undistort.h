// Undistortion: a view taken through a distorted lens (SIMPLE_RADIAL, RADIAL,
// OPENCV) turned into the PINHOLE view with the same fx fy cx cy, size and
// pose, and its image resampled to match, so a pipeline that assumes pinhole
// rays can undistort on read.
//
// It lives in core, beside Camera and Image, because it is geometry on those
// two types and reads no file: io (a reader that undistorts), render and
// strands can all call it, and io/ could not be called from core.
//
// Each output pixel centre p is sent through the distortion, which needs no
// iteration in this direction:
//   n = ((p.x - cx) / fx, (p.y - cy) / fy),  q = (fx u_d + cx, fy v_d + cy)
// with (u_d, v_d) = camera.distort(n), and the input image is sampled
// bilinearly at q. The output keeps the input's size, so where the lens
// squeezed the field of view (pincushion, k1 > 0) the corners of the output
// see past the input's edge and get `fill`; barrel distortion (k1 < 0, the
// common case) crops instead. COLMAP's image_undistorter can also rescale to
// keep every input pixel; this keeps the intrinsics the model already has.
#pragma once

#include <Eigen/Core>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"

namespace hairfab {

// The camera as PINHOLE: same size, fx fy cx cy and pose, no distortion.
// A one-focal model gets fy = fx.
Camera pinhole_camera(const Camera& camera);

// Where pinhole_camera(camera) sees what `camera` shows at `pixel` (pixels,
// COLMAP's convention, centre of the top-left pixel at (0.5, 0.5)), e.g. for
// feature positions. Iterative (Camera::undistort); a pixel beyond the fold
// of the distortion gets the nearest point the model reaches.
Eigen::Vector2d undistort_pixel(const Camera& camera, const Eigen::Vector2d& pixel);

// `image`, taken by `camera`, resampled as pinhole_camera(camera) would have
// taken it (bilinear, every channel; within half a pixel of the border the
// edge pixels are repeated, farther out `fill`). A camera without
// distortion gives the image back unchanged. Parallel over rows.
// Throws InvalidArgument when the image's size is not the camera's or the
// camera is invalid (Camera::validate).
Image undistort_image(const Camera& camera, const Image& image, float fill = 0.f);

struct UndistortedView {
  View view;    // the input view with camera = pinhole_camera(view.camera)
  Image image;  // undistort_image(view.camera, image)
};

// Both at once, for the common read-a-view-and-its-image case. A mask of the
// same view goes through undistort_image with the same camera.
UndistortedView undistort_view(const View& view, const Image& image, float fill = 0.f);

}  // namespace hairfab
