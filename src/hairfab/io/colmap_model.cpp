#include "hairfab/io/colmap_model.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "hairfab/util/error.h"

namespace hairfab::io::colmap_detail {

namespace {

// Indexed by COLMAP's model id (src/colmap/sensor/models.h, CameraModelId).
constexpr std::array<std::string_view, 18> kColmapModels = {"SIMPLE_PINHOLE",
                                                            "PINHOLE",
                                                            "SIMPLE_RADIAL",
                                                            "RADIAL",
                                                            "OPENCV",
                                                            "OPENCV_FISHEYE",
                                                            "FULL_OPENCV",
                                                            "FOV",
                                                            "SIMPLE_RADIAL_FISHEYE",
                                                            "RADIAL_FISHEYE",
                                                            "THIN_PRISM_FISHEYE",
                                                            "RAD_TAN_THIN_PRISM_FISHEYE",
                                                            "SIMPLE_DIVISION",
                                                            "DIVISION",
                                                            "SIMPLE_FISHEYE",
                                                            "FISHEYE",
                                                            "EUCM",
                                                            "EQUIRECTANGULAR"};

}  // namespace

std::string_view colmap_model_name(std::int64_t id) {
  if (id < 0 || id >= std::int64_t(kColmapModels.size())) return {};
  return kColmapModels[std::size_t(id)];
}

bool is_colmap_model_name(std::string_view name) {
  return std::find(kColmapModels.begin(), kColmapModels.end(), name) != kColmapModels.end();
}

std::string unsupported_model_message(std::string_view name) {
  return "camera model " + std::string(name) +
         " is not supported (hairfab handles SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, "
         "OPENCV); undistort the images first, e.g. with colmap image_undistorter";
}

std::vector<std::string> param_names(CameraModel model) {
  std::vector<std::string> names;
  std::string_view list = camera_model_params(model);
  while (!list.empty()) {
    const std::size_t space = list.find(' ');
    names.emplace_back(list.substr(0, space));
    list = space == std::string_view::npos ? std::string_view() : list.substr(space + 1);
  }
  return names;
}

ColmapImages::ColmapImages(std::vector<ColmapImage> images) : images_(std::move(images)) {
  std::sort(images_.begin(), images_.end(),
            [](const ColmapImage& a, const ColmapImage& b) { return a.id < b.id; });
  index_.reserve(images_.size());
  for (std::size_t i = 0; i < images_.size(); ++i)
    index_.emplace(images_[i].id, static_cast<std::uint32_t>(i));
}

std::optional<std::uint32_t> ColmapImages::view_of(std::uint32_t id) const {
  const auto it = index_.find(id);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

std::vector<View> ColmapImages::take_views() {
  std::vector<View> views;
  views.reserve(images_.size());
  for (ColmapImage& image : images_) views.push_back(std::move(image.view));
  images_.clear();
  index_.clear();
  return views;
}

std::vector<ScenePoint> sorted_points(std::vector<std::pair<std::uint64_t, ScenePoint>> points) {
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ScenePoint> out;
  out.reserve(points.size());
  for (auto& p : points) out.push_back(std::move(p.second));
  return out;
}

ColmapLayout layout_for_writing(const Scene& scene, std::string_view forbidden_in_names) {
  const std::size_t n = scene.views.size();
  if (n > std::size_t(0xFFFFFFFEu))
    throw InvalidArgument("scene.views", "has more views than COLMAP's 32-bit IMAGE_ID holds");
  for (std::size_t i = 0; i < n; ++i) {
    const View& view = scene.views[i];
    const Camera& c = view.camera;
    const std::string field = "scene.views[" + std::to_string(i) + "]";
    try {
      c.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(field + ".camera", e.what());
    }
    if (camera_model_has_one_focal(c.model) && c.fx != c.fy)
      throw InvalidArgument(field + ".camera.fy", std::string(camera_model_name(c.model)) +
                                                      " has one focal length; fx and fy differ");
    if (view.image_name.empty() ||
        view.image_name.find_first_of(forbidden_in_names) != std::string::npos)
      throw InvalidArgument(
          field + ".image_name",
          "'" + view.image_name + "' must be non-empty without " +
              (forbidden_in_names.find(' ') != std::string_view::npos ? "whitespace"
                                                                      : "NUL characters"));
  }
  ColmapLayout layout;
  layout.points2d.resize(n);
  layout.point2d_idx.resize(scene.points.size());
  for (std::size_t j = 0; j < scene.points.size(); ++j) {
    const ScenePoint& p = scene.points[j];
    const std::string field = "scene.points[" + std::to_string(j) + "]";
    if (!p.xyz.allFinite()) throw InvalidArgument(field + ".xyz", "must be finite");
    if (!std::isfinite(p.error)) throw InvalidArgument(field + ".error", "must be finite");
    layout.point2d_idx[j].reserve(p.track.size());
    for (std::size_t k = 0; k < p.track.size(); ++k) {
      const PointObservation& o = p.track[k];
      const std::string element = field + ".track[" + std::to_string(k) + "]";
      if (o.view >= n)
        throw InvalidArgument(
            element + ".view",
            "is " + std::to_string(o.view) + " but the scene has " + std::to_string(n) + " views");
      if (!o.pixel.allFinite()) throw InvalidArgument(element + ".pixel", "must be finite");
      auto& image_points = layout.points2d[o.view];
      layout.point2d_idx[j].push_back(static_cast<std::uint32_t>(image_points.size()));
      image_points.push_back({o.pixel, j + 1});
    }
  }
  return layout;
}

}  // namespace hairfab::io::colmap_detail
