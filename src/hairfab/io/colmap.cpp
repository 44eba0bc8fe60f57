// COLMAP text model reader/writer. Format: https://colmap.github.io/format.html
// and COLMAP's own src/colmap/scene/reconstruction_io_text.cc (ReadCamerasText,
// ReadImagesText, ReadPoints3DText), whose reading rules this parser follows.
#include "hairfab/io/colmap.h"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/colmap_binary.h"
#include "hairfab/io/colmap_model.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

using colmap_detail::ColmapImage;
using colmap_detail::ColmapImages;

constexpr std::string_view kWhitespace = " \t";

std::string_view trim(std::string_view s) {
  std::size_t b = s.find_first_not_of(kWhitespace);
  if (b == std::string_view::npos) return {};
  std::size_t e = s.find_last_not_of(kWhitespace);
  return s.substr(b, e - b + 1);
}

bool is_skippable(std::string_view line) {
  line = trim(line);
  return line.empty() || line.front() == '#';
}

std::uint32_t parse_id(const LineReader& r, std::string_view token, std::string_view what) {
  long long v = r.parse_int(token, what);
  if (v < 0 || v > std::numeric_limits<std::uint32_t>::max())
    r.fail(std::string(what) + " " + std::to_string(v) + " is outside 0..4294967295");
  return static_cast<std::uint32_t>(v);
}

double parse_finite(const LineReader& r, std::string_view token, std::string_view what) {
  double v = r.parse_double(token, what);
  if (!std::isfinite(v))
    r.fail(std::string(what) + " is not finite ('" + std::string(token) + "')");
  return v;
}

void validate_camera_or_fail(const LineReader& r, const Camera& c) {
  try {
    c.validate();
  } catch (const InvalidArgument& e) {
    r.fail(std::string("invalid camera: ") + e.what());
  }
}

std::unordered_map<std::uint32_t, Camera> parse_cameras(std::span<const char> bytes,
                                                        const std::string& source) {
  LineReader r(bytes, source);
  std::unordered_map<std::uint32_t, Camera> cameras;
  std::string_view line;
  while (r.next(line)) {
    if (is_skippable(line)) continue;
    auto tok = split_tokens(line);
    if (tok.size() < 4)
      r.fail("expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS..., got " + std::to_string(tok.size()) +
             " fields");
    const std::uint32_t id = parse_id(r, tok[0], "CAMERA_ID");
    Camera c;
    auto model = parse_camera_model(tok[1]);
    std::string model_name(tok[1].substr(0, 40));
    if (!model) {
      if (colmap_detail::is_colmap_model_name(tok[1]))
        r.fail(colmap_detail::unsupported_model_message(model_name));
      r.fail("unknown camera model '" + model_name + "'");
    }
    c.model = *model;
    long long w = r.parse_int(tok[2], "WIDTH"), h = r.parse_int(tok[3], "HEIGHT");
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
      r.fail("image size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1..65536");
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    const std::size_t num_params = tok.size() - 4;
    const std::size_t expected = camera_model_num_params(c.model);
    if (num_params != expected)
      r.fail(model_name + " expects " + std::to_string(expected) + " parameters (" +
             std::string(camera_model_params(c.model)) + "), got " + std::to_string(num_params));
    const std::vector<std::string> names = colmap_detail::param_names(c.model);
    std::vector<double> params(num_params);
    for (std::size_t i = 0; i < num_params; ++i) params[i] = parse_finite(r, tok[4 + i], names[i]);
    c.set_params(params);
    validate_camera_or_fail(r, c);
    if (!cameras.emplace(id, c).second) r.fail("duplicate CAMERA_ID " + std::to_string(id));
  }
  return cameras;
}

// A POINTS2D line: (X Y POINT3D_ID) triples. The positions are kept (tracks
// name them by index); the POINT3D_IDs are checked, not kept: the tracks of
// points3D.txt say the same.
std::vector<Eigen::Vector2d> parse_points2d(const LineReader& r, std::string_view line) {
  auto tok = split_tokens(line);
  if (tok.size() % 3 != 0)
    r.fail("POINTS2D line has " + std::to_string(tok.size()) +
           " fields, expected (X Y POINT3D_ID) triples");
  std::vector<Eigen::Vector2d> points;
  points.reserve(tok.size() / 3);
  for (std::size_t i = 0; i < tok.size(); i += 3) {
    const double x = parse_finite(r, tok[i], "POINTS2D X");
    const double y = parse_finite(r, tok[i + 1], "POINTS2D Y");
    if (r.parse_int(tok[i + 2], "POINT3D_ID") < -1) r.fail("POINT3D_ID must be -1 or an id");
    points.emplace_back(x, y);
  }
  return points;
}

std::vector<ColmapImage> parse_images(std::span<const char> bytes, const std::string& source,
                                      const std::unordered_map<std::uint32_t, Camera>& cameras,
                                      const std::string& cameras_source) {
  LineReader r(bytes, source);
  std::vector<ColmapImage> images;
  std::unordered_set<std::uint32_t> image_ids;
  std::string_view line;
  while (r.next(line)) {
    if (is_skippable(line)) continue;
    auto tok = split_tokens(line);
    if (tok.size() < 10)
      r.fail("expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME, got " +
             std::to_string(tok.size()) + " fields");
    const std::uint32_t image_id = parse_id(r, tok[0], "IMAGE_ID");
    if (!image_ids.insert(image_id).second)
      r.fail("duplicate IMAGE_ID " + std::to_string(image_id));
    static constexpr const char* kNames[7] = {"QW", "QX", "QY", "QZ", "TX", "TY", "TZ"};
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = parse_finite(r, tok[1 + i], kNames[i]);
    Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
    const double norm = q.norm();
    if (!(norm > 1e-12)) r.fail("quaternion (QW QX QY QZ) is zero, not a rotation");
    q.coeffs() /= norm;  // COLMAP normalises too
    const std::uint32_t camera_id = parse_id(r, tok[8], "CAMERA_ID");
    auto cam = cameras.find(camera_id);
    if (cam == cameras.end())
      r.fail("CAMERA_ID " + std::to_string(camera_id) + " is not in " + cameras_source);
    // NAME: the rest of the line, so names with spaces written by other tools
    // survive (COLMAP itself stops at the first space).
    const std::size_t name_begin = static_cast<std::size_t>(tok[9].data() - line.data());
    std::string_view name = trim(line.substr(name_begin));

    ColmapImage image;
    image.id = image_id;
    image.view.camera = cam->second;
    image.view.camera.rotation = q.toRotationMatrix();
    image.view.camera.translation = Eigen::Vector3d(v[4], v[5], v[6]);
    image.view.image_name = std::string(name);
    validate_camera_or_fail(r, image.view.camera);

    // The next line belongs to this image whatever it holds; a file that
    // ends right after the image line simply has no observations.
    std::string_view points;
    if (r.next(points)) image.points2d = parse_points2d(r, points);
    images.push_back(std::move(image));
  }
  return images;
}

std::vector<ScenePoint> parse_points3d(std::span<const char> bytes, const std::string& source,
                                       const ColmapImages& images,
                                       const std::string& images_source) {
  LineReader r(bytes, source);
  std::vector<std::pair<std::uint64_t, ScenePoint>> points;
  std::unordered_set<std::uint64_t> ids;
  std::string_view line;
  while (r.next(line)) {
    if (is_skippable(line)) continue;
    auto tok = split_tokens(line);
    if (tok.size() < 8 || tok.size() % 2 != 0)
      r.fail("expected POINT3D_ID X Y Z R G B ERROR TRACK[] as (IMAGE_ID POINT2D_IDX) pairs, got " +
             std::to_string(tok.size()) + " fields");
    const long long id = r.parse_int(tok[0], "POINT3D_ID");
    if (id < 0) r.fail("POINT3D_ID " + std::to_string(id) + " is negative");
    if (!ids.insert(std::uint64_t(id)).second)
      r.fail("duplicate POINT3D_ID " + std::to_string(id));
    ScenePoint p;
    p.xyz = Eigen::Vector3d(parse_finite(r, tok[1], "X"), parse_finite(r, tok[2], "Y"),
                            parse_finite(r, tok[3], "Z"));
    static constexpr const char* kChannels[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      const long long v = r.parse_int(tok[4 + c], kChannels[c]);
      if (v < 0 || v > 255)
        r.fail(std::string(kChannels[c]) + " " + std::to_string(v) + " is outside 0..255");
      p.rgb[c] = static_cast<std::uint8_t>(v);
    }
    p.error = parse_finite(r, tok[7], "ERROR");
    p.track.reserve((tok.size() - 8) / 2);
    for (std::size_t i = 8; i < tok.size(); i += 2) {
      const std::uint32_t image_id = parse_id(r, tok[i], "TRACK IMAGE_ID");
      const std::uint32_t idx = parse_id(r, tok[i + 1], "TRACK POINT2D_IDX");
      const auto view = images.view_of(image_id);
      if (!view)
        r.fail("TRACK names IMAGE_ID " + std::to_string(image_id) + ", which is not in " +
               images_source);
      const auto& points2d = images.points2d(*view);
      if (idx >= points2d.size())
        r.fail("TRACK names POINT2D_IDX " + std::to_string(idx) + " of IMAGE_ID " +
               std::to_string(image_id) + ", which has " + std::to_string(points2d.size()) +
               " POINTS2D in " + images_source);
      p.track.push_back({*view, points2d[idx]});
    }
    points.emplace_back(std::uint64_t(id), std::move(p));
  }
  return colmap_detail::sorted_points(std::move(points));
}

}  // namespace

Scene parse_colmap_text(std::span<const char> cameras_txt, std::span<const char> images_txt,
                        std::span<const char> points3d_txt, const std::string& cameras_source,
                        const std::string& images_source, const std::string& points3d_source) {
  const auto cameras = parse_cameras(cameras_txt, cameras_source);
  ColmapImages images(parse_images(images_txt, images_source, cameras, cameras_source));
  Scene scene;
  scene.points = parse_points3d(points3d_txt, points3d_source, images, images_source);
  scene.views = images.take_views();
  return scene;
}

Scene parse_colmap_text(std::span<const char> cameras_txt, std::span<const char> images_txt,
                        const std::string& cameras_source, const std::string& images_source) {
  return parse_colmap_text(cameras_txt, images_txt, std::span<const char>(), cameras_source,
                           images_source);
}

Scene read_colmap_text(const std::filesystem::path& dir) {
  const std::filesystem::path cameras_path = dir / "cameras.txt", images_path = dir / "images.txt",
                              points_path = dir / "points3D.txt";
  std::vector<char> cameras = read_file_bytes(cameras_path);
  std::vector<char> images = read_file_bytes(images_path);
  std::error_code ec;
  std::vector<char> points;
  if (std::filesystem::exists(points_path, ec)) points = read_file_bytes(points_path);
  return parse_colmap_text(cameras, images, points, cameras_path.string(), images_path.string(),
                           points_path.string());
}

namespace {

void append_number(std::string& out, double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, ptr);
}

}  // namespace

void write_colmap_text(const Scene& scene, const std::filesystem::path& dir) {
  const colmap_detail::ColmapLayout layout = colmap_detail::layout_for_writing(scene, " \t\r\n");
  const std::size_t n = scene.views.size();
  std::size_t observations = 0;
  for (const auto& p : scene.points) observations += p.track.size();
  std::string cameras =
      "# Camera list with one line of data per camera:\n"
      "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
      "# Number of cameras: " +
      std::to_string(n) + "\n";
  std::string images =
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "# Number of images: " +
      std::to_string(n) + ", mean observations per image: ";
  append_number(images, n ? double(observations) / double(n) : 0.0);
  images += '\n';
  for (std::size_t i = 0; i < n; ++i) {
    const View& view = scene.views[i];
    const Camera& c = view.camera;
    const std::string id = std::to_string(i + 1);

    cameras += id + " " + std::string(camera_model_name(c.model)) + " " + std::to_string(c.width) +
               " " + std::to_string(c.height);
    for (double p : c.params()) {
      cameras += ' ';
      append_number(cameras, p);
    }
    cameras += '\n';

    Eigen::Quaterniond q(c.rotation);
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation; COLMAP's habit of w >= 0
    images += id;
    for (double x :
         {q.w(), q.x(), q.y(), q.z(), c.translation.x(), c.translation.y(), c.translation.z()}) {
      images += ' ';
      append_number(images, x);
    }
    images += " " + id + " " + view.image_name + "\n";
    bool first = true;
    for (const auto& p : layout.points2d[i]) {
      if (!first) images += ' ';
      first = false;
      append_number(images, p.pixel.x());
      images += ' ';
      append_number(images, p.pixel.y());
      images += ' ' + std::to_string(p.point3d_id);
    }
    images += '\n';
  }

  std::string points =
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      "# Number of points: " +
      std::to_string(scene.points.size()) + ", mean track length: ";
  append_number(points, scene.points.empty()
                            ? 0.0
                            : double(observations) / double(scene.points.size()));
  points += '\n';
  for (std::size_t j = 0; j < scene.points.size(); ++j) {
    const ScenePoint& p = scene.points[j];
    points += std::to_string(j + 1);
    for (double x : {p.xyz.x(), p.xyz.y(), p.xyz.z()}) {
      points += ' ';
      append_number(points, x);
    }
    for (std::uint8_t c : p.rgb) points += ' ' + std::to_string(int(c));
    points += ' ';
    append_number(points, p.error);
    for (std::size_t k = 0; k < p.track.size(); ++k)
      points += ' ' + std::to_string(p.track[k].view + 1) + ' ' +
                std::to_string(layout.point2d_idx[j][k]);
    points += '\n';
  }

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the folder: " + ec.message());
  write_bytes_atomically(dir / "cameras.txt", cameras);
  write_bytes_atomically(dir / "images.txt", images);
  write_bytes_atomically(dir / "points3D.txt", points);
}

Scene read_colmap_model(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw IoError(dir.string(), "is not a folder (expected a COLMAP model folder)");
  auto has = [&](const std::filesystem::path& d, const char* name) {
    std::error_code e;
    return std::filesystem::is_regular_file(d / name, e);
  };
  if (has(dir, "cameras.bin") && has(dir, "images.bin")) return read_colmap_binary(dir);
  if (has(dir, "cameras.txt") && has(dir, "images.txt")) return read_colmap_text(dir);
  std::string hint;
  if (has(dir / "0", "cameras.bin") || has(dir / "0", "cameras.txt"))
    hint = "; " + (dir / "0").string() + " holds one (COLMAP's sparse/0 layout)";
  throw IoError(dir.string(),
                "no COLMAP model: expected cameras.bin and images.bin, or cameras.txt and "
                "images.txt" + hint);
}

}  // namespace hairfab::io
