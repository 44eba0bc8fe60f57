#include "hairfab/mvs/template_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/ray_caster.h"
#include "hairfab/testing/striped_sphere.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

const Eigen::Vector3d kAxes(1.25, 0.85, 1.05);

// Camera z of the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 along each
// pixel's ray, in closed form (the ray scaled into the unit sphere's frame).
Image ellipsoid_depth(const Camera& cam) {
  Image out(cam.width, cam.height, 1, 0.f);
  const Eigen::Vector3d o = cam.center().cwiseQuotient(kAxes);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d dw = cam.ray_direction({x + 0.5, y + 0.5}), d = dw.cwiseQuotient(kAxes);
      const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - 1, disc = b * b - a * c;
      if (disc <= 0) continue;
      const double t = (-b - std::sqrt(disc)) / a;
      out.at(x, y) = float(cam.world_to_camera(cam.center() + t * dw).z());
    }
  return out;
}

TriMesh ellipsoid_mesh(int levels) {
  TriMesh m = testing::make_icosphere(1.f, levels);
  for (auto& p : m.positions) p = p.cwiseProduct(kAxes.cast<float>());
  return m;
}

// A bumpy sphere: radius 1 + 0.06 sin(5 longitude) cos(4 latitude).
TriMesh bumpy_mesh(int levels) {
  TriMesh m = testing::make_icosphere(1.f, levels);
  for (auto& p : m.positions) {
    const double lon = std::atan2(p.z(), p.x()), lat = std::asin(std::clamp(double(p.y()), -1.0, 1.0));
    p *= float(1 + 0.06 * std::sin(5 * lon) * std::cos(4 * lat));
  }
  return m;
}

// Rings of cameras around the origin: the equator and +-50 deg.
std::vector<Camera> all_round_cameras(int width, int height) {
  std::vector<Camera> cams;
  for (double elevation : {0.0, 50.0, -50.0}) {
    const auto ring = testing::sphere_ring_cameras(elevation == 0 ? 8 : 4, elevation, width, height);
    cams.insert(cams.end(), ring.begin(), ring.end());
  }
  return cams;
}

double mean_distance(const TriMesh& mesh, const MeshDistance& truth) {
  double sum = 0;
  for (const auto& p : mesh.positions) sum += truth.closest(p).distance;
  return sum / double(mesh.num_vertices());
}

TEST(RenderMeshDepth, AgreesWithTheClosedFormDepthOfAnEllipsoid) {
  const Camera cam = testing::sphere_ring_cameras(3, 20, 96, 72)[1];
  const Image truth = ellipsoid_depth(cam);
  const Image depth = render_mesh_depth(RayCaster(ellipsoid_mesh(6)), cam);
  std::size_t only_one = 0, hair = 0;
  std::vector<double> errors;
  for (std::size_t i = 0; i < truth.data.size(); ++i) {
    hair += truth.data[i] > 0;
    if (truth.data[i] > 0 && depth.data[i] > 0) errors.push_back(std::abs(truth.data[i] - depth.data[i]));
    else only_one += (truth.data[i] > 0) != (depth.data[i] > 0);
  }
  ASSERT_GT(hair, 1000u);
  std::sort(errors.begin(), errors.end());
  // The chords of a 40k-vertex mesh sag 5e-5 radii; along grazing rays at
  // the silhouette that grows by 1 / cos.
  EXPECT_LT(errors[errors.size() * 95 / 100], 5e-4);
  EXPECT_LT(errors.back(), 1e-2);
  EXPECT_LT(only_one, hair / 50);  // silhouette pixels only
  EXPECT_GT(errors.size(), hair - hair / 50);
}

TEST(TemplateFit, SphereTemplateRecoversAnEllipsoid) {
  std::vector<TemplateFitView> views;
  for (const Camera& c : all_round_cameras(120, 90)) views.push_back({c, ellipsoid_depth(c)});
  const TriMesh sphere = testing::make_icosphere(1.f, 4);
  const MeshDistance truth(ellipsoid_mesh(6));
  TemplateFitOptions o;
  o.distance_start = 0.15;  // the sphere is up to 0.25 off: reach it in the first round
  TemplateFitStats stats;
  std::vector<std::size_t> progress;
  const TriMesh fitted = fit_template(sphere, views, o, &stats, [&](std::size_t r, std::size_t n) {
    EXPECT_EQ(n, std::size_t(o.rounds));
    progress.push_back(r);
  });
  const double before = mean_distance(sphere, truth), after = mean_distance(fitted, truth);
  std::printf("ellipsoid: mean distance %.4f -> %.4f (%zu of %zu vertices matched, mean move %.3f, %.2f s)\n",
              before, after, stats.matched, stats.vertices, stats.mean_move, stats.seconds);
  EXPECT_LT(after, before / 40);  // measured 0.0855 -> 0.0011
  EXPECT_EQ(fitted.faces, sphere.faces);
  EXPECT_EQ(stats.rounds.size(), std::size_t(o.rounds));
  EXPECT_EQ(progress, (std::vector<std::size_t>{1, 2, 3, 4}));
  EXPECT_GT(stats.matched, stats.vertices * 9 / 10);  // cameras all round: nearly every vertex is seen
  EXPECT_GT(stats.rounds.front().stiffness, stats.rounds.back().stiffness);
  EXPECT_GT(stats.rounds.front().distance, stats.rounds.back().distance);
  EXPECT_TRUE(MeshTopology(fitted).is_closed_2_manifold());
}

TEST(TemplateFit, RecoversTheDetailOfABumpySurface) {
  const TriMesh bumpy = bumpy_mesh(6);
  const RayCaster caster(bumpy);
  std::vector<TemplateFitView> views;
  for (const Camera& c : all_round_cameras(160, 120)) views.push_back({c, render_mesh_depth(caster, c)});
  const TriMesh sphere = testing::make_icosphere(1.f, 5);
  const MeshDistance truth(bumpy);
  TemplateFitStats stats;
  const TriMesh fitted = fit_template(sphere, views, {}, &stats);
  const double before = mean_distance(sphere, truth), after = mean_distance(fitted, truth);
  // The stiffness trades detail for robustness to noisy depth maps (the
  // defaults are for the captures'): less of it, on these exact maps, fits
  // closer still.
  TemplateFitOptions soft;
  soft.stiffness_start = 100, soft.stiffness_end = 1;
  const double after_soft = mean_distance(fit_template(sphere, views, soft), truth);
  std::printf("bumps: mean distance %.4f -> %.4f, %.4f with less stiffness (%.2f s)\n", before, after, after_soft,
              stats.seconds);
  EXPECT_LT(after, before / 8);  // measured 0.0233 -> 0.0016
  EXPECT_LT(after_soft, after / 3);  // 0.0002
  EXPECT_EQ(stats.flipped_area, 0.0);
  // The bumps themselves, not only a mean shift: the fitted radius follows
  // the true one.
  double cov = 0, var_true = 0, var_fit = 0;
  for (const auto& p : fitted.positions) {
    const Vec3f u = p.normalized();
    const double lon = std::atan2(u.z(), u.x()), lat = std::asin(std::clamp(double(u.y()), -1.0, 1.0));
    const double bump = 0.06 * std::sin(5 * lon) * std::cos(4 * lat), got = p.norm() - 1;
    cov += bump * got, var_true += bump * bump, var_fit += got * got;
  }
  EXPECT_GT(cov / std::sqrt(var_true * var_fit), 0.9);
}

TEST(TemplateFit, DefaultStiffnessStandsNoisyDepthMaps) {
  // Per-pixel depth noise of 5 % of the radius, larger than the template's
  // edges (the captures': 1-2 cm against 2.4 mm): the default stiffness
  // averages it out, a soft one follows the noise.
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 0.05f);
  std::vector<TemplateFitView> views;
  for (const Camera& c : all_round_cameras(120, 90)) {
    views.push_back({c, ellipsoid_depth(c)});
    for (float& d : views.back().depth.data)
      if (d > 0) d += noise(rng);
  }
  const TriMesh sphere = testing::make_icosphere(1.f, 5);
  const MeshDistance truth(ellipsoid_mesh(6));
  TemplateFitOptions o;
  o.distance_start = 0.15;
  TemplateFitStats stiff, soft;
  const double after = mean_distance(fit_template(sphere, views, o, &stiff), truth);
  o.stiffness_start = 10, o.stiffness_end = 0.1;
  const double after_soft = mean_distance(fit_template(sphere, views, o, &soft), truth);
  std::printf("noisy ellipsoid: mean distance %.4f -> %.4f (%.1f %% of the area turned over), soft %.4f (%.1f %%)\n",
              mean_distance(sphere, truth), after, 100 * stiff.flipped_area, after_soft, 100 * soft.flipped_area);
  EXPECT_LT(after, mean_distance(sphere, truth) / 5);  // measured 0.0854 -> 0.0088
  EXPECT_LT(after, 0.8 * after_soft);                  // 0.0135
  EXPECT_EQ(stiff.flipped_area, 0.0);
}

TEST(TemplateFit, VerticesWithoutDataFollowTheRegulariserSmoothly) {
  // Only the front is seen (cameras at azimuths 0 and +-45 deg, each seeing
  // 75 deg around its axis: x > -0.5); the back (x < -0.8) has no data.
  std::vector<TemplateFitView> views;
  for (const Camera& c : testing::sphere_ring_cameras(8, 0, 120, 90))
    if (c.center().x() > 2) views.push_back({c, ellipsoid_depth(c)});
  ASSERT_EQ(views.size(), 3u);
  const TriMesh sphere = testing::make_icosphere(1.f, 4);
  TemplateFitOptions o;
  o.distance_start = 0.15;
  TemplateFitStats stats;
  const TriMesh fitted = fit_template(sphere, views, o, &stats);
  EXPECT_LT(stats.matched, stats.vertices / 2);
  // The front moved onto the ellipsoid (it bulges 0.25 along x).
  const MeshDistance truth(ellipsoid_mesh(6));
  const MeshTopology topology(sphere);
  double front = 0, worst_roughness = 0, template_roughness = 0;
  std::size_t nf = 0;
  std::vector<std::size_t> back;
  for (std::size_t i = 0; i < sphere.num_vertices(); ++i) {
    const Vec3f& p = sphere.positions[i];
    if (p.x() > 0.9f) front += truth.closest(fitted.positions[i]).distance, ++nf;
    if (p.x() < -0.8f) {
      back.push_back(i);
      // Smooth: |x_i - mean of its neighbours| as small as on the template.
      Vec3f mean_f = Vec3f::Zero(), mean_t = Vec3f::Zero();
      const auto nbrs = topology.vertex_neighbors(std::uint32_t(i));
      for (auto j : nbrs) mean_f += fitted.positions[j], mean_t += sphere.positions[j];
      worst_roughness = std::max(worst_roughness, double((fitted.positions[i] - mean_f / float(nbrs.size())).norm()));
      template_roughness = std::max(template_roughness, double((p - mean_t / float(nbrs.size())).norm()));
    }
  }
  // The back's displacement is a smooth extension of the front's: next to
  // its neighbours' mean, a vertex's displacement differs by a small
  // fraction of the displacement itself.
  double back_move = 0, displacement_roughness = 0;
  for (std::size_t i : back) {
    const Vec3f d = fitted.positions[i] - sphere.positions[i];
    Vec3f mean = Vec3f::Zero();
    const auto nbrs = topology.vertex_neighbors(std::uint32_t(i));
    for (auto j : nbrs) mean += fitted.positions[j] - sphere.positions[j];
    back_move += d.norm();
    displacement_roughness = std::max(displacement_roughness, double((d - mean / float(nbrs.size())).norm()));
  }
  back_move /= double(back.size());
  std::printf("front distance %.4f; back: mean move %.4f, displacement roughness %.5f, roughness %.5f (template "
              "%.5f)\n", front / nf, back_move, displacement_roughness, worst_roughness, template_roughness);
  EXPECT_LT(front / nf, 0.02);
  EXPECT_LT(displacement_roughness, 0.05 * back_move);
  EXPECT_LT(worst_roughness, 1.5 * template_roughness);
  // No face turned over.
  for (std::size_t f = 0; f < sphere.num_faces(); ++f)
    ASSERT_GT(fitted.face_normal(f).dot(sphere.face_normal(f)), 0.f) << "face " << f;
  EXPECT_EQ(stats.flipped_area, 0.0);
}

TEST(TemplateFit, WithoutDepthDataTheTemplateStays) {
  const TriMesh sphere = testing::make_icosphere(1.f, 3);
  std::vector<TemplateFitView> views{{testing::sphere_ring_cameras(1, 0, 64, 48)[0], Image()}};
  TemplateFitStats stats;
  EXPECT_EQ(fit_template(sphere, views, {}, &stats).positions, sphere.positions);
  EXPECT_EQ(stats.matched, 0u);
  // Depths that are all far from the template: no correspondence either.
  views[0].depth = Image(64, 48, 1, 100.f);
  EXPECT_EQ(fit_template(sphere, views, {}, &stats).positions, sphere.positions);
}

TEST(TemplateFit, RefusesBadOptionsAndInput) {
  const TriMesh sphere = testing::make_icosphere(1.f, 2);
  const Camera cam = testing::sphere_ring_cameras(1, 0, 64, 48)[0];
  const std::vector<TemplateFitView> ok{{cam, Image(64, 48, 1, 0.f)}};
  auto refused = [&](auto set, const char* what) {
    TemplateFitOptions o;
    set(o);
    try {
      fit_template(sphere, ok, o);
      ADD_FAILURE() << what << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused([](TemplateFitOptions& o) { o.rounds = 0; }, "template.rounds");
  refused([](TemplateFitOptions& o) { o.iterations = 100; }, "template.iterations");
  refused([](TemplateFitOptions& o) { o.stiffness_start = 0; }, "template.stiffness_start");
  refused([](TemplateFitOptions& o) { o.stiffness_end = 5000; }, "template.stiffness_end");
  refused([](TemplateFitOptions& o) { o.distance_end = 0.5; }, "template.distance_end");
  refused([](TemplateFitOptions& o) { o.distance_start = std::nan(""); }, "template.distance_start");
  refused([](TemplateFitOptions& o) { o.window_px = -1; }, "template.window_px");
  refused([](TemplateFitOptions& o) { o.regularization = 0; }, "template.regularization");
  refused([](TemplateFitOptions& o) { o.max_vertices = 100; }, "template.max_vertices");  // 162 vertices
  EXPECT_THROW(fit_template(sphere, {{cam, Image(32, 48, 1, 0.f)}}), InvalidArgument);
  EXPECT_THROW(fit_template(sphere, {{cam, Image(64, 48, 3, 0.f)}}), InvalidArgument);
  std::vector<TemplateFitView> bad = ok;
  bad[0].depth.data[5] = std::nanf("");
  EXPECT_THROW(fit_template(sphere, bad), InvalidArgument);
  bad[0].depth.data[5] = -1.f;
  EXPECT_THROW(fit_template(sphere, bad), InvalidArgument);
  TriMesh empty = sphere;
  empty.faces.clear();
  EXPECT_THROW(fit_template(empty, ok), InvalidData);
  TriMesh broken = sphere;
  broken.faces[0][0] = 100000;
  EXPECT_THROW(fit_template(broken, ok), InvalidData);
}

}  // namespace
}  // namespace hairfab
