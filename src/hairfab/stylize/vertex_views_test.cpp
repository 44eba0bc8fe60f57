// Stage 1 of the mesh pipeline: which views see each vertex (section 5.1).
#include "hairfab/stylize/vertex_views.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using testing::make_box_mesh;
using testing::make_icosphere;
using Vec3d = Eigen::Vector3d;

TriMesh sphere(float radius, int levels, const Vec3f& center = Vec3f::Zero()) {
  TriMesh m = make_icosphere(radius, levels);
  for (Vec3f& p : m.positions) p += center;
  m.compute_vertex_normals();
  return m;
}

Camera camera_at(const Vec3d& eye, const Vec3d& target = Vec3d::Zero(), int w = 160, int h = 120) {
  const Vec3d up = std::abs((target - eye).normalized().y()) > 0.9 ? Vec3d(0, 0, 1) : Vec3d(0, 1, 0);
  return Camera::look_at(eye, target, up, 40.0, w, h);
}

// omega^j of eq. 1, in double, from scratch.
double omega(const TriMesh& m, std::size_t v, const Camera& c) {
  return m.normals[v].cast<double>().dot((c.center() - m.positions[v].cast<double>()).normalized());
}

bool projects_inside(const Camera& c, const Vec3f& p) {
  const auto px = c.project(p.cast<double>());
  return px && px->x() >= 0.5 && px->y() >= 0.5 && px->x() <= c.width - 0.5 && px->y() <= c.height - 0.5;
}

const ViewSample* sample_of(const VertexViews& views, std::size_t v, std::uint32_t j) {
  for (const ViewSample& s : views.of(v))
    if (s.view == j) return &s;
  return nullptr;
}

// Four cameras on the z > 0 side of a unit sphere: the far side is unseen.
std::vector<Camera> front_cameras() {
  return {camera_at({0, 0, 4}), camera_at({3, 0, 2.5}), camera_at({-3, 0.5, 2.5}), camera_at({0, 3, 2.5})};
}

TEST(VertexViews, ConvexSphereMatchesAnIndependentComputation) {
  const TriMesh m = sphere(1.f, 3);
  const std::vector<Camera> cams = front_cameras();
  const VertexViewsOptions options;
  const VertexViews views = compute_vertex_views(m, cams);
  ASSERT_EQ(views.num_vertices(), m.num_vertices());
  ASSERT_EQ(views.offsets.size(), m.num_vertices() + 1);
  ASSERT_EQ(views.samples.size(), views.offsets.back());
  std::size_t expected_unseen = 0, checked = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    // A convex body occludes nothing that faces the camera: a view sees
    // the vertex iff the weight passes and the vertex projects inside.
    double best_w = -1;
    std::uint32_t best_j = 0;
    bool any = false;
    for (std::uint32_t j = 0; j < cams.size(); ++j) {
      const double w = omega(m, v, cams[j]);
      const ViewSample* s = sample_of(views, v, j);
      if (std::abs(w - options.min_foreshortening) < 1e-4) continue;  // on the threshold: either
      const bool expected = w > options.min_foreshortening && projects_inside(cams[j], m.positions[v]);
      ASSERT_EQ(s != nullptr, expected) << "vertex " << v << " view " << j << " omega " << w;
      if (!s) continue;
      ++checked;
      any = true;
      EXPECT_NEAR(s->weight, w, 1e-5);
      const Eigen::Vector2d px = *cams[j].project(m.positions[v].cast<double>());
      EXPECT_NEAR(s->pixel.x(), px.x(), 1e-3);
      EXPECT_NEAR(s->pixel.y(), px.y(), 1e-3);
      if (w > best_w) best_w = w, best_j = j;
    }
    // Samples in increasing view order.
    for (std::size_t k = views.offsets[v] + 1; k < views.offsets[v + 1]; ++k)
      EXPECT_LT(views.samples[k - 1].view, views.samples[k].view);
    if (!any) {
      ++expected_unseen;
      EXPECT_FALSE(views.seen(v));
      EXPECT_EQ(views.pixel_size[v], 0.f);
      continue;
    }
    ASSERT_TRUE(views.seen(v));
    EXPECT_EQ(views.best_sample(v).view, best_j) << "vertex " << v;
    // pixel_size = depth / f in the best view.
    const Camera& c = cams[best_j];
    EXPECT_NEAR(views.pixel_size[v], c.world_to_camera(m.positions[v].cast<double>()).z() / c.fx, 1e-6);
  }
  EXPECT_GT(checked, 600u);
  EXPECT_EQ(views.num_unseen(), expected_unseen);
  EXPECT_GT(expected_unseen, m.num_vertices() / 4);  // the back half, roughly
  // The vertex facing straight away from every camera.
  std::size_t back = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    if (m.positions[v].z() < m.positions[back].z()) back = v;
  EXPECT_FALSE(views.seen(back));
  // The one facing the first camera: seen by it, and it is the best.
  std::size_t front = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    if (m.positions[v].z() > m.positions[front].z()) front = v;
  ASSERT_TRUE(views.seen(front));
  EXPECT_EQ(views.best_sample(front).view, 0u);
  EXPECT_NEAR(views.best_sample(front).weight, 1.0, 1e-3);
}

TEST(VertexViews, MinForeshorteningDropsGrazingViews) {
  const TriMesh m = sphere(1.f, 2);
  const std::vector<Camera> cams = front_cameras();
  VertexViewsOptions strict;
  strict.min_foreshortening = 0.6;
  const VertexViews loose = compute_vertex_views(m, cams), tight = compute_vertex_views(m, cams, {}, strict);
  EXPECT_LT(tight.samples.size(), loose.samples.size());
  for (const ViewSample& s : tight.samples) EXPECT_GE(s.weight, 0.6f);
  bool some_below = false;
  for (const ViewSample& s : loose.samples) some_below |= s.weight < 0.6f;
  EXPECT_TRUE(some_below);
}

TEST(VertexViews, TheMeshOccludesItself) {
  // A small sphere behind a big box, seen along z from both sides.
  const TriMesh small = sphere(0.3f, 3, Vec3f(0, 0, -2.5f));
  TriMesh both = make_box_mesh(Vec3f(-1, -1, -1), Vec3f(1, 1, 1));
  both.append(small);
  both.compute_vertex_normals();
  const std::size_t offset = 8;  // the box's vertices come first
  const std::vector<Camera> cams = {camera_at({0, 0, 6}), camera_at({0, 0, -9})};
  const VertexViews alone = compute_vertex_views(small, cams);
  const VertexViews views = compute_vertex_views(both, cams);
  std::size_t facing_front = 0, hidden = 0, facing_back = 0, seen_from_back = 0;
  for (std::size_t v = 0; v < small.num_vertices(); ++v) {
    const Vec3f n = small.normals[v];
    if (n.z() > 0.3f) {
      ++facing_front;
      // Without the box camera 0 sees it; with it, nothing does.
      EXPECT_NE(sample_of(alone, v, 0), nullptr) << v;
      if (!sample_of(views, offset + v, 0)) ++hidden;
      EXPECT_FALSE(views.seen(offset + v)) << v;
    }
    if (n.z() < -0.3f) {
      ++facing_back;
      if (sample_of(views, offset + v, 1)) ++seen_from_back;
      EXPECT_EQ(sample_of(views, offset + v, 0), nullptr);
    }
  }
  EXPECT_GT(facing_front, 100u);
  EXPECT_EQ(hidden, facing_front);
  EXPECT_EQ(seen_from_back, facing_back);
  // The box's front corners are seen by camera 0 (it occludes, it is not
  // occluded).
  for (std::size_t v = 0; v < 8; ++v)
    if (both.positions[v].z() > 0) {
      EXPECT_NE(sample_of(views, v, 0), nullptr) << v;
    }
}

TEST(VertexViews, MasksExcludeHairVerticesOutsideThem) {
  TriMesh m = sphere(1.f, 3);
  m.hair_mask.resize(m.num_vertices());
  for (std::size_t v = 0; v < m.num_vertices(); ++v) m.hair_mask[v] = m.positions[v].y() > 0 ? 1.f : 0.f;
  const std::vector<Camera> cams = {camera_at({0, 0, 4}), camera_at({4, 0, 0})};
  // View 0: hair only in the left half of the image; view 1: no mask.
  Image left(cams[0].width, cams[0].height, 1, 0.f);
  for (int y = 0; y < left.height; ++y)
    for (int x = 0; x < left.width / 2; ++x) left.at(x, y) = 1.f;
  const std::vector<const Image*> masks = {&left, nullptr};
  const VertexViews plain = compute_vertex_views(m, cams);
  const VertexViews masked = compute_vertex_views(m, cams, masks);
  std::size_t dropped = 0, kept = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v) {
    // View 1 is unmasked: unchanged.
    EXPECT_EQ(sample_of(plain, v, 1) != nullptr, sample_of(masked, v, 1) != nullptr);
    const ViewSample* s = sample_of(plain, v, 0);
    if (!s) {
      EXPECT_EQ(sample_of(masked, v, 0), nullptr);
      continue;
    }
    const int px = int(s->pixel.x());  // the nearest pixel's column, as in_mask takes it
    if (std::abs(s->pixel.x() - left.width / 2.f) < 0.6f) continue;  // on the mask's edge
    const bool expected = m.hair_mask[v] < 0.5f || px < left.width / 2;
    EXPECT_EQ(sample_of(masked, v, 0) != nullptr, expected) << v;
    if (!expected) ++dropped;
    if (expected && m.hair_mask[v] < 0.5f && px >= left.width / 2) ++kept;
  }
  EXPECT_GT(dropped, 30u);  // hair on the right of view 0
  EXPECT_GT(kept, 30u);     // not-hair on the right of view 0: masks ignored
}

TEST(VertexViews, PixelSizeScalesWithDistance) {
  const TriMesh m = sphere(1.f, 2);
  const VertexViews near = compute_vertex_views(m, std::vector<Camera>{camera_at({0, 0, 4})});
  const VertexViews far = compute_vertex_views(m, std::vector<Camera>{camera_at({0, 0, 8})});
  std::size_t front = 0;
  for (std::size_t v = 0; v < m.num_vertices(); ++v)
    if (m.positions[v].z() > m.positions[front].z()) front = v;
  // depth 3 and 7, f = 60 / tan(20 deg).
  const double f = 60.0 / std::tan(20.0 * M_PI / 180.0);
  EXPECT_NEAR(near.pixel_size[front], 3.0 / f, 1e-5);
  EXPECT_NEAR(far.pixel_size[front], 7.0 / f, 1e-5);
}

TEST(VertexViews, RefusesBadInput) {
  const TriMesh m = sphere(1.f, 1);
  const std::vector<Camera> cams = front_cameras();
  TriMesh no_normals = m;
  no_normals.normals.clear();
  EXPECT_THROW(compute_vertex_views(no_normals, cams), InvalidArgument);
  TriMesh no_faces = m;
  no_faces.faces.clear();
  EXPECT_THROW(compute_vertex_views(no_faces, cams), InvalidData);
  TriMesh bad_face = m;
  bad_face.faces[0][0] = 100000;
  EXPECT_THROW(compute_vertex_views(bad_face, cams), InvalidData);
  EXPECT_THROW(compute_vertex_views(m, std::span<const Camera>{}), InvalidArgument);
  EXPECT_THROW(compute_vertex_views(m, std::vector<Camera>(kMaxVertexViews + 1, cams[0])), InvalidArgument);
  std::vector<Camera> broken = cams;
  broken[2].fx = 0;
  EXPECT_THROW(compute_vertex_views(m, broken), InvalidArgument);
  const Image good(cams[0].width, cams[0].height, 1, 1.f), small(10, 10, 1, 1.f),
      rgb(cams[0].width, cams[0].height, 3, 1.f);
  EXPECT_THROW(compute_vertex_views(m, cams, std::vector<const Image*>{&good}), InvalidArgument);
  EXPECT_THROW(compute_vertex_views(m, cams, std::vector<const Image*>{&good, &small, nullptr, nullptr}),
               InvalidArgument);
  EXPECT_THROW(compute_vertex_views(m, cams, std::vector<const Image*>{&rgb, nullptr, nullptr, nullptr}),
               InvalidArgument);
  EXPECT_NO_THROW(compute_vertex_views(m, cams, std::vector<const Image*>{&good, nullptr, nullptr, &good}));
  VertexViewsOptions bad;
  bad.visibility_offset = -1;
  EXPECT_THROW(compute_vertex_views(m, cams, {}, bad), InvalidArgument);
  bad = {};
  bad.min_foreshortening = std::nan("");
  EXPECT_THROW(compute_vertex_views(m, cams, {}, bad), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
