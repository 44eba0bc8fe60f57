// COLMAP binary model reader/writer. The layout (colmap_binary.h) is that of
// COLMAP's ReadCamerasBinary, ReadImagesBinary, ReadPoints3DBinary and their
// writers in src/colmap/scene/reconstruction_io_binary.cc; the checks are
// hairfab's own, since COLMAP trusts its files (a count of 2^62 makes it loop
// on a failed stream).
#include "hairfab/io/colmap_binary.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/colmap_model.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

using colmap_detail::ColmapImage;
using colmap_detail::ColmapImages;

// The smallest record of each file, to refuse a count the file cannot hold
// before looping over it: a camera with the 3 parameters of SIMPLE_PINHOLE,
// an image with an empty name and no 2D points, a point with no track.
constexpr std::size_t kMinCameraBytes = 4 + 4 + 8 + 8 + 3 * 8;
constexpr std::size_t kMinImageBytes = 4 + 7 * 8 + 4 + 1 + 8;
constexpr std::size_t kPoint2DBytes = 8 + 8 + 8;
constexpr std::size_t kMinPoint3DBytes = 8 + 3 * 8 + 3 + 8 + 8;
constexpr std::size_t kTrackElementBytes = 4 + 4;

// One double that must be finite; "<record> <field> is not finite" names
// it. The message is built only on failure: these run for every 2D point.
double read_finite(ByteReader& r, const std::string& record, const char* field) {
  const std::size_t at = r.offset();
  const double v = r.read<double>(field);
  if (!std::isfinite(v)) r.fail_at(at, record + " " + field + " is not finite");
  return v;
}

// require_elements with "<record> <field>" as the what, built only when the
// count does not fit.
void require_count(const ByteReader& r, std::uint64_t count, std::size_t elem_size,
                   const std::string& record, const char* field) {
  if (count > r.remaining() / elem_size) r.require_elements(count, elem_size, record + " " + field);
}

void expect_end(const ByteReader& r, std::uint64_t count, const char* records) {
  if (!r.at_end())
    r.fail(std::to_string(r.remaining()) + (r.remaining() == 1 ? " byte" : " bytes") +
           " after the last of the " + std::to_string(count) + " " + records +
           " the count announces");
}

std::unordered_map<std::uint32_t, Camera> parse_cameras(std::span<const char> bytes,
                                                        const std::string& source) {
  ByteReader r(bytes, source);
  const std::uint64_t count = r.read<std::uint64_t>("num_cameras");
  r.require_elements(count, kMinCameraBytes, "num_cameras");
  std::unordered_map<std::uint32_t, Camera> cameras;
  cameras.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::size_t at = r.offset();
    const std::uint32_t id = r.read<std::uint32_t>("camera_id");
    const std::string name = "camera " + std::to_string(id);
    const std::size_t model_at = r.offset();
    const std::int32_t model_id = r.read<std::int32_t>("model_id");
    if (model_id < 0 || model_id > int(CameraModel::kOpenCV)) {
      const std::string_view colmap_name = colmap_detail::colmap_model_name(model_id);
      if (!colmap_name.empty())
        r.fail_at(model_at, name + ": " + colmap_detail::unsupported_model_message(colmap_name));
      r.fail_at(model_at, name + ": unknown camera model_id " + std::to_string(model_id));
    }
    Camera c;
    c.model = static_cast<CameraModel>(model_id);  // hairfab's values are COLMAP's ids
    const std::size_t size_at = r.offset();
    const std::uint64_t w = r.read<std::uint64_t>("width"), h = r.read<std::uint64_t>("height");
    if (w == 0 || h == 0 || w > 65536 || h > 65536)
      r.fail_at(size_at, name + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                             " is outside 1..65536");
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    const std::vector<std::string> names = colmap_detail::param_names(c.model);
    std::array<double, 8> params{};
    for (std::size_t k = 0; k < names.size(); ++k)
      params[k] = read_finite(r, name + " parameter", names[k].c_str());
    c.set_params(std::span<const double>(params.data(), names.size()));
    try {
      c.validate();
    } catch (const InvalidArgument& e) {
      r.fail_at(at, name + ": invalid camera: " + e.what());
    }
    if (!cameras.emplace(id, c).second) r.fail_at(at, "duplicate camera_id " + std::to_string(id));
  }
  expect_end(r, count, "cameras");
  return cameras;
}

std::vector<ColmapImage> parse_images(std::span<const char> bytes, const std::string& source,
                                      const std::unordered_map<std::uint32_t, Camera>& cameras,
                                      const std::string& cameras_source) {
  ByteReader r(bytes, source);
  const std::uint64_t count = r.read<std::uint64_t>("num_images");
  r.require_elements(count, kMinImageBytes, "num_images");
  std::vector<ColmapImage> images;
  images.reserve(count);
  std::unordered_set<std::uint32_t> ids;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::size_t at = r.offset();
    ColmapImage image;
    image.id = r.read<std::uint32_t>("image_id");
    const std::string name = "image " + std::to_string(image.id);
    if (!ids.insert(image.id).second)
      r.fail_at(at, "duplicate image_id " + std::to_string(image.id));
    static constexpr const char* kPose[7] = {"qw", "qx", "qy", "qz", "tx", "ty", "tz"};
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = read_finite(r, name, kPose[k]);
    Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    const double norm = q.norm();
    if (!(norm > 1e-12))
      r.fail_at(at + 4, name + ": quaternion (qw qx qy qz) is zero, not a rotation");
    q.coeffs() /= norm;  // COLMAP normalises too
    const std::size_t camera_at = r.offset();
    const std::uint32_t camera_id = r.read<std::uint32_t>("camera_id");
    const auto cam = cameras.find(camera_id);
    if (cam == cameras.end())
      r.fail_at(camera_at,
                name + ": camera_id " + std::to_string(camera_id) + " is not in " + cameras_source);
    // The name runs to the first NUL; one that does not end in the file
    // would make COLMAP read past it.
    const std::span<const char> rest = bytes.subspan(r.offset());
    const auto nul = std::find(rest.begin(), rest.end(), '\0');
    if (nul == rest.end())
      r.fail(name + ": name has no terminating NUL in the " + std::to_string(rest.size()) +
             " bytes left");
    const std::size_t name_size = static_cast<std::size_t>(nul - rest.begin());
    image.view.image_name.assign(rest.data(), name_size);
    r.skip(name_size + 1, "name");

    const std::uint64_t num_points = r.read<std::uint64_t>("num_points2D");
    require_count(r, num_points, kPoint2DBytes, name, "num_points2D");
    image.points2d.reserve(num_points);
    for (std::uint64_t k = 0; k < num_points; ++k) {
      const double x = read_finite(r, name, "point2D x"), y = read_finite(r, name, "point2D y");
      r.read<std::uint64_t>("point3D_id");  // the tracks of points3D.bin say the same
      image.points2d.emplace_back(x, y);
    }
    image.view.camera = cam->second;
    image.view.camera.rotation = q.toRotationMatrix();
    image.view.camera.translation = Eigen::Vector3d(v[4], v[5], v[6]);
    images.push_back(std::move(image));
  }
  expect_end(r, count, "images");
  return images;
}

std::vector<ScenePoint> parse_points3d(std::span<const char> bytes, const std::string& source,
                                       const ColmapImages& images,
                                       const std::string& images_source) {
  ByteReader r(bytes, source);
  const std::uint64_t count = r.read<std::uint64_t>("num_points3D");
  r.require_elements(count, kMinPoint3DBytes, "num_points3D");
  std::vector<std::pair<std::uint64_t, ScenePoint>> points;
  points.reserve(count);
  std::unordered_set<std::uint64_t> ids;
  ids.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::size_t at = r.offset();
    const std::uint64_t id = r.read<std::uint64_t>("point3D_id");
    const std::string name = "point " + std::to_string(id);
    if (!ids.insert(id).second) r.fail_at(at, "duplicate point3D_id " + std::to_string(id));
    ScenePoint p;
    p.xyz.x() = read_finite(r, name, "x");
    p.xyz.y() = read_finite(r, name, "y");
    p.xyz.z() = read_finite(r, name, "z");
    for (int c = 0; c < 3; ++c) p.rgb[c] = r.read<std::uint8_t>("rgb");
    p.error = read_finite(r, name, "error");
    const std::uint64_t length = r.read<std::uint64_t>("track_length");
    require_count(r, length, kTrackElementBytes, name, "track_length");
    p.track.reserve(length);
    for (std::uint64_t k = 0; k < length; ++k) {
      const std::size_t element_at = r.offset();
      const std::uint32_t image_id = r.read<std::uint32_t>("track image_id");
      const std::uint32_t idx = r.read<std::uint32_t>("track point2D_idx");
      const auto view = images.view_of(image_id);
      if (!view)
        r.fail_at(element_at, name + ": track names image_id " + std::to_string(image_id) +
                                  ", which is not in " + images_source);
      const auto& points2d = images.points2d(*view);
      if (idx >= points2d.size())
        r.fail_at(element_at + 4, name + ": track names point2D_idx " + std::to_string(idx) +
                                      " of image " + std::to_string(image_id) + ", which has " +
                                      std::to_string(points2d.size()) + " points2D in " +
                                      images_source);
      p.track.push_back({*view, points2d[idx]});
    }
    points.emplace_back(id, std::move(p));
  }
  expect_end(r, count, "points");
  return colmap_detail::sorted_points(std::move(points));
}

Scene parse_model(std::span<const char> cameras_bin, std::span<const char> images_bin,
                  const std::span<const char>* points3d_bin, const std::string& cameras_source,
                  const std::string& images_source, const std::string& points3d_source) {
  const auto cameras = parse_cameras(cameras_bin, cameras_source);
  ColmapImages images(parse_images(images_bin, images_source, cameras, cameras_source));
  Scene scene;
  if (points3d_bin)
    scene.points = parse_points3d(*points3d_bin, points3d_source, images, images_source);
  scene.views = images.take_views();
  return scene;
}

}  // namespace

Scene parse_colmap_binary(std::span<const char> cameras_bin, std::span<const char> images_bin,
                          std::span<const char> points3d_bin, const std::string& cameras_source,
                          const std::string& images_source, const std::string& points3d_source) {
  return parse_model(cameras_bin, images_bin, &points3d_bin, cameras_source, images_source,
                     points3d_source);
}

Scene parse_colmap_binary(std::span<const char> cameras_bin, std::span<const char> images_bin,
                          const std::string& cameras_source, const std::string& images_source) {
  return parse_model(cameras_bin, images_bin, nullptr, cameras_source, images_source, "");
}

Scene read_colmap_binary(const std::filesystem::path& dir) {
  const std::filesystem::path cameras_path = dir / "cameras.bin", images_path = dir / "images.bin",
                              points_path = dir / "points3D.bin";
  // Mapped, not copied: points3D.bin of a large reconstruction runs to
  // hundreds of megabytes.
  const MappedFile cameras(cameras_path), images(images_path);
  std::error_code ec;
  if (!std::filesystem::exists(points_path, ec))
    return parse_colmap_binary(cameras.bytes(), images.bytes(), cameras_path.string(),
                               images_path.string());
  const MappedFile points(points_path);
  return parse_colmap_binary(cameras.bytes(), images.bytes(), points.bytes(), cameras_path.string(),
                             images_path.string(), points_path.string());
}

void write_colmap_binary(const Scene& scene, const std::filesystem::path& dir) {
  const colmap_detail::ColmapLayout layout =
      colmap_detail::layout_for_writing(scene, std::string_view("\0", 1));
  const std::size_t n = scene.views.size();
  std::string cameras, images, points;
  append_pod<std::uint64_t>(cameras, n);
  append_pod<std::uint64_t>(images, n);
  for (std::size_t i = 0; i < n; ++i) {
    const View& view = scene.views[i];
    const Camera& c = view.camera;
    const auto id = static_cast<std::uint32_t>(i + 1);
    append_pod<std::uint32_t>(cameras, id);
    append_pod<std::int32_t>(cameras, static_cast<std::int32_t>(c.model));
    append_pod<std::uint64_t>(cameras, std::uint64_t(c.width));
    append_pod<std::uint64_t>(cameras, std::uint64_t(c.height));
    const std::vector<double> params = c.params();
    append_pod_array(cameras, params.data(), params.size());

    Eigen::Quaterniond q(c.rotation);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation; COLMAP's habit of w >= 0
    append_pod<std::uint32_t>(images, id);
    for (double x :
         {q.w(), q.x(), q.y(), q.z(), c.translation.x(), c.translation.y(), c.translation.z()})
      append_pod<double>(images, x);
    append_pod<std::uint32_t>(images, id);  // one camera per view
    images.append(view.image_name);
    images.push_back('\0');
    append_pod<std::uint64_t>(images, layout.points2d[i].size());
    for (const auto& p : layout.points2d[i]) {
      append_pod<double>(images, p.pixel.x());
      append_pod<double>(images, p.pixel.y());
      append_pod<std::uint64_t>(images, p.point3d_id);
    }
  }
  append_pod<std::uint64_t>(points, scene.points.size());
  for (std::size_t j = 0; j < scene.points.size(); ++j) {
    const ScenePoint& p = scene.points[j];
    append_pod<std::uint64_t>(points, j + 1);
    append_pod_array(points, p.xyz.data(), 3);
    append_pod_array(points, p.rgb.data(), 3);
    append_pod<double>(points, p.error);
    append_pod<std::uint64_t>(points, p.track.size());
    for (std::size_t k = 0; k < p.track.size(); ++k) {
      append_pod<std::uint32_t>(points, p.track[k].view + 1);
      append_pod<std::uint32_t>(points, layout.point2d_idx[j][k]);
    }
  }

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the folder: " + ec.message());
  write_bytes_atomically(dir / "cameras.bin", cameras);
  write_bytes_atomically(dir / "images.bin", images);
  write_bytes_atomically(dir / "points3D.bin", points);
}

}  // namespace hairfab::io
