// The structure tensor of per-vertex values on a mesh.
#include "hairfab/stylize/mesh_structure_tensor.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

TriMesh make_grid(int n, float size) { return testing::make_centred_grid_mesh(n, size); }

// Open cylinder of radius r about z, `around` x `along` vertices, outward faces.
TriMesh make_cylinder(float r, float height, int around, int along) {
  return testing::make_cylinder_mesh(r, -height / 2, height / 2, around, along - 1);
}

double line_angle_deg(const Vec3d& a, const Vec3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / kPi;
}

TEST(MeshStructureTensor, StripesOnAPlane) {
  const TriMesh mesh = make_grid(61, 1.f);
  const MeshTopology topo(mesh);
  const double a = 25 * kPi / 180;
  const Vec3d k(std::cos(a), std::sin(a), 0);
  // Three channels with different phases and contrast (an RGB pattern).
  std::vector<float> values;
  for (const Vec3f& p : mesh.positions) {
    const double s = 2 * kPi * k.dot(p.cast<double>()) / 0.25;
    values.push_back(float(0.5 + 0.3 * std::sin(s)));
    values.push_back(float(0.5 + 0.2 * std::cos(s)));
    values.push_back(float(0.4 + 0.1 * std::sin(s + 1)));
  }
  for (double sigma : {0.0, 4.0}) {
    MeshStructureTensorOptions o;
    o.sigma_d = sigma;
    const auto t = mesh_structure_tensor(mesh, topo, values, 3, o);
    double worst = 0;
    for (std::size_t v = 0; v < t.size(); ++v) {
      ASSERT_TRUE(t[v].known()) << v;
      worst = std::max(worst, line_angle_deg(t[v].gradient.cast<double>(), k));
      EXPECT_NEAR(t[v].tangent.cast<double>().dot(k), 0, 0.035);  // 2 degrees
      EXPECT_NEAR(t[v].gradient.z(), 0, 1e-6);
      // Stripes: a rank-1 pattern, strongly anisotropic.
      EXPECT_GT(t[v].anisotropy(), 0.9f) << v;
    }
    EXPECT_LT(worst, 2.0) << "sigma_d " << sigma;
  }
}

TEST(MeshStructureTensor, HelicalStripesOnACylinder) {
  const float r = 0.5f;
  const TriMesh mesh = make_cylinder(r, 2.f, 96, 61);
  const MeshTopology topo(mesh);
  // u = sin(m theta + b z): in arc length s = r theta the gradient is
  // (m / r, b), i.e. (m / r) e_theta + b e_z.
  const double m = 6, b = 2 * kPi / 0.5;
  std::vector<float> values;
  for (const Vec3f& p : mesh.positions)
    values.push_back(float(std::sin(m * std::atan2(p.y(), p.x()) + b * p.z())));
  std::vector<float> pixel_size(mesh.num_vertices(), 0.02f);
  const auto t = mesh_structure_tensor(mesh, topo, values, 1, {}, nullptr, &pixel_size);
  double worst = 0;
  std::size_t checked = 0;
  for (std::size_t v = 0; v < t.size(); ++v) {
    const Vec3f& p = mesh.positions[v];
    if (std::abs(p.z()) > 0.9f) continue;  // the open ends
    ASSERT_TRUE(t[v].known()) << v;
    const Vec3d e_theta(-p.y(), p.x(), 0), e_z(0, 0, 1);
    const Vec3d expected = (m / r) * e_theta.normalized() + b * e_z;
    worst = std::max(worst, line_angle_deg(t[v].gradient.cast<double>(), expected));
    EXPECT_NEAR(t[v].gradient.cast<double>().dot(mesh.normals[v].cast<double>()), 0, 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 4000u);
  EXPECT_LT(worst, 2.5);
}

TEST(MeshStructureTensor, SmoothingFollowsSigmaInPixels) {
  // Noisy stripes: the smoothed tensor is closer to the truth, and more so
  // with a larger sigma (in pixels, via the pixel size). (Measured: 3.5,
  // 1.1, 0.65 degrees. The floor is a bias of the linear gradient of noise
  // on this grid: each right triangle correlates its two differences, so
  // noise adds an anisotropic tensor along a diagonal, ~0.6 deg here.)
  const TriMesh mesh = make_grid(61, 1.f);
  const MeshTopology topo(mesh);
  const Vec3d k(1, 0, 0);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 0.05f);
  std::vector<float> values;
  for (const Vec3f& p : mesh.positions) values.push_back(float(std::sin(2 * kPi * p.x() / 0.15)) + noise(rng));
  const std::vector<float> pixel_size(mesh.num_vertices(), 1.f / 60);  // one pixel per edge
  auto mean_error = [&](double sigma) {
    MeshStructureTensorOptions o;
    o.sigma_d = sigma;
    const auto t = mesh_structure_tensor(mesh, topo, values, 1, o, nullptr, &pixel_size);
    double sum = 0;
    for (const VertexTensor& x : t) sum += x.known() ? line_angle_deg(x.gradient.cast<double>(), k) : 90;
    return sum / double(t.size());
  };
  const double e0 = mean_error(0), e1 = mean_error(1), e4 = mean_error(4);
  EXPECT_LT(e1, 0.8 * e0);
  EXPECT_LT(e4, 0.8 * e1);
  EXPECT_LT(e4, 1.0);
}

TEST(MeshStructureTensor, ActiveVerticesOnlyAndFlatValuesAreUnknown) {
  const TriMesh mesh = make_grid(21, 1.f);
  const MeshTopology topo(mesh);
  std::vector<char> active(mesh.num_vertices());
  for (std::size_t v = 0; v < active.size(); ++v) active[v] = mesh.positions[v].x() < 0.1f;
  std::vector<float> values, garbage;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-100.f, 100.f);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const float s = std::sin(2 * float(kPi) * mesh.positions[v].y() / 0.25f);
    values.push_back(s);
    garbage.push_back(active[v] ? s : (v % 2 ? std::nanf("") : u(rng)));
  }
  const auto a = mesh_structure_tensor(mesh, topo, values, 1, {}, &active);
  const auto b = mesh_structure_tensor(mesh, topo, garbage, 1, {}, &active);
  for (std::size_t v = 0; v < a.size(); ++v) {
    if (!active[v]) {
      EXPECT_FALSE(a[v].known());
      continue;
    }
    ASSERT_TRUE(a[v].known()) << v;
    // Values at inactive vertices never enter.
    EXPECT_EQ(a[v].gradient, b[v].gradient) << v;
    EXPECT_EQ(a[v].gradient_magnitude, b[v].gradient_magnitude) << v;
    EXPECT_LT(line_angle_deg(a[v].gradient.cast<double>(), Vec3d::UnitY()), 2.0) << v;
  }
  // Constant values: no direction anywhere, and no NaN.
  const std::vector<float> flat(mesh.num_vertices(), 0.3f);
  for (const VertexTensor& t : mesh_structure_tensor(mesh, topo, flat, 1)) {
    EXPECT_FALSE(t.known());
    EXPECT_TRUE(t.tangent.allFinite());
  }
}

TEST(MeshStructureTensor, BadInputThrows) {
  const TriMesh mesh = make_grid(5, 1.f);
  const MeshTopology topo(mesh);
  const std::vector<float> values(mesh.num_vertices(), 0.f);
  EXPECT_NO_THROW(mesh_structure_tensor(mesh, topo, values, 1));
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, values, 0), InvalidArgument);
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, values, 2), InvalidArgument);
  TriMesh no_normals = mesh;
  no_normals.normals.clear();
  EXPECT_THROW(mesh_structure_tensor(no_normals, topo, values, 1), InvalidArgument);
  const TriMesh other = make_grid(4, 1.f);
  EXPECT_THROW(mesh_structure_tensor(mesh, MeshTopology(other), values, 1), InvalidData);
  std::vector<float> nan_values = values;
  nan_values[3] = std::nanf("");
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, nan_values, 1), InvalidArgument);
  const std::vector<char> short_active(3, 1);
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, values, 1, {}, &short_active), InvalidArgument);
  std::vector<float> pixel_size(mesh.num_vertices(), 0.1f);
  pixel_size[2] = -1.f;
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, values, 1, {}, nullptr, &pixel_size), InvalidArgument);
  pixel_size.pop_back();
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, values, 1, {}, nullptr, &pixel_size), InvalidArgument);
  MeshStructureTensorOptions o;
  o.sigma_d = -1;
  EXPECT_THROW(mesh_structure_tensor(mesh, topo, values, 1, o), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
