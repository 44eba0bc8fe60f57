// The line integral convolution on a mesh: equal to the image LIC on a plane
// mesh with one vertex per pixel, noise reduction along the flow on a curved
// mesh, sample weights, inactive vertices, bad input, and (disabled by
// default) its timing on a large icosphere.
#include "hairfab/stylize/mesh_lic.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/orient/structure_tensor.h"
#include "hairfab/stylize/mesh_shock.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kPi = 3.14159265358979f;

// Curved stripes (the "hair" runs roughly along x, waving), period 16 px.
float stripes(float x, float y) { return 0.5f + 0.3f * std::sin(2 * kPi * (y + 3.f * std::sin(2 * kPi * x / 48.f)) / 16.f); }

Image stripe_image(int w, int h, float noise, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, noise);
  Image image(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) image.at(x, y) = stripes(float(x), float(y)) + (noise > 0 ? n(rng) : 0.f);
  return image;
}

// A w x h grid on the plane z = 0 with vertex (i, j) at pixel centre (i, j)
// in index space (x right, y down), optionally jittered, two triangles per
// cell with alternating diagonals.
TriMesh grid_mesh(int w, int h, float jitter = 0.f, unsigned seed = 7) {
  return testing::make_grid_mesh(w - 1, h - 1, 1.f, jitter, seed, testing::GridDiagonals::kAlternateAntiFirst);
}

// The image tensor at each vertex's (x, y), turned into 3D on the plane.
std::vector<VertexTensor> tensors_from_image(const TriMesh& m, const Image& tensor) {
  std::vector<VertexTensor> out(m.num_vertices());
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    const LocalOrientation o = orientation_at(tensor, m.positions[v].x(), m.positions[v].y());
    out[v].gradient = Vec3f(o.gradient.x(), o.gradient.y(), 0.f);
    out[v].tangent = Vec3f(o.tangent.x(), o.tangent.y(), 0.f);
    out[v].gradient_magnitude = o.lambda1;
    out[v].tangent_magnitude = o.lambda2;
  }
  return out;
}

std::vector<float> sample_at_vertices(const TriMesh& m, const Image& image) {
  std::vector<float> out(m.num_vertices());
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    sample_bilinear(image, m.positions[v].x(), m.positions[v].y(), &out[v]);
  return out;
}

struct Agreement {
  double mean = 0, max = 0, noise_before = 0, noise_after = 0;
};

// Mesh LIC vs image LIC at the vertices at least `margin` px from the border.
Agreement plane_agreement(float jitter) {
  const int n = 96, margin = 24;
  const Image clean = stripe_image(n, n, 0.f), noisy = stripe_image(n, n, 0.1f);
  const Image tensor = structure_tensor(clean);
  const Image reference = line_integral_convolution(noisy, tensor);
  const TriMesh m = grid_mesh(n, n, jitter);
  const MeshTopology topology(m);
  const std::vector<VertexTensor> tensors = tensors_from_image(m, tensor);
  const std::vector<float> pixel_size(m.num_vertices(), 1.f);
  const MeshFilterField field{m, topology, tensors, pixel_size, nullptr, 1.0};
  const std::vector<float> values = sample_at_vertices(m, noisy);
  const std::vector<float> out = mesh_line_integral_convolution(field, values, 1);
  const std::vector<float> expected = sample_at_vertices(m, reference);
  Agreement a;
  int count = 0;
  for (int j = margin; j < n - margin; ++j)
    for (int i = margin; i < n - margin; ++i, ++count) {
      const std::size_t v = std::size_t(j * n + i);
      const double d = std::abs(double(out[v]) - expected[v]);
      a.mean += d, a.max = std::max(a.max, d);
      const double c = stripes(m.positions[v].x(), m.positions[v].y());
      a.noise_before += (values[v] - c) * (values[v] - c);
      a.noise_after += (out[v] - c) * (out[v] - c);
    }
  a.mean /= count;
  a.noise_before = std::sqrt(a.noise_before / count);
  a.noise_after = std::sqrt(a.noise_after / count);
  return a;
}

TEST(MeshLic, PlaneMeshEqualsImageLic) {
  const Agreement a = plane_agreement(0.f);
  std::printf("regular grid: mean |mesh - image| %.2e, max %.2e; noise rms %.3f -> %.3f\n", a.mean, a.max,
              a.noise_before, a.noise_after);
  // Both smooth the noise ~3x (the filters are not trivially equal by doing nothing).
  EXPECT_LT(a.noise_after, 0.4 * a.noise_before);
  // Measured: mean 3.0e-3, max 1.4e-2 (noise 0.1). The two filters differ
  // only in interpolation: bilinear samples and a bilinearly interpolated
  // tensor in the image, barycentric samples and barycentric (sign-aligned)
  // tangents on the triangles; off-grid samples of pixel noise differ by a
  // few hundredths, averaged down by the ~20 effective samples. Bounds at
  // about twice the measurement.
  EXPECT_LT(a.mean, 0.006);
  EXPECT_LT(a.max, 0.03);
}

TEST(MeshLic, JitteredPlaneMeshEqualsImageLic) {
  const Agreement a = plane_agreement(0.3f);
  std::printf("jittered grid: mean |mesh - image| %.2e, max %.2e; noise rms %.3f -> %.3f\n", a.mean, a.max,
              a.noise_before, a.noise_after);
  EXPECT_LT(a.noise_after, 0.4 * a.noise_before);
  // Measured: mean 3.7e-3, max 2.0e-2 (the values are the noisy image
  // sampled at the jittered vertices, the reference the image LIC sampled
  // there: interpolation does not commute with the filter). ~2x margin.
  EXPECT_LT(a.mean, 0.008);
  EXPECT_LT(a.max, 0.04);
}


// An open cylinder of radius 10 around z (height 20): n_theta x n_z grid,
// faces counter-clockwise from outside.
TriMesh cylinder_mesh(int n_theta, int n_z, float radius = 10.f, float height = 20.f) {
  TriMesh m;
  for (int j = 0; j < n_z; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const float a = 2 * kPi * float(i) / float(n_theta);
      m.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), height * float(j) / float(n_z - 1));
    }
  auto id = [&](int i, int j) { return std::uint32_t(j * n_theta + (i % n_theta)); };
  for (int j = 0; j + 1 < n_z; ++j)
    for (int i = 0; i < n_theta; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Stripes running around the cylinder (the hair along the circumference):
// value a function of z plus noise; tangent the circumferential direction.
struct CylinderCase {
  TriMesh mesh = cylinder_mesh(126, 41);  // edges ~0.5
  MeshTopology topology{mesh};
  std::vector<VertexTensor> tensors;
  std::vector<float> pixel_size, clean, noisy;
  explicit CylinderCase(float noise = 0.1f) {
    std::mt19937 rng(3);
    std::normal_distribution<float> n(0.f, noise);
    const float edge = float(mean_edge_length(mesh));
    for (const Vec3f& p : mesh.positions) {
      VertexTensor t;
      t.tangent = Vec3f(-p.y(), p.x(), 0.f).normalized();
      t.gradient = Vec3f(0, 0, 1);
      t.gradient_magnitude = 1.f, t.tangent_magnitude = 0.f;
      tensors.push_back(t);
      pixel_size.push_back(0.5f * edge);  // sigma_t 10 px -> 5 edges, l = 10 steps
      clean.push_back(0.5f + 0.3f * std::sin(2 * kPi * p.z() / 5.f));
      noisy.push_back(clean.back() + n(rng));
    }
  }
  MeshFilterField field(const std::vector<char>* active = nullptr) const {
    return {mesh, topology, tensors, pixel_size, active, 0.0};
  }
  // Rms against the clean pattern over vertices away from the open ends.
  double rms(const std::vector<float>& values) const {
    double s = 0;
    int count = 0;
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v)
      if (mesh.positions[v].z() > 3 && mesh.positions[v].z() < 17) s += std::pow(values[v] - clean[v], 2), ++count;
    return std::sqrt(s / count);
  }
};

TEST(MeshLic, CylinderSmoothsAlongTheStripesAndKeepsContrast) {
  const CylinderCase c;
  const std::vector<float> out = mesh_line_integral_convolution(c.field(), c.noisy, 1);
  const double before = c.rms(c.noisy), after = c.rms(out);
  std::printf("cylinder: noise rms %.3f -> %.3f\n", before, after);
  EXPECT_LT(after, 0.35 * before);
  // Contrast across the stripes is kept (a blur across them would flatten
  // the period-5 sine, sigma 5 edges = 2.5 units): the filtered values still
  // span nearly the clean 0.2 .. 0.8.
  float lo = 1, hi = 0;
  for (std::size_t v = 0; v < c.mesh.num_vertices(); ++v)
    if (c.mesh.positions[v].z() > 3 && c.mesh.positions[v].z() < 17) lo = std::min(lo, out[v]), hi = std::max(hi, out[v]);
  EXPECT_GT(hi - lo, 0.5f);
  // Channels are independent: a second channel (a shifted copy) filters the same.
  std::vector<float> two(2 * c.noisy.size());
  for (std::size_t v = 0; v < c.noisy.size(); ++v) two[2 * v] = c.noisy[v], two[2 * v + 1] = 1.f - c.noisy[v];
  const std::vector<float> out2 = mesh_line_integral_convolution(c.field(), two, 2);
  for (std::size_t v = 0; v < c.noisy.size(); ++v) {
    EXPECT_NEAR(out2[2 * v], out[v], 1e-5f);
    EXPECT_NEAR(out2[2 * v + 1], 1.f - out[v], 1e-5f);
  }
  // sigma_t = 0 is the identity.
  EXPECT_EQ(mesh_line_integral_convolution(c.field(), c.noisy, 1, {.sigma_t = 0}), c.noisy);
}

TEST(MeshLic, ZeroSampleWeightsAreNeverRead) {
  const CylinderCase c;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<float> weights(c.mesh.num_vertices(), 1.f);
  std::vector<float> garbage_a = c.noisy, garbage_b = c.noisy;
  for (std::size_t v = 0; v < weights.size(); ++v)
    if (u(rng) < 0.2f) weights[v] = 0.f, garbage_a[v] = 100.f, garbage_b[v] = -50.f;
  const std::vector<float> a = mesh_line_integral_convolution(c.field(), garbage_a, 1, {}, &weights);
  const std::vector<float> b = mesh_line_integral_convolution(c.field(), garbage_b, 1, {}, &weights);
  int filled = 0;
  for (std::size_t v = 0; v < weights.size(); ++v) {
    // On the open ends' rows the flow runs along a boundary edge, where a
    // trace stops at once: a weight-0 vertex there has nothing to average
    // and keeps its value (documented); the rest must not see the garbage.
    if (weights[v] == 0.f && (c.mesh.positions[v].z() < 0.1f || c.mesh.positions[v].z() > 19.9f)) continue;
    // Not a trace of the garbage anywhere, and the weight-0 vertices are
    // filled in from their flow line.
    EXPECT_EQ(a[v], b[v]) << v;
    EXPECT_GT(a[v], -0.5f);
    EXPECT_LT(a[v], 1.5f);
    filled += weights[v] == 0.f;
  }
  EXPECT_GT(filled, 500);
  // Weights of 1 are the unweighted filter.
  const std::vector<float> ones(weights.size(), 1.f);
  const std::vector<float> w1 = mesh_line_integral_convolution(c.field(), c.noisy, 1, {}, &ones);
  const std::vector<float> w0 = mesh_line_integral_convolution(c.field(), c.noisy, 1);
  for (std::size_t v = 0; v < weights.size(); ++v) EXPECT_FLOAT_EQ(w1[v], w0[v]);
}

TEST(MeshLic, InactiveVerticesAreUntouchedAndNotSampled) {
  const CylinderCase c;
  // Background: a band of the circumference (the flow runs into it).
  std::vector<char> active(c.mesh.num_vertices(), 1);
  std::vector<float> a = c.noisy, b = c.noisy;
  for (std::size_t v = 0; v < active.size(); ++v)
    if (c.mesh.positions[v].x() > 7.f) active[v] = 0, a[v] = 100.f, b[v] = -50.f;
  const std::vector<float> out_a = mesh_line_integral_convolution(c.field(&active), a, 1);
  const std::vector<float> out_b = mesh_line_integral_convolution(c.field(&active), b, 1);
  for (std::size_t v = 0; v < active.size(); ++v) {
    if (!active[v]) {
      EXPECT_EQ(out_a[v], a[v]);
      EXPECT_EQ(out_b[v], b[v]);
    } else {
      EXPECT_EQ(out_a[v], out_b[v]) << v;
      EXPECT_LT(out_a[v], 1.5f);
    }
  }
  // Unknown tensors and pixel_size 0 keep their values too.
  CylinderCase d;
  d.tensors[10] = VertexTensor{};
  d.pixel_size[20] = 0.f;
  const std::vector<float> out = mesh_line_integral_convolution(d.field(), d.noisy, 1);
  EXPECT_EQ(out[10], d.noisy[10]);
  EXPECT_EQ(out[20], d.noisy[20]);
  EXPECT_NE(out[20 * 126 + 30], d.noisy[20 * 126 + 30]);  // an interior vertex is filtered
}

TEST(MeshLic, BadInputThrows) {
  const CylinderCase c;
  const std::size_t nv = c.mesh.num_vertices();
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), std::vector<float>(nv + 1), 1), InvalidArgument);
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), c.noisy, 0), InvalidArgument);
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), c.noisy, 1, {.sigma_t = -1}), InvalidArgument);
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), c.noisy, 1, {.step_px = 0}), InvalidArgument);
  const std::vector<float> short_weights(nv - 1, 1.f), negative(nv, -1.f);
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), c.noisy, 1, {}, &short_weights), InvalidArgument);
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), c.noisy, 1, {}, &negative), InvalidArgument);
  const std::vector<char> short_active(nv - 1, 1);
  EXPECT_THROW(mesh_line_integral_convolution(c.field(&short_active), c.noisy, 1), InvalidArgument);
  std::vector<float> nan_values = c.noisy;
  nan_values[3] = std::nanf("");
  EXPECT_THROW(mesh_line_integral_convolution(c.field(), nan_values, 1), InvalidArgument);
  CylinderCase d;
  d.pixel_size[4] = -1.f;
  EXPECT_THROW(mesh_line_integral_convolution(d.field(), d.noisy, 1), InvalidArgument);
  d.pixel_size[4] = 1.f;
  d.tensors.pop_back();
  EXPECT_THROW(mesh_line_integral_convolution(d.field(), d.noisy, 1), InvalidArgument);
  d.tensors.push_back(c.tensors.back());
  d.tensors[5].tangent.x() = std::nanf("");
  EXPECT_THROW(mesh_line_integral_convolution(d.field(), d.noisy, 1), InvalidArgument);
  const MeshFilterField negative_step{c.mesh, c.topology, c.tensors, c.pixel_size, nullptr, -1.0};
  EXPECT_THROW(mesh_line_integral_convolution(negative_step, c.noisy, 1), InvalidArgument);
  const TriMesh other = grid_mesh(4, 4);
  const MeshTopology other_topology(other);
  const MeshFilterField mismatched{c.mesh, other_topology, c.tensors, c.pixel_size, nullptr, 0.0};
  EXPECT_THROW(mesh_line_integral_convolution(mismatched, c.noisy, 1), InvalidData);
  // A huge pixel_size / step ratio is capped, not a hang.
  CylinderCase e(0.1f);
  for (float& p : e.pixel_size) p = 1e6f;
  const std::vector<float> capped = mesh_line_integral_convolution(e.field(), e.noisy, 1);
  for (float v : capped) EXPECT_TRUE(std::isfinite(v));
}

// Timing on a ~160K-vertex icosphere (not run by default: it takes seconds).
// Run with --gtest_also_run_disabled_tests.
TEST(MeshFilterTiming, DISABLED_IcosphereLicAndShock) {
  TriMesh m = testing::make_icosphere(1.f, 7);
  const MeshTopology topology(m);
  const float edge = float(mean_edge_length(m));
  std::vector<VertexTensor> tensors(m.num_vertices());
  std::vector<float> values(3 * m.num_vertices());
  std::mt19937 rng(1);
  std::normal_distribution<float> n(0.f, 0.1f);
  const Vec3f axis = Vec3f(0.3f, 0.2f, 1.f).normalized();
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    const Vec3f p = m.positions[v];
    const Vec3f t = axis.cross(p);
    if (t.norm() > 0.05f) {  // latitude circles about `axis`, unknown at its poles
      tensors[v].tangent = t.normalized();
      tensors[v].gradient = p.cross(tensors[v].tangent).normalized();
      tensors[v].gradient_magnitude = 1.f, tensors[v].tangent_magnitude = 0.1f;
    }
    for (int c = 0; c < 3; ++c) values[3 * v + c] = 0.5f + 0.3f * std::sin(40.f * p.dot(axis)) + n(rng);
  }
  const std::vector<float> pixel_size(m.num_vertices(), edge);
  const MeshFilterField field{m, topology, tensors, pixel_size, nullptr, edge};
  const LicOptions lic{.sigma_t = 10.0, .adapt_to_anisotropy = false};  // l = 20 steps each way
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<float> smoothed = mesh_line_integral_convolution(field, values, 3, lic);
  auto t1 = std::chrono::steady_clock::now();
  const std::vector<float> shocked = mesh_shock_filter(field, smoothed, 3, 2);
  auto t2 = std::chrono::steady_clock::now();
  std::printf("icosphere %zu vertices: LIC %.2f s, shock %.2f s\n", m.num_vertices(),
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count());
  EXPECT_EQ(shocked.size(), values.size());
}

}  // namespace
}  // namespace hairfab
