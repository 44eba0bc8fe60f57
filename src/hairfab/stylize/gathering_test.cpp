// Directional gathering (eq. 8 and the gathering step of section 6.3).
#include "hairfab/stylize/gathering.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/geometry/surface_trace.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

TriMesh make_grid(int n, float size) { return testing::make_centred_grid_mesh(n, size); }

// A tensor in the z = 0 plane whose tangent is at angle phi from +x.
VertexTensor plane_tensor(double phi) {
  VertexTensor t;
  t.tangent = Vec3f(float(std::cos(phi)), float(std::sin(phi)), 0.f);
  t.gradient = Vec3f(-t.tangent.y(), t.tangent.x(), 0.f);
  t.gradient_magnitude = 1.f;
  t.tangent_magnitude = 0.1f;
  return t;
}

TEST(Gathering, DiscrepancyIsSignFree) {
  const std::vector<VertexTensor> a = {plane_tensor(0.3), plane_tensor(0.3), plane_tensor(0.3), VertexTensor{}};
  VertexTensor flipped = plane_tensor(0.3);
  flipped.gradient = -flipped.gradient;
  const std::vector<VertexTensor> b = {flipped, plane_tensor(0.3 + kPi / 2), plane_tensor(0.3 + 0.5), plane_tensor(1)};
  const auto beta = discrepancy(a, b);
  EXPECT_NEAR(beta[0], 0.f, 1e-6f);            // opposite signs: the same line
  EXPECT_NEAR(beta[1], 1.f, 1e-6f);            // perpendicular
  EXPECT_NEAR(beta[2], 1 - std::cos(0.5), 1e-5);
  EXPECT_EQ(beta[3], 0.f);                     // unknown: no evidence
  EXPECT_THROW(discrepancy(a, std::vector<VertexTensor>(3)), InvalidArgument);
}

// Tangents along +x; values linear in x outside a band of high beta and
// garbage inside it: the band is rebuilt from the nearest low-beta samples
// on both sides (checked by hand along the rows), one-sided at the border.
TEST(Gathering, InterpolatesByGeodesicDistanceAlongTheField) {
  const TriMesh mesh = make_grid(41, 1.f);
  const MeshTopology topo(mesh);
  const std::size_t nv = mesh.num_vertices();
  const std::vector<VertexTensor> combined(nv, plane_tensor(0));
  auto c0 = [](double x) { return 2 * x + 1; };
  auto c1 = [](double x) { return 3 - x; };
  std::vector<float> values(2 * nv), beta(nv, 0.f);
  std::vector<char> active(nv, 1);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3f& p = mesh.positions[v];
    const bool band = std::abs(p.x()) < 0.12f, edge_band = p.x() > 0.4f;
    values[2 * v] = float(c0(p.x())), values[2 * v + 1] = float(c1(p.x()));
    if (band || edge_band) beta[v] = 0.5f, values[2 * v] = 0.f, values[2 * v + 1] = -1.f;
    if (p.y() > 0.3f) active[v] = 0, values[2 * v] = values[2 * v + 1] = std::nanf("");
  }
  const GatheringResult r = gather(mesh, topo, combined, values, 2, beta, {}, &active);

  // By hand along a row (values depend on x only): the samples are at
  // x_v +- k step (the trace is straight), values and beta interpolated
  // linearly between the columns; the first sample with beta < tau per side,
  // within the reach of 20 px = 20 steps (a pixel is an edge here).
  const double step = mean_edge_length(mesh);
  auto column_lerp = [&](double x, int channel) {
    const double u = (x + 0.5) * 40;
    const int i = std::clamp(int(std::floor(u)), 0, 39);
    const double w = u - i;
    const float* vals = channel < 0 ? beta.data() : values.data();
    auto at = [&](int col) { return channel < 0 ? double(vals[col]) : double(vals[2 * col + channel]); };
    return (1 - w) * at(i) + w * at(i + 1);
  };
  auto search = [&](double x0, int dir, double& dist, double& x) {
    for (int k = 1; k <= 20; ++k) {
      x = x0 + dir * k * step;
      if (x < -0.5 - 1e-6 || x > 0.5 + 1e-6) return false;
      if (column_lerp(x, -1) < 0.02) return dist = k * step, true;
    }
    return false;
  };
  std::size_t band_count = 0, one_sided = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3f& p = mesh.positions[v];
    if (!active[v] || !(beta[v] > 0.02f)) {
      // Untouched: inactive, or beta <= tau.
      EXPECT_TRUE((std::isnan(values[2 * v]) && std::isnan(r.values[2 * v])) || r.values[2 * v] == values[2 * v]);
      EXPECT_EQ(r.beta[v], beta[v]);
      continue;
    }
    if (p.y() > 0.27f) continue;  // next to the inactive rows: samples there may be cut
    double d1 = 0, d2 = 0, x1 = 0, x2 = 0;
    const bool f1 = search(p.x(), 1, d1, x1), f2 = search(p.x(), -1, d2, x2);
    ASSERT_TRUE(f1 || f2) << v;
    const double w1 = f1 && f2 ? d2 / (d1 + d2) : f1 ? 1 : 0, w2 = 1 - w1;
    for (int c = 0; c < 2; ++c) {
      const double expected = w1 * (f1 ? column_lerp(x1, c) : 0) + w2 * (f2 ? column_lerp(x2, c) : 0);
      EXPECT_NEAR(r.values[2 * v + c], expected, 1e-4) << v << " channel " << c;
      // The band was garbage; the result is near the linear ramp (the
      // samples lie within 4% of an edge of the band's last column).
      EXPECT_NEAR(r.values[2 * v + c], c == 0 ? c0(p.x()) : c1(p.x()), 0.35) << v;
    }
    const double expected_beta = w1 * (f1 ? column_lerp(x1, -1) : 0) + w2 * (f2 ? column_lerp(x2, -1) : 0);
    EXPECT_NEAR(r.beta[v], expected_beta, 1e-5) << v;
    EXPECT_LT(r.beta[v], 0.02f) << v;
    ++(f1 && f2 ? band_count : one_sided);
  }
  EXPECT_GT(band_count, 50u);
  EXPECT_GT(one_sided, 20u);
  EXPECT_GE(r.num_updated, band_count + one_sided);
  for (std::size_t v = 0; v < nv; ++v)
    if (active[v]) {
      EXPECT_TRUE(std::isfinite(r.values[2 * v]) && std::isfinite(r.beta[v])) << v;
    }
}

// Fig. 9: the high band is stripes whose tangent is at +a on the left half
// and -a on the right (two single-best views, which also disagree in phase
// by a quarter period, so the seam is a visible jump), while the combined
// tensor turns smoothly from +a to -a over a band around the seam.
// Gathering makes the colours follow the combined field there: the colours'
// own discrepancy drops (measured: mean beta 0.028 -> 0.0048).
TEST(Gathering, Fig9SeamBecomesConsistentWithTheCombinedField) {
  const TriMesh mesh = make_grid(81, 1.f);
  const MeshTopology topo(mesh);
  const std::size_t nv = mesh.num_vertices();
  const double a = 30 * kPi / 180, half_band = 0.25, period = 0.1;
  std::vector<VertexTensor> combined(nv);
  std::vector<float> values(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3d p = mesh.positions[v].cast<double>();
    const double s = std::clamp(p.x() / half_band, -1.0, 1.0);
    combined[v] = plane_tensor(-a * s);
    const double side = p.x() < 0 ? a : -a;
    const Vec3d k(-std::sin(side), std::cos(side), 0);  // the stripes' gradient
    values[v] = float(0.5 + 0.4 * std::sin(2 * kPi * k.dot(p) / period + (p.x() < 0 ? 0 : kPi / 2)));
  }
  // A pixel is a quarter edge: sigma_d = 4 px smooths the colours' tensor
  // over about an edge, and the search reaches 40 edges.
  const std::vector<float> pixel_size(nv, float(0.25 * mean_edge_length(mesh)));
  GatheringOptions options;
  options.max_distance_px = 160;
  const auto own = mesh_structure_tensor(mesh, topo, values, 1, options.mesh_tensor, nullptr, &pixel_size);
  const std::vector<float> beta = discrepancy(combined, own);
  const GatheringResult r = directional_gathering(mesh, topo, combined, values, 1, options, nullptr, &pixel_size);
  EXPECT_EQ(r.beta.size(), nv);

  std::size_t high = 0, updated = 0;
  double before = 0, after_returned = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (beta[v] <= options.tau) {
      EXPECT_EQ(r.values[v], values[v]) << v;  // consistent vertices are left alone
      EXPECT_EQ(r.beta[v], beta[v]) << v;
      continue;
    }
    ++high;
    before += beta[v];
    after_returned += r.beta[v];
    if (r.values[v] != values[v]) ++updated;
  }
  ASSERT_GT(high, 200u);
  EXPECT_GT(updated, high / 2);
  EXPECT_LE(updated, r.num_updated);
  EXPECT_LT(after_returned, 0.5 * before);

  // The colours' own orientation now agrees better with the combined field.
  const auto own_after = mesh_structure_tensor(mesh, topo, r.values, 1, options.mesh_tensor, nullptr, &pixel_size);
  const std::vector<float> beta_after = discrepancy(combined, own_after);
  double mean_before = 0, mean_after = 0;
  for (std::size_t v = 0; v < nv; ++v) mean_before += beta[v], mean_after += beta_after[v];
  EXPECT_LT(mean_after, 0.7 * mean_before) << mean_before / nv << " -> " << mean_after / nv;
}

TEST(Gathering, BadInputThrows) {
  const TriMesh mesh = make_grid(6, 1.f);
  const MeshTopology topo(mesh);
  const std::size_t nv = mesh.num_vertices();
  const std::vector<VertexTensor> combined(nv, plane_tensor(0));
  const std::vector<float> values(nv, 0.f), beta(nv, 0.f);
  EXPECT_NO_THROW(gather(mesh, topo, combined, values, 1, beta));
  EXPECT_THROW(gather(mesh, topo, combined, values, 0, beta), InvalidArgument);
  EXPECT_THROW(gather(mesh, topo, combined, values, 2, beta), InvalidArgument);
  EXPECT_THROW(gather(mesh, topo, std::vector<VertexTensor>(3), values, 1, beta), InvalidArgument);
  EXPECT_THROW(gather(mesh, topo, combined, values, 1, std::vector<float>(2)), InvalidArgument);
  std::vector<float> nan_beta = beta;
  nan_beta[1] = std::nanf("");
  EXPECT_THROW(gather(mesh, topo, combined, values, 1, nan_beta), InvalidArgument);
  std::vector<float> nan_values = values;
  nan_values[1] = std::nanf("");
  EXPECT_THROW(gather(mesh, topo, combined, nan_values, 1, beta), InvalidArgument);
  const std::vector<char> short_active(2, 1);
  EXPECT_THROW(gather(mesh, topo, combined, values, 1, beta, {}, &short_active), InvalidArgument);
  const std::vector<float> bad_px(nv, -1.f);
  EXPECT_THROW(gather(mesh, topo, combined, values, 1, beta, {}, nullptr, &bad_px), InvalidArgument);
  EXPECT_THROW(gather(mesh, MeshTopology(make_grid(5, 1.f)), combined, values, 1, beta), InvalidData);
  GatheringOptions o;
  o.tau = 2;
  EXPECT_THROW(gather(mesh, topo, combined, values, 1, beta, o), InvalidArgument);
  o = {};
  o.max_steps = 0;
  EXPECT_THROW(gather(mesh, topo, combined, values, 1, beta, o), InvalidArgument);
  TriMesh no_normals = mesh;
  no_normals.normals.clear();
  EXPECT_THROW(directional_gathering(no_normals, topo, combined, values, 1), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
