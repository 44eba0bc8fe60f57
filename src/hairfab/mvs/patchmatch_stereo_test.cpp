#include "hairfab/mvs/patchmatch_stereo.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

// An infinite textured plane: point p0, unit normal `normal`, random-noise
// texture on square cells of side `cell` (bilinear between cell values).
// Cells of about 3 pixels: finer ones alias (bilinear resampling of
// 1.5-pixel noise biases the normals towards fronto-parallel by ~3 deg).
struct TexturedPlane {
  Eigen::Vector3d p0, normal, u, v;
  double cell;
  int grid = 256;
  std::vector<float> texels;

  TexturedPlane(const Eigen::Vector3d& point, const Eigen::Vector3d& n, double cell_size, std::uint64_t seed)
      : p0(point), normal(n.normalized()), cell(cell_size) {
    u = normal.unitOrthogonal();
    v = normal.cross(u);
    Rng rng(seed);
    for (int i = 0; i < grid * grid; ++i) texels.push_back(static_cast<float>(rng.uniform()));
  }
  float texel(int i, int j) const {
    i = ((i % grid) + grid) % grid;
    j = ((j % grid) + grid) % grid;
    return texels[j * grid + i];
  }
  float texture(const Eigen::Vector3d& x) const {
    const double a = u.dot(x - p0) / cell, b = v.dot(x - p0) / cell;
    const int i = static_cast<int>(std::floor(a)), j = static_cast<int>(std::floor(b));
    const float fa = static_cast<float>(a - i), fb = static_cast<float>(b - j);
    return (1 - fb) * ((1 - fa) * texel(i, j) + fa * texel(i + 1, j)) +
           fb * ((1 - fa) * texel(i, j + 1) + fa * texel(i + 1, j + 1));
  }
  // Ray-plane intersection from the camera centre through a COLMAP pixel.
  Eigen::Vector3d hit(const Camera& c, const Eigen::Vector2d& pixel) const {
    const Eigen::Vector3d o = c.center(), d = c.ray_direction(pixel);
    return o + d * (normal.dot(p0 - o) / normal.dot(d));
  }
  // The tiny renderer: 3x3 supersampled per pixel.
  Image render(const Camera& c) const {
    Image img(c.width, c.height, 1);
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        float s = 0;
        for (int sy = 0; sy < 3; ++sy)
          for (int sx = 0; sx < 3; ++sx)
            s += texture(hit(c, Eigen::Vector2d(x + (sx + 0.5) / 3, y + (sy + 0.5) / 3)));
        img.at(x, y) = s / 9;
      }
    return img;
  }
};

struct Rig {
  Camera ref;
  std::vector<Camera> sources;
  Image ref_grey;
  std::vector<Image> greys;
  std::vector<const Image*> pointers() const {
    std::vector<const Image*> p;
    for (const Image& g : greys) p.push_back(&g);
    return p;
  }
};

Rig make_rig(const TexturedPlane& plane, int w, int h) {
  Rig rig;
  const Eigen::Vector3d target(0, 0, 4), up(0, 1, 0);
  rig.ref = Camera::look_at(Eigen::Vector3d::Zero(), target, up, 40, w, h);
  // Baselines of 1 at distance 4 (14 degrees, a multi-camera rig's spacing):
  // with 7x7 windows, normals need the parallax (at 0.5 their error doubles).
  const double b = 1.0;
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(b, 0, 0), Eigen::Vector3d(-b, 0.1 * b, 0),
                                     Eigen::Vector3d(0.1 * b, b, 0)})
    rig.sources.push_back(Camera::look_at(eye, target, up, 40, w, h));
  rig.ref_grey = plane.render(rig.ref);
  for (const Camera& c : rig.sources) rig.greys.push_back(plane.render(c));
  return rig;
}

// Whether every source sees the 7x7 window around the point's projection.
bool seen_by_all(const Rig& rig, const Eigen::Vector3d& x) {
  for (const Camera& c : rig.sources) {
    const auto px = c.project(x);
    if (!px || px->x() < 6 || px->y() < 6 || px->x() > c.width - 6 || px->y() > c.height - 6) return false;
  }
  return true;
}

struct Errors {
  double median_relative_depth = 1;
  double fraction_normal_within_5deg = 0;
  double coverage = 0;
  double median_normal_deg = 180;
};

Errors errors(const TexturedPlane& plane, const Rig& rig, const DepthNormalMap& m) {
  std::vector<double> rel, angles;
  int good_normals = 0, total = 0;
  const Eigen::Vector3d n_true = rig.ref.rotation * plane.normal;
  for (int y = 0; y < m.depth.height; ++y)
    for (int x = 0; x < m.depth.width; ++x) {
      // Only where every source sees the window (elsewhere a view's cost is 2).
      const Eigen::Vector3d x_true = plane.hit(rig.ref, Eigen::Vector2d(x + 0.5, y + 0.5));
      if (!seen_by_all(rig, x_true)) continue;
      ++total;
      const float z = m.depth.at(x, y);
      if (!(z > 0)) continue;
      const double z_true = rig.ref.world_to_camera(x_true).z();
      rel.push_back(std::abs(z - z_true) / z_true);
      const Eigen::Vector3d n(m.normal.at(x, y, 0), m.normal.at(x, y, 1), m.normal.at(x, y, 2));
      EXPECT_NEAR(n.norm(), 1, 1e-4);
      angles.push_back(std::acos(std::clamp(n.dot(n_true), -1.0, 1.0)) * 180 / M_PI);
      if (angles.back() < 5) ++good_normals;
    }
  Errors e;
  if (rel.empty()) return e;
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  e.median_relative_depth = rel[rel.size() / 2];
  e.fraction_normal_within_5deg = double(good_normals) / total;
  e.coverage = double(rel.size()) / total;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  e.median_normal_deg = angles[angles.size() / 2];
  return e;
}

TEST(PatchMatchStereo, RecoversASlantedTexturedPlane) {
  // 30 degrees about the vertical axis, facing the reference camera.
  const double a = 30 * M_PI / 180;
  const TexturedPlane plane(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(std::sin(a), 0, -std::cos(a)), 0.1, 11);
  const Rig rig = make_rig(plane, 96, 72);
  const DepthNormalMap m = patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, rig.pointers(), 2, 8);
  const Errors e = errors(plane, rig, m);
  std::printf("median depth error %.4f %%, normal %.2f deg, normals < 5 deg %.1f %%\n", 100 * e.median_relative_depth,
              e.median_normal_deg, 100 * e.fraction_normal_within_5deg);
  EXPECT_GT(e.coverage, 0.99);
  EXPECT_LT(e.median_relative_depth, 0.005);
  EXPECT_GT(e.fraction_normal_within_5deg, 0.9);
  for (float c : m.cost.data) EXPECT_TRUE(c >= 0 && c <= 2);
}

TEST(PatchMatchStereo, RecoversAFrontoParallelPlaneInsideTheMask) {
  const TexturedPlane plane(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0, 0, -1), 0.1, 12);
  const Rig rig = make_rig(plane, 96, 72);
  Image mask(96, 72, 1, 0.f);
  for (int y = 0; y < 72; ++y)
    for (int x = 20; x < 96; ++x) mask.at(x, y) = 1;
  const DepthNormalMap m = patchmatch_stereo(rig.ref, rig.ref_grey, mask, rig.sources, rig.pointers(), 2, 8,
                                             {.iterations = 4});
  int inside = 0, inside_good = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) {
      if (x < 20) {
        EXPECT_EQ(m.depth.at(x, y), 0.f);
        EXPECT_EQ(m.cost.at(x, y), 2.f);
        continue;
      }
      const Eigen::Vector3d x_true = plane.hit(rig.ref, Eigen::Vector2d(x + 0.5, y + 0.5));
      if (!seen_by_all(rig, x_true)) continue;
      ++inside;
      const double z_true = rig.ref.world_to_camera(x_true).z();
      const Eigen::Vector3d n(m.normal.at(x, y, 0), m.normal.at(x, y, 1), m.normal.at(x, y, 2));
      if (std::abs(m.depth.at(x, y) - z_true) < 0.005 * z_true && n.z() < -std::cos(5 * M_PI / 180)) ++inside_good;
    }
  EXPECT_GT(inside, 0.5 * 76 * 72);
  EXPECT_GT(inside_good, 0.9 * inside);
}

TEST(PatchMatchStereo, SameSeedSameBytes) {
  const TexturedPlane plane(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0.2, 0.1, -1), 0.1, 13);
  const Rig rig = make_rig(plane, 48, 36);
  const PatchMatchOptions o{.iterations = 2, .seed = 5};
  const DepthNormalMap a = patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, rig.pointers(), 2, 8, o);
  const DepthNormalMap b = patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, rig.pointers(), 2, 8, o);
  EXPECT_EQ(a.depth.data, b.depth.data);
  EXPECT_EQ(a.normal.data, b.normal.data);
  EXPECT_EQ(a.cost.data, b.cost.data);
  const DepthNormalMap c = patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, rig.pointers(), 2, 8,
                                             {.iterations = 2, .seed = 6});
  EXPECT_NE(a.depth.data, c.depth.data);  // the seed is used
}

TEST(PatchMatchStereo, FlatWindowsGetNoDepth) {
  const TexturedPlane plane(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0, 0, -1), 0.1, 14);
  Rig rig = make_rig(plane, 40, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 15; ++x) rig.ref_grey.at(x, y) = 0.5f;
  const DepthNormalMap m =
      patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, rig.pointers(), 2, 8, {.iterations = 1});
  for (int y = 0; y < 30; ++y) EXPECT_EQ(m.depth.at(5, y), 0.f);
  for (float v : m.depth.data) EXPECT_TRUE(std::isfinite(v));
}

TEST(PatchMatchStereo, RefusesBadInput) {
  const TexturedPlane plane(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0, 0, -1), 0.1, 15);
  const Rig rig = make_rig(plane, 24, 18);
  const auto ptrs = rig.pointers();
  const PatchMatchOptions quick{.iterations = 1};
  EXPECT_NO_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, ptrs, 2, 8, quick));
  Camera distorted = rig.ref;
  distorted.model = CameraModel::kRadial;
  distorted.k1 = 0.1;
  try {
    patchmatch_stereo(distorted, rig.ref_grey, {}, rig.sources, ptrs, 2, 8, quick);
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("distorted camera: undistort first"), std::string::npos);
  }
  std::vector<Camera> cams = rig.sources;
  cams[1] = distorted;
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, cams, ptrs, 2, 8, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, {}, {}, 2, 8, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, {ptrs[0]}, 2, 8, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, {ptrs[0], nullptr, ptrs[2]}, 2, 8, quick),
               InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, Image(24, 18, 3), {}, rig.sources, ptrs, 2, 8, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, Image(20, 18, 1), {}, rig.sources, ptrs, 2, 8, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, Image(10, 10, 1), rig.sources, ptrs, 2, 8, quick),
               InvalidArgument);
  Image nan_grey = rig.ref_grey;
  nan_grey.at(3, 3) = std::nanf("");
  EXPECT_THROW(patchmatch_stereo(rig.ref, nan_grey, {}, rig.sources, ptrs, 2, 8, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, ptrs, 8, 2, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, ptrs, 0, 2, quick), InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, ptrs, 2, 8, {.window = 6}),
               InvalidArgument);
  EXPECT_THROW(patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, ptrs, 2, 8, {.iterations = 0}),
               InvalidArgument);
}

TEST(PatchMatchStereo, DISABLED_Timing) {
  const TexturedPlane plane(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0.3, 0, -1), 0.04, 16);
  for (auto [w, h] : {std::pair{320, 240}, std::pair{648, 432}}) {
    const Rig rig = make_rig(plane, w, h);
    const auto t0 = std::chrono::steady_clock::now();
    const DepthNormalMap m = patchmatch_stereo(rig.ref, rig.ref_grey, {}, rig.sources, rig.pointers(), 2, 8);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Errors e = errors(plane, rig, m);
    std::printf("patchmatch %dx%d, 3 sources, 5 iterations: %.2f s; median depth error %.4f %%, normals < 5 deg %.1f %%\n",
                w, h, s, 100 * e.median_relative_depth, 100 * e.fraction_normal_within_5deg);
  }
}

}  // namespace
}  // namespace hairfab
