#include "hairfab/mvs/orientation_cost.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/orient/orientation_field.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

Eigen::Matrix3d intrinsics(const Camera& c) {
  Eigen::Matrix3d k;
  k << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
  return k;
}

// q~ = z A p~ + b: the reference pixel p (COLMAP coordinates) at camera depth
// z seen in the neighbour, for pinhole cameras.
struct PlaneMap {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
};

PlaneMap plane_map(const Camera& ref, const Camera& other) {
  const Eigen::Matrix3d r_rel = other.rotation * ref.rotation.transpose();
  const Eigen::Vector3d t_rel = other.translation - r_rel * ref.translation;
  return {intrinsics(other) * r_rel * intrinsics(ref).inverse(), intrinsics(other) * t_rel};
}

void require_pinhole(const Camera& c, const char* what) {
  if (c.is_distorted())
    throw InvalidArgument(what, "distorted camera (" + std::string(camera_model_name(c.model)) +
                                    " with non-zero distortion): undistort the images first");
}

}  // namespace

Image complex_orientation(const Image& field) {
  if (field.channels != 3) throw InvalidArgument("orientation", "needs (angle, confidence, valid) channels");
  for (std::size_t i = 0; i < field.data.size(); ++i)
    if (!std::isfinite(field.data[i]))
      throw InvalidData("orientation field: non-finite value at pixel (" + std::to_string(i / 3 % field.width) +
                        ", " + std::to_string(i / 3 / field.width) + ")");
  // orient/'s O = c exp(2 i theta) (0 where not valid), plus the valid channel.
  const Image o = orientation_complex(field);
  Image out(field.width, field.height, 3);
  for (std::size_t i = 0; i < std::size_t(field.width) * field.height; ++i) {
    out.data[i * 3 + 0] = std::clamp(o.data[i * 2], -1.f, 1.f);
    out.data[i * 3 + 1] = std::clamp(o.data[i * 2 + 1], -1.f, 1.f);
    out.data[i * 3 + 2] = field.data[i * 3 + 2] > 0.5f ? 1.f : 0.f;
  }
  return out;
}

CostVolume orientation_cost_volume(const OrientationView& reference, const Image& reference_mask,
                                   const std::vector<OrientationView>& neighbours, const std::vector<double>& depths,
                                   const OrientationCostOptions& options) {
  const int w = reference.field.width, h = reference.field.height;
  require_same_size(reference.field, reference_mask, "reference mask", 1);
  if (reference.field.channels != 3) throw InvalidArgument("reference", "needs a complex orientation field");
  if (neighbours.empty()) throw InvalidArgument("neighbours", "the data term needs at least one neighbour view");
  require_pinhole(reference.camera, "reference camera");
  std::vector<PlaneMap> maps;
  for (const auto& n : neighbours) {
    require_pinhole(n.camera, "neighbour camera");
    if (n.field.channels != 3) throw InvalidArgument("neighbour", "needs a complex orientation field");
    maps.push_back(plane_map(reference.camera, n.camera));
  }
  CostVolume volume;
  volume.width = w, volume.height = h;
  volume.active.assign(std::size_t(w) * h, 0);
  for (std::size_t i = 0; i < volume.active.size(); ++i) volume.active[i] = reference_mask.data[i] > 0.5f;
  volume.cost.assign(depths.size(), std::vector<float>(std::size_t(w) * h, 0.f));
  const float outside = static_cast<float>(options.outside_cost);
  const float inv_views = 1.f / float(neighbours.size());

  parallel_for(0, depths.size() * std::size_t(h), [&](std::size_t task) {
    const std::size_t l = task / h;
    const int y = int(task % h);
    const double z = depths[l];
    float* out = &volume.cost[l][std::size_t(y) * w];
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      if (!volume.active[i]) continue;
      const float* o = &reference.field.data[i * 3];
      // The reference's unit direction in pixel coordinates (+y down) from
      // its complex orientation: theta = arg(O) / 2.
      const double theta = 0.5 * std::atan2(double(o[1]), double(o[0]));
      const Eigen::Vector3d p(x + 0.5, y + 0.5, 1.0);
      const Eigen::Vector3d u(std::cos(theta), -std::sin(theta), 0.0);
      float sum = 0;
      for (std::size_t v = 0; v < neighbours.size(); ++v) {
        const Eigen::Vector3d qh = z * (maps[v].a * p) + maps[v].b;
        if (qh.z() <= 0) { sum += outside; continue; }
        const double qx = qh.x() / qh.z(), qy = qh.y() / qh.z();
        const Image& f = neighbours[v].field;
        if (qx < 0 || qy < 0 || qx >= f.width || qy >= f.height) { sum += outside; continue; }
        float s[3];
        sample_bilinear(f, float(qx - 0.5), float(qy - 0.5), s);
        if (s[2] < 0.5f) { sum += outside; continue; }
        double angle = theta;
        if (options.tilt_correction) {
          const Eigen::Vector3d q2 = z * (maps[v].a * (p + u)) + maps[v].b;
          const double dx = q2.x() / q2.z() - qx, dy = q2.y() / q2.z() - qy;
          angle = std::atan2(-dy, dx);
        }
        // Renormalise the interpolated O_v by the valid fraction (a border
        // sample mixes in zeros from outside the mask).
        const float a = s[0] / s[2], b = s[1] / s[2];
        sum += 1.f - float(std::cos(2 * angle) * a + std::sin(2 * angle) * b);
      }
      out[x] = sum * inv_views;
    }
  });
  return volume;
}

}  // namespace hairfab
