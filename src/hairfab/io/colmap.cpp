// COLMAP text model reader/writer. Format: https://colmap.github.io/format.html
// and COLMAP's own src/colmap/scene/reconstruction_io (ReadCamerasText,
// ReadImagesText), whose reading rules this parser follows.
#include "hairfab/io/colmap.h"

#include <Eigen/Geometry>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab::io {
namespace {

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

// COLMAP models hairfab does not implement, to say "unsupported" rather than
// "unknown" for them.
bool is_other_colmap_model(std::string_view name) {
  static const std::array<std::string_view, 12> kOthers = {"RADIAL",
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
                                                           "SIMPLE_FISHEYE"};
  for (std::string_view m : kOthers)
    if (m == name) return true;
  return false;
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
      if (is_other_colmap_model(tok[1]))
        r.fail("camera model " + model_name +
               " is not supported (hairfab handles SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL); "
               "undistort the images first, e.g. with colmap image_undistorter");
      r.fail("unknown camera model '" + model_name + "'");
    }
    c.model = *model;
    long long w = r.parse_int(tok[2], "WIDTH"), h = r.parse_int(tok[3], "HEIGHT");
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
      r.fail("image size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1..65536");
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    const std::size_t num_params = tok.size() - 4;
    auto expect_params = [&](std::size_t n, const char* names) {
      if (num_params != n)
        r.fail(model_name + " expects " + std::to_string(n) + " parameters (" + names + "), got " +
               std::to_string(num_params));
    };
    auto param = [&](std::size_t i, const char* what) { return parse_finite(r, tok[4 + i], what); };
    switch (c.model) {
      case CameraModel::kSimplePinhole:
        expect_params(3, "f cx cy");
        c.fx = c.fy = param(0, "f");
        c.cx = param(1, "cx");
        c.cy = param(2, "cy");
        break;
      case CameraModel::kPinhole:
        expect_params(4, "fx fy cx cy");
        c.fx = param(0, "fx");
        c.fy = param(1, "fy");
        c.cx = param(2, "cx");
        c.cy = param(3, "cy");
        break;
      case CameraModel::kSimpleRadial:
        expect_params(4, "f cx cy k");
        c.fx = c.fy = param(0, "f");
        c.cx = param(1, "cx");
        c.cy = param(2, "cy");
        c.k1 = param(3, "k");
        break;
    }
    validate_camera_or_fail(r, c);
    if (!cameras.emplace(id, c).second) r.fail("duplicate CAMERA_ID " + std::to_string(id));
  }
  return cameras;
}

// Checks a POINTS2D line: (X Y POINT3D_ID) triples. hairfab does not keep
// them, but a malformed line means a damaged file.
void check_points2d(const LineReader& r, std::string_view line) {
  auto tok = split_tokens(line);
  if (tok.size() % 3 != 0)
    r.fail("POINTS2D line has " + std::to_string(tok.size()) +
           " fields, expected (X Y POINT3D_ID) triples");
  for (std::size_t i = 0; i < tok.size(); i += 3) {
    parse_finite(r, tok[i], "POINTS2D X");
    parse_finite(r, tok[i + 1], "POINTS2D Y");
    if (r.parse_int(tok[i + 2], "POINT3D_ID") < -1) r.fail("POINT3D_ID must be -1 or an id");
  }
}

}  // namespace

Scene parse_colmap_text(std::span<const char> cameras_txt, std::span<const char> images_txt,
                        const std::string& cameras_source, const std::string& images_source) {
  const auto cameras = parse_cameras(cameras_txt, cameras_source);
  LineReader r(images_txt, images_source);
  Scene scene;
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

    View view;
    view.camera = cam->second;
    view.camera.rotation = q.toRotationMatrix();
    view.camera.translation = Eigen::Vector3d(v[4], v[5], v[6]);
    view.image_name = std::string(name);
    validate_camera_or_fail(r, view.camera);

    // The next line belongs to this image whatever it holds; a file that
    // ends right after the image line simply has no observations.
    std::string_view points;
    if (r.next(points)) check_points2d(r, points);
    scene.views.push_back(std::move(view));
  }
  return scene;
}

Scene read_colmap_text(const std::filesystem::path& dir) {
  const std::filesystem::path cameras_path = dir / "cameras.txt", images_path = dir / "images.txt";
  std::vector<char> cameras = read_file_bytes(cameras_path);
  std::vector<char> images = read_file_bytes(images_path);
  return parse_colmap_text(cameras, images, cameras_path.string(), images_path.string());
}

namespace {

void append_number(std::string& out, double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, ptr);
}

}  // namespace

void write_colmap_text(const Scene& scene, const std::filesystem::path& dir) {
  const std::size_t n = scene.views.size();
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
      std::to_string(n) + ", mean observations per image: 0\n";
  for (std::size_t i = 0; i < n; ++i) {
    const View& view = scene.views[i];
    const Camera& c = view.camera;
    const std::string field = "scene.views[" + std::to_string(i) + "]";
    try {
      c.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(field + ".camera", e.what());
    }
    if (c.model != CameraModel::kPinhole && c.fx != c.fy)
      throw InvalidArgument(field + ".camera.fy", std::string(camera_model_name(c.model)) +
                                                      " has one focal length; fx and fy differ");
    if (view.image_name.empty() || view.image_name.find_first_of(" \t\r\n") != std::string::npos)
      throw InvalidArgument(field + ".image_name",
                            "'" + view.image_name + "' must be non-empty without whitespace");
    const std::string id = std::to_string(i + 1);

    cameras += id + " " + std::string(camera_model_name(c.model)) + " " + std::to_string(c.width) +
               " " + std::to_string(c.height);
    std::vector<double> params;
    switch (c.model) {
      case CameraModel::kSimplePinhole:
        params = {c.fx, c.cx, c.cy};
        break;
      case CameraModel::kPinhole:
        params = {c.fx, c.fy, c.cx, c.cy};
        break;
      case CameraModel::kSimpleRadial:
        params = {c.fx, c.cx, c.cy, c.k1};
        break;
    }
    for (double p : params) {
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
    images += " " + id + " " + view.image_name + "\n\n";  // empty POINTS2D line
  }
  const std::string points =
      "# 3D point list with one line of data per point:\n"
      "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
      "# Number of points: 0, mean track length: 0\n";

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the folder: " + ec.message());
  write_bytes_atomically(dir / "cameras.txt", cameras);
  write_bytes_atomically(dir / "images.txt", images);
  write_bytes_atomically(dir / "points3D.txt", points);
}

}  // namespace hairfab::io
