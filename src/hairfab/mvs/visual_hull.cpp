#include "hairfab/mvs/visual_hull.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

// Summed-area table of a {0, 1} mask: any-hair tests over windows in O(1).
struct MaskSums {
  int w = 0, h = 0;
  std::vector<double> sums;  // (w + 1) x (h + 1)
  explicit MaskSums(const Image& mask) : w(mask.width), h(mask.height), sums(std::size_t(w + 1) * (h + 1), 0) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        sums[std::size_t(y + 1) * (w + 1) + x + 1] = (mask.at(x, y) > 0.5f) + sums[std::size_t(y) * (w + 1) + x + 1] +
                                                  sums[std::size_t(y + 1) * (w + 1) + x] - sums[std::size_t(y) * (w + 1) + x];
  }
  // Hair pixels in [x0, x1] x [y0, y1], clamped.
  double count(int x0, int y0, int x1, int y1) const {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, w - 1), y1 = std::min(y1, h - 1);
    if (x0 > x1 || y0 > y1) return 0;
    auto s = [&](int x, int y) { return sums[std::size_t(y) * (w + 1) + x]; };
    return s(x1 + 1, y1 + 1) - s(x0, y1 + 1) - s(x1 + 1, y0) + s(x0, y0);
  }
};

// Least-squares point nearest to every optical axis.
Eigen::Vector3d axes_meeting_point(const Scene& scene) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& view : scene.views) {
    const Eigen::Vector3d c = view.camera.center();
    const Eigen::Vector3d d = view.camera.rotation.row(2).transpose().normalized();
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += p;
    b += p * c;
  }
  return a.ldlt().solve(b);
}

}  // namespace

Eigen::Vector3d VisualHull::centre() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& c : centres) sum += c;
  return centres.empty() ? (0.5 * (lo + hi)).eval() : (sum / double(centres.size())).eval();
}

VisualHull carve_visual_hull(const Scene& scene, const std::vector<Image>& masks, const VisualHullOptions& options) {
  validate_fields(options, "hull");
  if (masks.size() != scene.views.size())
    throw InvalidArgument("masks", "the visual hull needs one mask per view: " + std::to_string(masks.size()) +
                                       " masks for " + std::to_string(scene.views.size()) + " views");
  for (std::size_t i = 0; i < masks.size(); ++i)
    if (masks[i].width != scene.views[i].camera.width || masks[i].height != scene.views[i].camera.height ||
        masks[i].channels != 1)
      throw InvalidArgument("masks", "mask of view " + scene.views[i].image_name + " is " +
                                         std::to_string(masks[i].width) + "x" + std::to_string(masks[i].height) +
                                         ", its camera " + std::to_string(scene.views[i].camera.width) + "x" +
                                         std::to_string(scene.views[i].camera.height));
  const Eigen::Vector3d centre = axes_meeting_point(scene);
  // Half the cube: the largest extent a view can see at the meeting point
  // (its half field of view at that distance), over the views.
  double half = 0;
  for (const auto& view : scene.views) {
    const auto& cam = view.camera;
    const double distance = (cam.center() - centre).norm();
    half = std::max(half, distance * 0.5 * std::max(cam.width / cam.fx, cam.height / cam.fy));
  }
  VisualHull hull;
  hull.lo = centre - Eigen::Vector3d::Constant(half);
  hull.hi = centre + Eigen::Vector3d::Constant(half);
  const int n = options.resolution;
  hull.voxel = 2 * half / n;
  std::vector<MaskSums> sums;
  sums.reserve(masks.size());
  for (const auto& m : masks) sums.emplace_back(m);

  std::vector<std::uint8_t> keep(std::size_t(n) * n * n, 0);
  parallel_for(0, std::size_t(n) * n, [&](std::size_t row) {
    const int z = int(row / n), y = int(row % n);
    for (int x = 0; x < n; ++x) {
      const Eigen::Vector3d p = hull.lo + hull.voxel * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5);
      int seen = 0, outside = 0;
      for (std::size_t v = 0; v < scene.views.size(); ++v) {
        const auto& cam = scene.views[v].camera;
        const Eigen::Vector3d pc = cam.world_to_camera(p);
        if (pc.z() <= 0) continue;
        // Out of frame counts as outside: every camera of a capture frames
        // the subject, and otherwise the cube's corners, in frame only for
        // the views that look at them through the subject, survive (a hull
        // reaching far behind the head, which stretched the depth ranges).
        ++seen;
        const auto q = cam.project(p);
        if (!q || q->x() < 0 || q->y() < 0 || q->x() >= cam.width || q->y() >= cam.height) {
          ++outside;
          continue;
        }
        const int r = int(std::ceil(0.87 * hull.voxel * cam.fx / pc.z()));
        const int qx = int(q->x()), qy = int(q->y());
        if (sums[v].count(qx - r, qy - r, qx + r, qy + r) == 0) ++outside;
      }
      keep[(std::size_t(z) * n + y) * n + x] = seen > 0 && outside <= options.max_outside_fraction * seen;
    }
  });
  hull.resolution = n;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (keep[(std::size_t(z) * n + y) * n + x])
          hull.centres.push_back(hull.lo + hull.voxel * Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5));
  hull.occupied = std::move(keep);
  if (hull.centres.empty())
    throw InvalidData("the masks' visual hull is empty: the masks select no common hair (empty masks, or "
                      "cameras that do not look at one subject)");
  return hull;
}

bool VisualHull::occupied_at(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d g = (p - lo) / voxel;
  if (!(g.minCoeff() >= 0 && g.maxCoeff() < resolution)) return false;
  const int x = int(g.x()), y = int(g.y()), z = int(g.z());
  return occupied[(std::size_t(z) * resolution + y) * resolution + x] != 0;
}

std::pair<double, double> hull_ray_interval(const VisualHull& hull, const Camera& camera, const Eigen::Vector2d& pixel,
                                            double near, double far) {
  const Eigen::Vector3d a = camera.unproject(pixel, 1.0), c = camera.center();
  const Eigen::Vector3d per_z = a - c;  // world step per unit of camera z
  const double step = 0.5 * hull.voxel / per_z.norm();
  double first = 0, last = 0;
  for (double z = near; z <= far; z += step)
    if (hull.occupied_at(c + z * per_z)) {
      if (first == 0) first = z;
      last = z;
    }
  return {first, last};
}

std::pair<double, double> hull_depth_range(const VisualHull& hull, const Camera& camera, const Image& mask,
                                           const VisualHullOptions& options) {
  std::vector<double> depths;
  const MaskSums sums(mask);
  for (const auto& p : hull.centres) {
    const Eigen::Vector3d pc = camera.world_to_camera(p);
    if (pc.z() <= 0) continue;
    const auto q = camera.project(p);
    if (!q) continue;
    const int r = int(std::ceil(0.5 * hull.voxel * camera.fx / pc.z()));
    if (sums.count(int(q->x()) - r, int(q->y()) - r, int(q->x()) + r, int(q->y()) + r) == 0) continue;
    depths.push_back(pc.z());
  }
  if (depths.empty()) return {0, 0};
  // Robust ends: a few stray voxels that survived the carving (seen inside
  // the masks by chance) must not stretch the sweep.
  std::sort(depths.begin(), depths.end());
  const auto at = [&](double q) { return depths[std::min(depths.size() - 1, std::size_t(q * double(depths.size())))]; };
  const double near = at(options.range_quantile) - hull.voxel, far = at(1 - options.range_quantile) + hull.voxel;
  const double pad = options.padding * (far - near);
  return {std::max(near - pad, 1e-6 * far), far + pad};
}

}  // namespace hairfab
