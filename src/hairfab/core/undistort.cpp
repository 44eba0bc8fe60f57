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
          const double gx = sx - 0.5, gy = sy - 0.5;
          const int x0 = int(std::floor(gx)), y0 = int(std::floor(gy));
          const float tx = float(gx - x0), ty = float(gy - y0);
          const int xa = std::max(x0, 0), xb = std::min(x0 + 1, w - 1);
          const int ya = std::max(y0, 0), yb = std::min(y0 + 1, h - 1);
          for (int c = 0; c < nc; ++c) {
            const float top = (1 - tx) * image.at(xa, ya, c) + tx * image.at(xb, ya, c);
            const float bottom = (1 - tx) * image.at(xa, yb, c) + tx * image.at(xb, yb, c);
            out.at(x, y, c) = (1 - ty) * top + ty * bottom;
          }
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
