// The shock filter on a mesh: sharpening a blurred step on a plane mesh
// without new values, agreement with the image shock filter, inactive
// vertices, channels copied together, bad input.
#include "hairfab/stylize/mesh_shock.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/orient/structure_tensor.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kPi = 3.14159265358979f;

// A w x h grid on the plane z = 0, vertex (i, j) at pixel centre (i, j)
// (index space, x right, y down), optionally jittered.
TriMesh plane_grid(int w, int h, float jitter = 0.f, unsigned seed = 7) {
  return testing::make_grid_mesh(w - 1, h - 1, 1.f, jitter, seed, testing::GridDiagonals::kAnti);
}

struct PlaneCase {
  Image image;
  TriMesh mesh;
  MeshTopology topology;
  std::vector<VertexTensor> tensors;
  std::vector<float> pixel_size, values;
  Image tensor;
  PlaneCase(const Image& im, float jitter = 0.f)
      : image(im), mesh(plane_grid(im.width, im.height, jitter)), topology(mesh), tensor(structure_tensor(im)) {
    for (const Vec3f& p : mesh.positions) {
      const LocalOrientation o = orientation_at(tensor, p.x(), p.y());
      VertexTensor t;
      t.gradient = Vec3f(o.gradient.x(), o.gradient.y(), 0.f);
      t.tangent = Vec3f(o.tangent.x(), o.tangent.y(), 0.f);
      t.gradient_magnitude = o.lambda1, t.tangent_magnitude = o.lambda2;
      tensors.push_back(t);
      pixel_size.push_back(1.f);
      float v;
      sample_bilinear(image, p.x(), p.y(), &v);
      values.push_back(v);
    }
  }
  MeshFilterField field(const std::vector<char>* active = nullptr) const {
    return {mesh, topology, tensors, pixel_size, active, 1.0};
  }
};

Image soft_edge(int w, int h) {
  Image edge(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) edge.at(x, y) = 1.f / (1.f + std::exp(-(x - w / 2.f) / 3.f));
  return edge;
}

TEST(MeshShock, SharpensABlurredStepWithoutNewValues) {
  const PlaneCase c(soft_edge(64, 32));
  const std::vector<float> out = mesh_shock_filter(c.field(), c.values, 1, 0);
  auto transition = [&](const std::vector<float>& v) {
    int n = 0;
    for (int x = 0; x < 64; ++x) n += v[16 * 64 + x] > 0.1f && v[16 * 64 + x] < 0.9f;
    return n;
  };
  std::printf("transition vertices in a row: %d -> %d\n", transition(c.values), transition(out));
  EXPECT_LT(transition(out), 0.6 * transition(c.values));  // as the image filter: 13 -> 7
  const auto [lo, hi] = std::minmax_element(out.begin(), out.end());
  const auto [in_lo, in_hi] = std::minmax_element(c.values.begin(), c.values.end());
  EXPECT_GE(*lo, *in_lo);
  EXPECT_LE(*hi, *in_hi);
  EXPECT_EQ(mesh_shock_filter(c.field(), c.values, 1, 0, {.radius = 0}), c.values);
}

// Fraction of interior vertices where mesh and image shock agree to 0.02,
// and the mean difference.
std::pair<double, double> agreement(const Image& image, float jitter, int margin) {
  const PlaneCase c(image, jitter);
  const Image reference = shock_filter(image, 0, c.tensor);
  const std::vector<float> out = mesh_shock_filter(c.field(), c.values, 1, 0);
  int agree = 0, count = 0;
  double mean = 0;
  for (int j = margin; j < image.height - margin; ++j)
    for (int i = margin; i < image.width - margin; ++i, ++count) {
      const std::size_t v = std::size_t(j * image.width + i);
      float expected;
      sample_bilinear(reference, c.mesh.positions[v].x(), c.mesh.positions[v].y(), &expected);
      const double d = std::abs(double(out[v]) - expected);
      agree += d < 0.02;
      mean += d;
    }
  return {double(agree) / count, mean / count};
}

Image curved_stripes(int n) {
  Image image(n, n, 1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      image.at(x, y) = 0.5f + 0.3f * std::sin(2 * kPi * (y + 3.f * std::sin(2 * kPi * x / 48.f)) / 16.f);
  return image;
}

TEST(MeshShock, AgreesWithTheImageShockFilter) {
  const auto [edge_agree, edge_mean] = agreement(soft_edge(64, 32), 0.f, 10);
  const auto [stripe_agree, stripe_mean] = agreement(curved_stripes(96), 0.f, 12);
  const auto [jitter_agree, jitter_mean] = agreement(curved_stripes(96), 0.3f, 12);
  std::printf("agreement (|d| < 0.02): edge %.3f (mean %.2e), stripes %.3f (mean %.2e), jittered %.3f (mean %.2e)\n",
              edge_agree, edge_mean, stripe_agree, stripe_mean, jitter_agree, jitter_mean);
  EXPECT_GT(edge_agree, 0.97);
  EXPECT_GT(stripe_agree, 0.9);
  EXPECT_LT(stripe_mean, 0.01);
  // Measured: edge 1.000, stripes 0.983 (mean 9.8e-3: the few misses are
  // sign flips at LoG zero crossings, where max and min differ by ~0.5),
  // jittered 0.868 (mean 2.4e-2: the image reference is itself bilinearly
  // interpolated across its shocks at the jittered positions).
  EXPECT_GT(jitter_agree, 0.8);
  EXPECT_LT(jitter_mean, 0.04);
}

TEST(MeshShock, CopiesTheChosenSampleAndRespectsInactive) {
  const PlaneCase c(curved_stripes(48));
  const std::size_t nv = c.mesh.num_vertices();
  // Channel 1 = 1 - channel 0: a per-channel max would break the relation.
  std::vector<float> two(2 * nv);
  for (std::size_t v = 0; v < nv; ++v) two[2 * v] = c.values[v], two[2 * v + 1] = 1.f - c.values[v];
  const std::vector<float> out = mesh_shock_filter(c.field(), two, 2, 0);
  int changed = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    EXPECT_NEAR(out[2 * v + 1], 1.f - out[2 * v], 1e-5f);
    changed += out[2 * v] != two[2 * v];
  }
  EXPECT_GT(changed, int(nv / 4));
  // Inactive vertices (the right half: garbage) are untouched and never chosen.
  std::vector<char> active(nv, 1);
  std::vector<float> a = c.values, b = c.values;
  for (std::size_t v = 0; v < nv; ++v)
    if (c.mesh.positions[v].x() > 30.f) active[v] = 0, a[v] = 100.f, b[v] = -50.f;
  const std::vector<float> out_a = mesh_shock_filter(c.field(&active), a, 1, 0);
  const std::vector<float> out_b = mesh_shock_filter(c.field(&active), b, 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    if (!active[v]) {
      EXPECT_EQ(out_a[v], a[v]);
    } else {
      EXPECT_EQ(out_a[v], out_b[v]) << v;
      EXPECT_LE(out_a[v], 0.8f + 1e-5f);
      EXPECT_GE(out_a[v], 0.2f - 1e-5f);
    }
  }
}

TEST(MeshShock, BadInputThrows) {
  const PlaneCase c(soft_edge(16, 8));
  const std::size_t nv = c.mesh.num_vertices();
  EXPECT_THROW(mesh_shock_filter(c.field(), c.values, 1, 1), InvalidArgument);
  EXPECT_THROW(mesh_shock_filter(c.field(), c.values, 0, 0), InvalidArgument);
  EXPECT_THROW(mesh_shock_filter(c.field(), std::vector<float>(nv - 1), 1, 0), InvalidArgument);
  EXPECT_THROW(mesh_shock_filter(c.field(), c.values, 1, 0, {.sigma_g = 0.1}), InvalidArgument);
  EXPECT_THROW(mesh_shock_filter(c.field(), c.values, 1, 0, {.radius = -1}), InvalidArgument);
  const std::vector<float> short_pixels(nv - 1, 1.f);
  const MeshFilterField bad{c.mesh, c.topology, c.tensors, short_pixels, nullptr, 1.0};
  EXPECT_THROW(mesh_shock_filter(bad, c.values, 1, 0), InvalidArgument);
  std::vector<float> inf = c.values;
  inf[0] = INFINITY;
  EXPECT_THROW(mesh_shock_filter(c.field(), inf, 1, 0), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
