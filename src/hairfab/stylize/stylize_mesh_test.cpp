// The whole mesh pipeline on an analytic capture: a sphere proxy painted
// with stripes along its meridians (the "hair" flows from the crown down),
// photographed by a ring of cameras; the proxy is the true surface, so the
// true flow direction of every vertex is known.
#include "hairfab/stylize/stylize_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <span>

#include "hairfab/core/color_space.h"
#include "hairfab/core/mesh_topology.h"
#include "hairfab/stylize/mesh_structure_tensor.h"
#include "hairfab/testing/mesh_checks.h"
#include "hairfab/testing/striped_sphere.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kRadius = 1.f;
using testing::meridian;

struct Capture {
  TriMesh proxy;
  std::vector<Camera> cameras;
  std::vector<Image> images;
};

Capture sphere_capture(int levels = 5, int size = 160) {
  Capture c;
  c.proxy = testing::make_icosphere(kRadius, levels);
  c.proxy.hair_mask.resize(c.proxy.num_vertices());
  for (std::size_t v = 0; v < c.proxy.num_vertices(); ++v)
    c.proxy.hair_mask[v] = c.proxy.positions[v].y() > -0.2f ? 1.f : 0.f;  // the crown is hair
  for (const Camera& cam : testing::sphere_ring_cameras(6, 35.0, size, size)) c.cameras.push_back(cam);
  for (const Camera& cam : testing::sphere_ring_cameras(4, -5.0, size, size)) c.cameras.push_back(cam);
  for (const Camera& cam : c.cameras) c.images.push_back(testing::photograph_striped_sphere(cam));
  return c;
}

// Mean angle (degrees) between the dominant direction of the colors' own
// structure tensor and the meridians, over hair vertices above the equator.
double flow_error_deg(const TriMesh& mesh, const std::vector<Eigen::Vector3f>& rgb_linear,
                      const std::vector<char>& hair) {
  std::vector<float> values(rgb_linear.size() * 3);
  for (std::size_t v = 0; v < rgb_linear.size(); ++v)
    for (int k = 0; k < 3; ++k) values[v * 3 + k] = linear_to_srgb(rgb_linear[v][k]);
  const MeshTopology topology(mesh);
  const std::vector<VertexTensor> own = mesh_structure_tensor(mesh, topology, values, 3, {}, &hair);
  double sum = 0;
  int count = 0;
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3f p = mesh.positions[v];
    if (!hair[v] || p.y() < 0.1f || p.y() > 0.8f || !own[v].known()) continue;
    const float c = std::abs(own[v].tangent.normalized().dot(meridian(p)));
    sum += std::acos(std::min(c, 1.f)) * 180.0 / std::numbers::pi;
    ++count;
  }
  return count ? sum / count : 180.0;
}

TEST(StylizeMesh, ColorsFollowTheFlowAndTheMeshStaysPrintable) {
  const Capture c = sphere_capture();
  StylizeMeshOptions o;
  o.print_height_mm = 60;
  const StylizeMeshResult r = stylize_mesh(c.proxy, c.cameras, c.images, {}, o);
  const TriMesh& m = r.mesh;
  ASSERT_EQ(m.num_vertices(), c.proxy.num_vertices());
  EXPECT_EQ(m.faces, c.proxy.faces);
  EXPECT_TRUE(testing::closed_oriented_2_manifold(m));
  EXPECT_TRUE(r.report.check.printable()) << r.report.check.problems.size();
  ASSERT_EQ(m.colors.size(), m.num_vertices());
  for (const Vec3f& col : m.colors) {
    ASSERT_TRUE(col.allFinite());
    EXPECT_GE(col.minCoeff(), 0.f);
    EXPECT_LE(col.maxCoeff(), 1.f);
  }
  // The stylized colors still flow along the meridians (measured on the
  // proxy's surface: the displaced one tilts the tangent planes). The photos
  // are exact here, so the plain colors are near perfect (0.7 deg); the
  // shock filter's min/max costs ~1.3 deg (measured 2.0 deg).
  TriMesh proxy = c.proxy;
  proxy.compute_vertex_normals();
  const double stylized = flow_error_deg(proxy, m.colors, r.hair);
  const double plain = flow_error_deg(proxy, r.plain, r.hair);
  EXPECT_LT(plain, 2.0);
  EXPECT_LT(stylized, 4.0) << "plain " << plain;
  // Head vertices do not move; hair moves by at most phi at print size.
  const double mm = r.report.mm_per_unit;
  double max_hair = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    const double d = (m.positions[v] - c.proxy.positions[v]).norm() * mm;
    if (c.proxy.hair_mask[v] < 0.5f) {
      EXPECT_EQ(m.positions[v], c.proxy.positions[v]);
    } else {
      max_hair = std::max(max_hair, d);
    }
  }
  EXPECT_GT(max_hair, 0.2 * o.displacement.phi_mm);
  EXPECT_LE(max_hair, o.displacement.phi_mm * 1.0001);
  EXPECT_EQ(r.report.run.counter("vertices"), std::int64_t(m.num_vertices()));
  for (const char* stage : {"views", "bands", "colors", "transfer", "gathering", "lic", "shock", "geometry"})
    EXPECT_GT(r.report.run.stage_seconds(stage), 0.0) << stage;
}

TEST(StylizeMesh, UnseenVerticesAreCountedAndColoredNeverNaN) {
  Capture c = sphere_capture(4, 96);
  // Only the upper ring: the bottom of the sphere is seen by no view.
  c.cameras.resize(6);
  c.images.resize(6);
  StylizeMeshOptions o;
  o.geometry = false;
  const StylizeMeshResult r = stylize_mesh(c.proxy, c.cameras, c.images, {}, o);
  const std::int64_t unseen = r.report.run.counter("unseen_vertices");
  EXPECT_GT(unseen, 0);
  EXPECT_TRUE(r.report.run.has_event("views.unseen"));
  std::size_t unseen_here = 0;
  for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v) {
    ASSERT_TRUE(r.mesh.colors[v].allFinite()) << v;
    unseen_here += r.views.seen(v) ? 0 : 1;
  }
  EXPECT_EQ(std::int64_t(unseen_here), unseen);
  EXPECT_EQ(r.mesh.positions, c.proxy.positions);  // no geometry
}

TEST(StylizeMesh, AViewThatSeesNoHairIsReportedAndNoHairAtAllIsAnError) {
  Capture c = sphere_capture(3, 64);
  std::vector<Image> masks;
  for (const Image& im : c.images) {
    Image m(im.width, im.height, 1);
    std::fill(m.data.begin(), m.data.end(), 1.f);
    masks.push_back(std::move(m));
  }
  std::fill(masks[2].data.begin(), masks[2].data.end(), 0.f);
  StylizeMeshOptions o;
  o.geometry = false;
  o.iterations = 1;
  const StylizeMeshResult r = stylize_mesh(c.proxy, c.cameras, c.images, masks, o);
  ASSERT_EQ(r.report.run.count_events("views.no_hair"), 1u);
  EXPECT_EQ(r.report.run.find_event("views.no_hair")->number("view"), 2.0);
  for (Image& m : masks) std::fill(m.data.begin(), m.data.end(), 0.f);
  try {
    stylize_mesh(c.proxy, c.cameras, c.images, masks, o);
    ADD_FAILURE() << "no error";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("no view sees the hair"), std::string::npos) << e.what();
  }
}

TEST(StylizeMesh, HairRegionFromTheViewsMasks) {
  Capture c = sphere_capture(4, 96);
  c.proxy.hair_mask.clear();
  // Masks of the sphere's upper half (y > 0.3): the "hair".
  std::vector<Image> masks;
  for (const Camera& cam : c.cameras) {
    Image m(cam.width, cam.height, 1);
    const Eigen::Vector3d o = cam.center();
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Eigen::Vector3d d = cam.ray_direction({x + 0.5, y + 0.5});
        const double b = o.dot(d), disc = b * b - (o.squaredNorm() - 1.0);
        m.at(x, y) = disc > 0 && (o + (-b - std::sqrt(disc)) * d).y() > 0.3 ? 1.f : 0.f;
      }
    masks.push_back(std::move(m));
  }
  StylizeMeshOptions o;
  o.geometry = false;
  o.iterations = 1;
  o.hair_mask_from_views = true;
  o.mask_erosion_px = 0;
  const StylizeMeshResult r = stylize_mesh(c.proxy, c.cameras, c.images, masks, o);
  std::size_t agree = 0, counted = 0;
  for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v) {
    const float y = c.proxy.positions[v].y();
    if (std::abs(y - 0.3f) < 0.1f) continue;  // the border, within a few edges
    ++counted;
    agree += bool(r.hair[v]) == (y > 0.3f);
  }
  EXPECT_GT(double(agree) / double(counted), 0.99) << agree << " of " << counted;
  ASSERT_EQ(r.mesh.hair_mask.size(), r.mesh.num_vertices());
  o.hair_mask_from_views = true;
  EXPECT_THROW(stylize_mesh(c.proxy, c.cameras, c.images, {}, o), InvalidArgument);  // needs masks
}

TEST(StylizeMesh, BlendZeroGivesThePlainInitialization) {
  Capture c = sphere_capture(3, 64);
  StylizeMeshOptions o;
  o.geometry = false;
  o.blend = 0;
  o.iterations = 1;
  const StylizeMeshResult r = stylize_mesh(c.proxy, c.cameras, c.images, {}, o);
  for (std::size_t v = 0; v < r.mesh.num_vertices(); ++v)
    EXPECT_LT((r.mesh.colors[v] - r.plain[v]).norm(), 1e-6f);
}

TEST(StylizeMesh, BadInputIsRefusedWithAReason) {
  Capture c = sphere_capture(2, 32);
  auto expect_error = [&](const TriMesh& mesh, std::span<const Camera> cams, std::span<const Image> ims,
                          const std::string& part) {
    try {
      stylize_mesh(mesh, cams, ims);
      ADD_FAILURE() << "no error, expected: " << part;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  TriMesh open = c.proxy;
  open.faces.pop_back();
  expect_error(open, c.cameras, c.images, "not closed");
  std::vector<Image> small = c.images;
  small[3] = Image(16, 16, 3);
  expect_error(c.proxy, c.cameras, small, "view 3");
  std::vector<Image> nan = c.images;
  nan[1].data[5] = std::nanf("");
  expect_error(c.proxy, c.cameras, nan, "non-finite");
  expect_error(c.proxy, c.cameras, std::span<const Image>(c.images).first(2), "photos for");
  // Cameras that look away from the proxy.
  std::vector<Camera> away;
  for (const Camera& cam : c.cameras)
    away.push_back(Camera::look_at(cam.center(), 2.0 * cam.center(), Eigen::Vector3d::UnitY(), 38.0, 32, 32));
  expect_error(c.proxy, away, c.images, "no view sees");
  StylizeMeshOptions bad;
  bad.iterations = 0;
  EXPECT_THROW(stylize_mesh(c.proxy, c.cameras, c.images, {}, bad), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
