#include "hairfab/core/undistort.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

Camera pinhole_camera(const Camera& camera) {
  Camera c = camera;
  if (camera_model_has_one_focal(camera.model)) c.fy = c.fx;
  c.model = CameraModel::kPinhole;
  c.k1 = c.k2 = c.p1 = c.p2 = 0;
  return c;
}

Eigen::Vector2d undistort_pixel(const Camera& camera, const Eigen::Vector2d& pixel) {
  const Camera pinhole = pinhole_camera(camera);
  const Eigen::Vector2d n =
      camera.undistort({(pixel.x() - camera.cx) / camera.fx, (pixel.y() - camera.cy) / camera.fy});
  return {pinhole.fx * n.x() + pinhole.cx, pinhole.fy * n.y() + pinhole.cy};
}

Image undistort_image(const Camera& camera, const Image& image, float fill) {
  try {
    camera.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("undistort camera", e.what());
  }
  if (image.width != camera.width || image.height != camera.height || image.channels <= 0 ||
      image.data.size() != static_cast<std::size_t>(image.width) * image.height * image.channels)
    throw InvalidArgument("undistort image",
                          std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
                              std::to_string(image.channels) + " (" +
                              std::to_string(image.data.size()) + " values) does not match the " +
                              std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                              " camera");
  if (!camera.is_distorted()) return image;
  const Camera pinhole = pinhole_camera(camera);
  const int w = image.width, h = image.height, nc = image.channels;
  Image out(w, h, nc, fill);
  parallel_for(
      0, std::size_t(h),
      [&](std::size_t row) {
        const int y = int(row);
        for (int x = 0; x < w; ++x) {
          const Eigen::Vector2d d = camera.distort(
              {(x + 0.5 - pinhole.cx) / pinhole.fx, (y + 0.5 - pinhole.cy) / pinhole.fy});
          // The source point in pixels, then in pixel-centre coordinates
          // (centre of pixel i at i), where bilinear weights are plain fractions.
          const double sx = camera.fx * d.x() + camera.cx, sy = camera.fy * d.y() + camera.cy;
          if (!(sx >= 0 && sx <= w && sy >= 0 && sy <= h)) continue;  // NaN too: fill
          sample_bilinear(image, float(sx - 0.5), float(sy - 0.5), &out.at(x, y, 0));
        }
      },
      4);
  return out;
}

UndistortedView undistort_view(const View& view, const Image& image, float fill) {
  UndistortedView out;
  out.image = undistort_image(view.camera, image, fill);
  out.view = view;
  out.view.camera = pinhole_camera(view.camera);
  return out;
}

}  // namespace hairfab
