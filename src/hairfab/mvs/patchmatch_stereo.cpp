#include "hairfab/mvs/patchmatch_stereo.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {

void PatchMatchOptions::validate() const {
  validate_fields(*this, "patchmatch");
  if (window % 2 == 0)
    throw InvalidArgument("patchmatch.window", "must be odd, got " + std::to_string(window));
}

namespace {

constexpr float kMaxCost = 2.f;

// A counter-based stream (SplitMix64): cheap to start per pixel and pass,
// unlike mt19937_64, and independent of thread scheduling.
struct PixelRng {
  std::uint64_t state;
  PixelRng(std::uint64_t seed, std::uint64_t item) : state(splitmix64(seed ^ splitmix64(item))) {}
  double uniform() {
    state += 0x9E3779B97F4A7C15ull;
    return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
  }
  double symmetric() { return 2 * uniform() - 1; }  // [-1, 1)
};

// Intrinsics in image index space (pixel (i, j)'s centre at (i, j)):
// COLMAP's principal point minus 0.5.
Eigen::Matrix3d index_intrinsics(const Camera& c) {
  Eigen::Matrix3d k;
  k << c.fx, 0, c.cx - 0.5, 0, c.fy, c.cy - 0.5, 0, 0, 1;
  return k;
}

void check_camera(const Camera& camera, const std::string& name) {
  camera.validate();
  if (camera.is_distorted())
    throw InvalidArgument(name, "distorted camera: undistort first (PatchMatch needs pinhole homographies)");
}

void check_grey(const Image* image, const Camera& camera, const std::string& name) {
  if (image == nullptr || image->empty()) throw InvalidArgument(name, "image is missing");
  if (image->channels != 1)
    throw InvalidArgument(name, "needs a 1-channel grey image, got " + std::to_string(image->channels));
  if (image->width < 2 || image->height < 2)
    throw InvalidArgument(name, "image must be at least 2x2, got " + std::to_string(image->width) + "x" +
                                    std::to_string(image->height));
  if (image->width != camera.width || image->height != camera.height)
    throw InvalidArgument(name, "image is " + std::to_string(image->width) + "x" + std::to_string(image->height) +
                                    " but its camera " + std::to_string(camera.width) + "x" +
                                    std::to_string(camera.height));
  for (float v : image->data)
    if (!std::isfinite(v)) throw InvalidArgument(name, "image has a non-finite value");
}

struct Source {
  const Image* grey;
  Eigen::Matrix3d k;     // index-space intrinsics
  Eigen::Matrix3d r;     // reference -> source rotation
  Eigen::Vector3d t;     // reference -> source translation
  Eigen::Matrix3d kr;    // K_s R
  Eigen::Vector3d kt;    // K_s t
};

class Matcher {
 public:
  Matcher(const Camera& ref_camera, const Image& ref, const std::vector<Camera>& cams,
          const std::vector<const Image*>& greys, const PatchMatchOptions& o)
      : ref_(ref), radius_(o.window / 2), k_best_(std::min<int>(o.source_views_used, cams.size())) {
    k_inv_ = index_intrinsics(ref_camera).inverse();
    for (std::size_t i = 0; i < cams.size(); ++i) {
      Source s;
      s.grey = greys[i];
      s.k = index_intrinsics(cams[i]);
      // x_s = R_s R_r^T (x_r - t_r) + t_s.
      s.r = cams[i].rotation * ref_camera.rotation.transpose();
      s.t = cams[i].translation - s.r * ref_camera.translation;
      s.kr = s.k * s.r;
      s.kt = s.k * s.t;
      sources_.push_back(s);
    }
  }

  Eigen::Vector3d ray(int x, int y) const { return k_inv_ * Eigen::Vector3d(x, y, 1); }

  // Aggregated cost of the plane through pixel (x, y) at depth z with
  // normal n; mean and standard deviation of the reference window given.
  float cost(int x, int y, double z, const Eigen::Vector3d& n, float mean, float sd) const {
    const double d = -z * n.dot(ray(x, y));
    if (!(d > 0)) return kMaxCost;
    float costs[64];
    const int count = static_cast<int>(sources_.size());
    for (int s = 0; s < count; ++s) costs[s] = view_cost(sources_[s], x, y, n, d, mean, sd);
    std::partial_sort(costs, costs + k_best_, costs + count);
    float sum = 0;
    for (int i = 0; i < k_best_; ++i) sum += costs[i];
    return sum / k_best_;
  }

 private:
  float view_cost(const Source& s, int x, int y, const Eigen::Vector3d& n, double d, float mean,
                  float sd) const {
    // H = K_s (R - t n^T / d) K_r^-1, applied incrementally along the rows.
    const Eigen::Matrix3f h = ((s.kr - s.kt * n.transpose() / d) * k_inv_).cast<float>();
    const Image& src = *s.grey;
    const int w = ref_.width, hh = ref_.height, sw = src.width;
    const float max_x = static_cast<float>(src.width - 1), max_y = static_cast<float>(src.height - 1);
    const int max_u0 = src.width - 2, max_v0 = src.height - 2;  // sizes >= 2 (checked)
    float sum_s = 0, sum_ss = 0, sum_rs = 0;
    for (int dy = -radius_; dy <= radius_; ++dy) {
      const int qy = std::clamp(y + dy, 0, hh - 1);
      const float* ref_row = &ref_.data[static_cast<std::size_t>(qy) * w];
      for (int dx = -radius_; dx <= radius_; ++dx) {
        const int qx = std::clamp(x + dx, 0, w - 1);
        const float fx = static_cast<float>(qx), fy = static_cast<float>(qy);
        const float hz = h(2, 0) * fx + h(2, 1) * fy + h(2, 2);
        if (!(hz > 0)) return kMaxCost;
        const float inv = 1.f / hz;
        const float u = (h(0, 0) * fx + h(0, 1) * fy + h(0, 2)) * inv;
        const float v = (h(1, 0) * fx + h(1, 1) * fy + h(1, 2)) * inv;
        if (!(u >= 0 && v >= 0 && u <= max_x && v <= max_y)) return kMaxCost;
        const int u0 = std::min(static_cast<int>(u), max_u0);
        const int v0 = std::min(static_cast<int>(v), max_v0);
        const float fu = u - u0, fv = v - v0;
        const float* row = &src.data[static_cast<std::size_t>(v0) * sw + u0];
        const float val = (1 - fv) * ((1 - fu) * row[0] + fu * row[1]) + fv * ((1 - fu) * row[sw] + fu * row[sw + 1]);
        const float r = ref_row[qx];
        sum_s += val;
        sum_ss += val * val;
        sum_rs += r * val;
      }
    }
    const float count = static_cast<float>((2 * radius_ + 1) * (2 * radius_ + 1));
    const float ms = sum_s / count;
    const float var_s = sum_ss / count - ms * ms;
    if (!(var_s > 1e-8f)) return kMaxCost;
    const float ncc = (sum_rs / count - mean * ms) / (sd * std::sqrt(var_s));
    return std::clamp(1.f - ncc, 0.f, 2.f);
  }

  const Image& ref_;
  int radius_;
  int k_best_;
  Eigen::Matrix3d k_inv_;
  std::vector<Source> sources_;
};

}  // namespace

DepthNormalMap patchmatch_stereo(const Camera& ref_camera, const Image& ref_grey, const Image& ref_mask,
                                 const std::vector<Camera>& source_cameras,
                                 const std::vector<const Image*>& source_greys, double near, double far,
                                 const PatchMatchOptions& options) {
  options.validate();
  check_camera(ref_camera, "reference camera");
  check_grey(&ref_grey, ref_camera, "reference image");
  const int w = ref_grey.width, h = ref_grey.height;
  if (!ref_mask.empty() && (ref_mask.width != w || ref_mask.height != h || ref_mask.channels != 1))
    throw InvalidArgument("reference mask", "needs 1 channel and the reference image's size " + std::to_string(w) +
                                                "x" + std::to_string(h));
  if (source_cameras.empty()) throw InvalidArgument("patchmatch", "needs at least one source view");
  if (source_cameras.size() > 64)
    throw InvalidArgument("patchmatch", "at most 64 source views, got " + std::to_string(source_cameras.size()));
  if (source_cameras.size() != source_greys.size())
    throw InvalidArgument("patchmatch", std::to_string(source_cameras.size()) + " source cameras but " +
                                            std::to_string(source_greys.size()) + " source images");
  for (std::size_t i = 0; i < source_cameras.size(); ++i) {
    check_camera(source_cameras[i], "source camera " + std::to_string(i));
    check_grey(source_greys[i], source_cameras[i], "source image " + std::to_string(i));
  }
  if (!(std::isfinite(near) && std::isfinite(far) && near > 0 && far > near))
    throw InvalidArgument("depth range", "needs 0 < NEAR < FAR, got " + std::to_string(near) + "," +
                                             std::to_string(far));

  const Matcher matcher(ref_camera, ref_grey, source_cameras, source_greys, options);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const int radius = options.window / 2;

  // Reference window statistics; pixels outside the mask or on flat
  // windows take no part.
  std::vector<float> mean(n, 0), stdev(n, 0);
  std::vector<std::uint8_t> valid(n, 0);
  parallel_for(0, h, [&](std::size_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (!ref_mask.empty() && !(ref_mask.data[p] > 0.5f)) continue;
      double s = 0, ss = 0;
      int c = 0;
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const double v = ref_grey.at(std::clamp(x + dx, 0, w - 1), std::clamp(y + dy, 0, h - 1));
          s += v;
          ss += v * v;
          ++c;
        }
      const double m = s / c, var = std::max(0.0, ss / c - m * m);
      mean[p] = static_cast<float>(m);
      stdev[p] = static_cast<float>(std::sqrt(var));
      valid[p] = stdev[p] > options.min_texture_std && stdev[p] > 1e-6f;
    }
  }, 1);

  std::vector<float> depth(n, 0), cost(n, kMaxCost);
  std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
  const double inv_near = 1 / near, inv_far = 1 / far;

  // A random unit normal facing the camera along `ray` (not grazing).
  auto random_normal = [](PixelRng& rng, const Eigen::Vector3d& ray_dir) {
    Eigen::Vector3d nn;
    for (int tries = 0; tries < 16; ++tries) {
      nn = Eigen::Vector3d(rng.symmetric(), rng.symmetric(), rng.symmetric());
      const double len = nn.norm();
      if (len < 1e-3 || len > 1) continue;
      nn /= len;
      if (nn.dot(ray_dir) > 0) nn = -nn;
      if (-nn.dot(ray_dir) > 0.2) return nn;
    }
    return Eigen::Vector3d(-ray_dir);
  };
  auto random_depth = [&](PixelRng& rng) { return 1 / (inv_far + (inv_near - inv_far) * rng.uniform()); };

  // Random initialisation.
  parallel_for(0, h, [&](std::size_t yy) {
    const int y = static_cast<int>(yy);
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (!valid[p]) continue;
      PixelRng rng(options.seed, p);
      const Eigen::Vector3d r = matcher.ray(x, y).normalized();
      depth[p] = static_cast<float>(random_depth(rng));
      normal[p] = random_normal(rng, r);
      cost[p] = matcher.cost(x, y, depth[p], normal[p], mean[p], stdev[p]);
    }
  }, 1);

  // Propagation from the other colour: 4 neighbours and 4 at distance 5
  // (Galliani 2015's fast pattern; odd offsets flip the colour).
  static constexpr int kOffsets[8][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-5, 0}, {5, 0}, {0, -5}, {0, 5}};
  for (int it = 0; it < options.iterations; ++it)
    for (int colour = 0; colour < 2; ++colour) {
      const std::uint64_t pass = 1 + static_cast<std::uint64_t>(it) * 2 + colour;
      parallel_for(0, h, [&](std::size_t yy) {
        const int y = static_cast<int>(yy);
        for (int x = (y + colour) % 2; x < w; x += 2) {
          const std::size_t p = static_cast<std::size_t>(y) * w + x;
          if (!valid[p]) continue;
          const Eigen::Vector3d r = matcher.ray(x, y);
          const Eigen::Vector3d r_unit = r.normalized();
          double best_z = depth[p];
          Eigen::Vector3d best_n = normal[p];
          float best = cost[p];
          auto consider = [&](double z, const Eigen::Vector3d& nn) {
            if (!(z >= near && z <= far)) return;
            const float c = matcher.cost(x, y, z, nn, mean[p], stdev[p]);
            if (c < best) {
              best = c;
              best_z = z;
              best_n = nn;
            }
          };
          for (const auto& o : kOffsets) {
            const int qx = x + o[0], qy = y + o[1];
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const std::size_t q = static_cast<std::size_t>(qy) * w + qx;
            if (!valid[q]) continue;
            // The neighbour's plane n^T X + d = 0 met by this pixel's ray.
            const Eigen::Vector3d& nq = normal[q];
            const double dq = -depth[q] * nq.dot(matcher.ray(qx, qy));
            const double denom = nq.dot(r);
            if (!(denom < 0)) continue;
            const double z = -dq / denom;
            // Converged regions share one plane: do not re-score it.
            if (nq == best_n && std::abs(z - best_z) <= 1e-6 * best_z) continue;
            consider(z, nq);
          }
          // Random refinement: ranges halve per step and per iteration.
          PixelRng rng(options.seed, pass * n + p);
          consider(random_depth(rng), random_normal(rng, r_unit));
          double scale = std::ldexp(1.0, -it);
          for (int step = 0; step < options.refine_steps; ++step, scale *= 0.5) {
            const double inv = 1 / best_z + 0.5 * scale * (inv_near - inv_far) * rng.symmetric();
            Eigen::Vector3d nn =
                best_n + scale * Eigen::Vector3d(rng.symmetric(), rng.symmetric(), rng.symmetric());
            if (inv > 0) consider(1 / inv, best_n);
            const double len = nn.norm();
            if (len < 1e-6) continue;
            nn /= len;
            if (nn.dot(r_unit) > -0.05) continue;  // facing away or grazing
            consider(best_z, nn);
            if (inv > 0) consider(1 / inv, nn);
          }
          depth[p] = static_cast<float>(best_z);
          normal[p] = best_n;
          cost[p] = best;
        }
      }, 1);
    }

  DepthNormalMap out;
  out.depth = Image(w, h, 1, 0.f);
  out.normal = Image(w, h, 3, 0.f);
  out.cost = Image(w, h, 1, kMaxCost);
  for (std::size_t p = 0; p < n; ++p) {
    if (!valid[p]) continue;
    out.depth.data[p] = depth[p];
    for (int c = 0; c < 3; ++c) out.normal.data[p * 3 + c] = static_cast<float>(normal[p][c]);
    out.cost.data[p] = cost[p];
  }
  return out;
}

}  // namespace hairfab
