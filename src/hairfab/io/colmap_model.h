// What the COLMAP text (colmap.cpp) and binary (colmap_binary.cpp) readers
// and writers share, so that both formats give the same Scene from the same
// model and write the same model from the same Scene: COLMAP's model ids,
// the image table tracks are resolved against, and the ids and 2D points the
// writers lay out. Internal to io; users include colmap.h / colmap_binary.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hairfab/core/camera.h"

namespace hairfab::io::colmap_detail {

// COLMAP's name of model id `id` (CameraModelId in src/colmap/sensor/models.h:
// SIMPLE_PINHOLE 0, PINHOLE 1, SIMPLE_RADIAL 2, RADIAL 3, OPENCV 4,
// OPENCV_FISHEYE 5, FULL_OPENCV 6, ... EQUIRECTANGULAR 17); empty for an id
// COLMAP does not have.
std::string_view colmap_model_name(std::int64_t id);
// Whether COLMAP has a model of this name, to say "unsupported" for it
// rather than "unknown".
bool is_colmap_model_name(std::string_view name);
// "camera model FULL_OPENCV is not supported (hairfab handles ...); undistort
// the images first, e.g. with colmap image_undistorter".
std::string unsupported_model_message(std::string_view name);
// The parameter names of a model ("fx", "fy", "cx", ...), COLMAP's order.
std::vector<std::string> param_names(CameraModel model);

// One image as read: its COLMAP id, the view, and all its 2D points (X Y),
// those without a 3D point too, since tracks index them by position.
struct ColmapImage {
  std::uint32_t id = 0;
  View view;
  std::vector<Eigen::Vector2d> points2d;
};

// The images in IMAGE_ID order, looked up by id while tracks are read.
// IMAGE_ID order, not file order: COLMAP 3.8 writes its hash map's order,
// so only the ids say which view is which, and sorting gives the same view
// indices from text and binary, whoever wrote them. Ids must be unique (the
// parsers check, with the file and line or offset).
class ColmapImages {
 public:
  explicit ColmapImages(std::vector<ColmapImage> images);
  // The view index of IMAGE_ID `id`; nullopt when no image has it.
  std::optional<std::uint32_t> view_of(std::uint32_t id) const;
  const std::vector<Eigen::Vector2d>& points2d(std::uint32_t view) const {
    return images_[view].points2d;
  }
  // Moves the views out; the table is spent.
  std::vector<View> take_views();

 private:
  std::vector<ColmapImage> images_;
  std::unordered_map<std::uint32_t, std::uint32_t> index_;
};

// The points as read, keyed by POINT3D_ID (unique, checked by the parsers),
// in POINT3D_ID order for the same reason as the images.
std::vector<ScenePoint> sorted_points(std::vector<std::pair<std::uint64_t, ScenePoint>> points);

// The ids and indices both writers give a scene: camera and IMAGE_ID i + 1
// for view i, POINT3D_ID j + 1 for scene.points[j], and in each image one 2D
// point per track element that names it, in point order.
struct ColmapLayout {
  struct Point2D {
    Eigen::Vector2d pixel;
    std::uint64_t point3d_id = 0;
  };
  std::vector<std::vector<Point2D>> points2d;           // per view
  std::vector<std::vector<std::uint32_t>> point2d_idx;  // per point, per track element
};

// Checks what a COLMAP model cannot hold and lays the scene out. Throws
// InvalidArgument naming the field (scene.views[3].camera, ...): an invalid
// camera (Camera::validate), fx != fy on a one-focal model, an image name
// that is empty or holds one of `forbidden_in_names`, a non-finite point,
// error or pixel, a track naming a view the scene does not have.
ColmapLayout layout_for_writing(const Scene& scene, std::string_view forbidden_in_names);

}  // namespace hairfab::io::colmap_detail
