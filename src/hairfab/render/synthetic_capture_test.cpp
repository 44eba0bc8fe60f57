#include "hairfab/render/synthetic_capture.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/render/capture_rig.h"
#include "hairfab/render/capture_studio.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

constexpr float kRadius = 0.05f;  // cm: a few pixels wide at the test resolution

// A few straight strands across the front of a small box (cm, +y up, +z front).
Strands straight_strands() {
  Strands s;
  s.unit = LengthUnit::kCentimeter;
  const Vec3f diagonal = Vec3f(1, 1, 0).normalized();
  for (int k = 0; k < 5; ++k) {
    const Vec3f start(-4.f + 0.8f * k, -4.f + 0.3f * k, 0.5f * k);
    std::vector<Vec3f> points;
    for (int i = 0; i < 6; ++i) points.push_back(start + 1.6f * i * diagonal);
    s.add_strand(points);
  }
  // One vertical and one horizontal strand.
  s.add_strand(std::vector<Vec3f>{{3, -3, -1}, {3, 0, -1}, {3, 3, -1}});
  s.add_strand(std::vector<Vec3f>{{-3, 3.5, -2}, {0, 3.5, -2}, {3, 3.5, -2}});
  return s;
}

HairScene make_scene(const Strands& strands, const TriMesh* head = nullptr) {
  HairSceneOptions o;
  o.radius = kRadius;
  return HairScene(strands, head, o);
}

Scene make_rig(const HairScene& scene, CaptureRig rig = CaptureRig::kRing8, int w = 96,
               int h = 64) {
  CaptureRigOptions o;
  o.width = w;
  o.height = h;
  const auto [lo, hi] = scene.bounds();
  return make_capture_rig(rig, lo.cast<double>(), hi.cast<double>(), o);
}

SyntheticCaptureOptions ground_truth_only() {
  SyntheticCaptureOptions o;
  o.render_images = false;
  return o;
}

// Distance from p to the nearest fibre axis, and the closest axis point.
double distance_to_axes(const Strands& strands, const Eigen::Vector3d& p,
                        Eigen::Vector3d* closest = nullptr, std::size_t* strand = nullptr) {
  double best = 1e30;
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Eigen::Vector3d a = pts[i].cast<double>(), b = pts[i + 1].cast<double>();
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const Eigen::Vector3d q = a + t * (b - a);
      if ((p - q).norm() < best) {
        best = (p - q).norm();
        if (closest) *closest = q;
        if (strand) *strand = s;
      }
    }
  }
  return best;
}

TEST(SyntheticCapture, DepthUnprojectsOntoTheFibreSurface) {
  const Strands strands = straight_strands();
  const HairScene scene = make_scene(strands);
  const Scene rig = make_rig(scene);
  int checked = 0;
  for (std::size_t v = 0; v < rig.views.size(); ++v) {
    const Camera& camera = rig.views[v].camera;
    const SyntheticView view = render_synthetic_view(scene, camera, ground_truth_only(), v);
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        const float depth = view.depth.at(x, y);
        EXPECT_EQ(view.mask.at(x, y), depth > 0 ? 1.f : 0.f);
        EXPECT_EQ(view.orientation.at(x, y, 2), view.mask.at(x, y));
        if (!(depth > 0)) {
          EXPECT_EQ(view.normal.at(x, y, 0), 0.f);
          continue;
        }
        const Eigen::Vector3d p = camera.unproject({x + 0.5, y + 0.5}, depth);
        Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
        EXPECT_NEAR(distance_to_axes(strands, p, &axis_point), kRadius, 2e-3);
        // The normal: unit, radial, facing the camera.
        const Eigen::Vector3d n(view.normal.at(x, y, 0), view.normal.at(x, y, 1),
                                view.normal.at(x, y, 2));
        EXPECT_NEAR(n.norm(), 1.0, 1e-4);
        EXPECT_GT(n.dot((p - axis_point).normalized()), 0.98);
        EXPECT_LT(n.dot(camera.ray_direction({x + 0.5, y + 0.5})), 0.0);
        const float confidence = view.orientation.at(x, y, 1);
        EXPECT_GE(confidence, 0.f);
        EXPECT_LE(confidence, 1.f + 1e-5f);
        ++checked;
      }
  }
  EXPECT_GT(checked, 200);
}

TEST(SyntheticCapture, OrientationIsTheProjectedStrandDirection) {
  const Strands strands = straight_strands();
  const HairScene scene = make_scene(strands);
  const Scene rig = make_rig(scene, CaptureRig::kTPose32);
  int checked = 0;
  for (std::size_t v = 0; v < rig.views.size(); ++v) {
    const Camera& camera = rig.views[v].camera;
    const SyntheticView view = render_synthetic_view(scene, camera, ground_truth_only(), v);
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        if (view.mask.at(x, y) == 0.f) continue;
        const Eigen::Vector3d p = camera.unproject({x + 0.5, y + 0.5}, view.depth.at(x, y));
        std::size_t s = 0;
        distance_to_axes(strands, p, nullptr, &s);
        // A straight strand projects to a straight line: the angle of the
        // line through its projected end points (pixels, y down).
        const auto pts = strands.strand(s);
        const auto a = camera.project(pts.front().cast<double>());
        const auto b = camera.project(pts.back().cast<double>());
        ASSERT_TRUE(a && b);
        double expected = std::atan2(-(b->y() - a->y()), b->x() - a->x());
        if (expected < 0) expected += M_PI;
        if (expected >= M_PI) expected -= M_PI;
        double error = std::abs(view.orientation.at(x, y, 0) - expected);
        error = std::min(error, M_PI - error);  // undirected
        // The line through the end points is the one through the hit's axis
        // point; the hit is a radius off the axis (a fraction of a pixel).
        EXPECT_LT(error, 0.02) << "view " << v << " pixel " << x << "," << y;
        ++checked;
      }
  }
  EXPECT_GT(checked, 1000);
}

TEST(SyntheticCapture, OrientationConvention) {
  // The front camera of ring8 looks along -z, image right = +x, up = +y.
  const Camera camera = Camera::look_at({0, 0, 50}, {0, 0, 0}, {0, 1, 0}, 30, 64, 48);
  const auto angle = [&](Eigen::Vector3d t) {
    return *projected_orientation(camera, Eigen::Vector3d::Zero(), t.normalized());
  };
  EXPECT_NEAR(angle({1, 0, 0}), 0.0, 1e-6);
  EXPECT_NEAR(angle({-1, 0, 0}), 0.0, 1e-6);  // undirected
  EXPECT_NEAR(angle({0, 1, 0}), M_PI / 2, 1e-6);
  EXPECT_NEAR(angle({0, -1, 0}), M_PI / 2, 1e-6);
  EXPECT_NEAR(angle({1, 1, 0}), M_PI / 4, 1e-6);   // lower left -> upper right
  EXPECT_NEAR(angle({1, -1, 0}), 3 * M_PI / 4, 1e-6);
  EXPECT_FALSE(projected_orientation(camera, Eigen::Vector3d::Zero(), {0, 0, 1}));
  EXPECT_FALSE(projected_orientation(camera, {0, 0, 60}, {1, 0, 0}));  // behind
}

TEST(SyntheticCapture, TheHeadOccludesAndIsNotInTheDepth) {
  const Strands strands = straight_strands();
  // A big quad in front of everything, seen by the front camera (+z).
  TriMesh wall;
  wall.positions = {{-20, -20, 3}, {20, -20, 3}, {20, 20, 3}, {-20, 20, 3}};
  wall.faces = {Face{0, 1, 2}, Face{0, 2, 3}};
  const HairScene with_wall = make_scene(strands, &wall);
  const HairScene hair_only = make_scene(strands);
  const Scene rig = make_rig(hair_only);
  const SyntheticView front = render_synthetic_view(with_wall, rig.views[0].camera,
                                                    ground_truth_only());
  const SyntheticView back = render_synthetic_view(with_wall, rig.views[2].camera,
                                                   ground_truth_only(), 2);
  const SyntheticView back_alone = render_synthetic_view(hair_only, rig.views[2].camera,
                                                         ground_truth_only(), 2);
  float front_sum = 0, back_sum = 0, back_alone_sum = 0;
  for (float m : front.mask.data) front_sum += m;
  for (float m : back.mask.data) back_sum += m;
  for (float m : back_alone.mask.data) back_alone_sum += m;
  EXPECT_EQ(front_sum, 0.f);  // the wall hides all hair; its depth is not written
  for (float d : front.depth.data) EXPECT_EQ(d, 0.f);
  EXPECT_GT(back_sum, 50.f);  // from behind the wall is behind the hair
  EXPECT_EQ(back_sum, back_alone_sum);
}

TEST(SyntheticCapture, PhotographsAndTheWholeRig) {
  const Strands strands = straight_strands();
  const HairScene scene = make_scene(strands);
  const Scene rig = make_rig(scene, CaptureRig::kRing8, 32, 24);
  SyntheticCaptureOptions o;
  o.render.samples_per_pixel = 1;
  std::vector<std::size_t> order;
  render_synthetic_capture(scene, rig, o, [&](std::size_t i, const SyntheticView& view) {
    order.push_back(i);
    EXPECT_EQ(view.color.width, 32);
    EXPECT_EQ(view.color.height, 24);
    EXPECT_EQ(view.color.channels, 3);
    EXPECT_EQ(view.hair_coverage.channels, 1);
    float coverage = 0, mask = 0;
    for (float c : view.hair_coverage.data) coverage += c;
    for (float m : view.mask.data) mask += m;
    EXPECT_GT(coverage, 0.f);
    EXPECT_GT(mask, 0.f);
    for (float c : view.color.data) EXPECT_TRUE(std::isfinite(c));
  });
  ASSERT_EQ(order.size(), 8u);
  for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
}

TEST(SyntheticCapture, BadInput) {
  const Strands strands = straight_strands();
  const HairScene scene = make_scene(strands);
  Camera camera = make_rig(scene).views[0].camera;
  SyntheticCaptureOptions o;
  o.render.samples_per_pixel = 0;
  EXPECT_THROW(render_synthetic_view(scene, camera, o), InvalidArgument);
  Camera radial = camera;
  radial.model = CameraModel::kSimpleRadial;
  radial.k1 = 0.1;
  EXPECT_THROW(render_synthetic_view(scene, radial, ground_truth_only()), InvalidArgument);
  camera.width = 0;
  EXPECT_THROW(render_synthetic_view(scene, camera, ground_truth_only()), InvalidArgument);
  EXPECT_THROW(render_synthetic_capture(scene, Scene{}, ground_truth_only(),
                                        [](std::size_t, const SyntheticView&) {}),
               InvalidArgument);
}


// --- The studio: fixed light and textured backdrop (issue 12). ---

float luminance(const Image& im, int x, int y) {
  return (im.at(x, y, 0) + im.at(x, y, 1) + im.at(x, y, 2)) / 3.f;
}
// Mean colour of a 3x3 patch about the pixel that p projects to.
Eigen::Vector3f patch_mean(const Image& im, const Camera& camera, const Eigen::Vector3d& p) {
  const Eigen::Vector2d px = camera.project(p).value();
  const int cx = int(std::floor(px.x())), cy = int(std::floor(px.y()));
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      for (int c = 0; c < 3; ++c) sum[c] += im.at(cx + dx, cy + dy, c);
  return sum / 9.f;
}

TEST(CaptureStudio, FixedAreaLightGivesItsIrradianceAtTheCentre) {
  // Monte Carlo over the disc of I cos / r^2 at the centre, facing the light: pi x strength.
  const FixedAreaLight light =
      FixedAreaLight::place(Eigen::Vector3f(1, 2, 3), 2.f, 30.f, 40.f, 8.f, 25.f, 1.5f);
  const Eigen::Vector3f centre(1, 2, 3), n = (light.centre - centre).normalized();
  double sum = 0;
  const int k = 200;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const Eigen::Vector3f q = light.sample((i + 0.5) / k, (j + 0.5) / k);
      const Eigen::Vector3f d = q - centre;
      sum += light.intensity * n.dot(d.normalized()) / d.squaredNorm();
    }
  EXPECT_NEAR(sum / (k * k), M_PI * 1.5, 1e-3 * M_PI * 1.5);
  // Every sample lies on the disc: distance 16 from the centre's plane foot, within tan(25) x 16.
  const Eigen::Vector3f q = light.sample(0.99, 0.3);
  EXPECT_NEAR((q - centre).dot(n), 16.f, 1e-3f);
  EXPECT_LE((q - light.centre).norm(), 16.f * std::tan(25.f * float(M_PI) / 180.f) * 1.0001f);
}

TEST(CaptureStudio, TextureIsDeterministicAndNotFlat) {
  double mean = 0, mean2 = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p(0.37f * i, 0.11f * i, -0.23f * i);
    const Rgb a = texture_color(p, 1.f, 4, 7, 0.f, 1.f);
    EXPECT_EQ(a, texture_color(p, 1.f, 4, 7, 0.f, 1.f));
    ASSERT_TRUE((a.array() >= 0.f).all() && (a.array() <= 1.f).all());
    mean += a[0];
    mean2 += a[0] * a[0];
  }
  mean /= n;
  EXPECT_GT(mean2 / n - mean * mean, 0.02);  // standard deviation > 0.14
  // Continuous: a small step changes it a little; another seed is another field.
  const Eigen::Vector3f p(0.3f, 0.4f, 0.5f);
  EXPECT_NEAR(texture_value(p, 1.f, 4, 3), texture_value(p + Eigen::Vector3f(1e-4f, 0, 0), 1.f, 4, 3),
              1e-2f);
  EXPECT_NE(texture_value(p, 1.f, 4, 3), texture_value(p, 1.f, 4, 4));
}

// A faceted sphere seen from the front and the left of a ring8 rig: the same
// head point has the same radiance in both views under the fixed light
// (Lambertian, a light fixed in the world), not under the flash (which moves
// with the camera and meets the point at other angles).
TEST(CaptureStudio, FixedLightIsTheSameInEveryView) {
  Strands none;
  none.unit = LengthUnit::kCentimeter;
  const TriMesh head = testing::make_icosphere(3.f, 4);
  const HairScene scene = make_scene(none, &head);
  const Scene rig = make_rig(scene, CaptureRig::kRing8, 96, 72);
  const Camera& a = rig.views[0].camera;
  const Camera& b = rig.views[1].camera;
  const Eigen::Vector3d da = a.center().normalized(), db = b.center().normalized();
  ASSERT_LT(da.dot(db), 0.5);  // well apart
  const Eigen::Vector3d p = 3.0 * (0.6 * da + 0.4 * db).normalized();
  auto shades = [&](CaptureLight light) {
    SyntheticCaptureOptions o;
    o.light = light;
    o.render.samples_per_pixel = 32;  // the area light's noise well below the tolerance
    const Eigen::Vector3f ca = patch_mean(render_synthetic_view(scene, a, o, 0).color, a, p);
    const Eigen::Vector3f cb = patch_mean(render_synthetic_view(scene, b, o, 1).color, b, p);
    EXPECT_GT(ca.minCoeff(), 0.02f);
    return std::pair{ca, cb};
  };
  const auto [fa, fb] = shades(CaptureLight::kFixed);
  EXPECT_LT((fa - fb).norm() / fa.norm(), 0.04) << fa.transpose() << " vs " << fb.transpose();
  const auto [la, lb] = shades(CaptureLight::kFlash);
  EXPECT_GT((la - lb).norm() / la.norm(), 0.15) << la.transpose() << " vs " << lb.transpose();
}

TEST(CaptureStudio, TexturedBackdropKeepsTheTruthAndBelongsToTheWorld) {
  const Strands strands = straight_strands();
  const TriMesh head = testing::make_icosphere(1.5f, 3);
  const HairScene scene = make_scene(strands, &head);
  const Scene rig = make_rig(scene);
  SyntheticCaptureOptions plain;
  plain.render.samples_per_pixel = 1;  // the pixel-centre ray: comparable to the truth's
  SyntheticCaptureOptions textured = plain;
  textured.backdrop = CaptureBackdrop::kTextured;
  const auto [lo, hi] = scene.bounds();
  const StudioTexture t = StudioTexture::place(0.5f * (lo + hi), 0.5f * (hi - lo).norm(),
                                               textured.backdrop_radius, textured.render.seed);
  int backdrop = 0, hair = 0, head_pixels = 0, head_changed = 0;
  for (std::size_t v : {std::size_t(0), std::size_t(5)}) {
    const Camera& camera = rig.views[v].camera;
    const SyntheticView p = render_synthetic_view(scene, camera, plain, v);
    const SyntheticView q = render_synthetic_view(scene, camera, textured, v);
    EXPECT_EQ(p.mask.data, q.mask.data);
    EXPECT_EQ(p.depth.data, q.depth.data);
    EXPECT_EQ(p.normal.data, q.normal.data);
    EXPECT_EQ(p.orientation.data, q.orientation.data);
    EXPECT_EQ(p.hair_coverage.data, q.hair_coverage.data);
    double mean = 0, mean2 = 0;
    int n = 0;
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        const Eigen::Vector3f eye = camera.center().cast<float>();
        const Eigen::Vector3f ray = camera.ray_direction({x + 0.5, y + 0.5}).cast<float>();
        const auto hit = scene.intersect(eye, ray);
        const Eigen::Vector3f pc(p.color.at(x, y, 0), p.color.at(x, y, 1), p.color.at(x, y, 2));
        const Eigen::Vector3f qc(q.color.at(x, y, 0), q.color.at(x, y, 1), q.color.at(x, y, 2));
        if (!hit) {
          // The backdrop's radiance at the world point the ray meets.
          const auto b = t.backdrop_hit(eye, ray);
          ASSERT_TRUE(b);
          EXPECT_LT((qc - textured.render.exposure * t.backdrop_radiance(*b)).norm(), 1e-5f);
          EXPECT_EQ(pc, plain.render.background);
          const float l = luminance(q.color, x, y);
          mean += l;
          mean2 += l * l;
          ++n;
          ++backdrop;
        } else if (hit->kind == HairHitKind::kStrand) {
          EXPECT_EQ(pc, qc);  // the hair's shading does not change
          ++hair;
        } else {
          ++head_pixels;
          head_changed += (pc - qc).norm() > 1e-3f;
        }
      }
    ASSERT_GT(n, 100);
    mean /= n;
    EXPECT_GT(mean2 / n - mean * mean, 0.003) << "view " << v;  // not flat
  }
  EXPECT_GT(hair, 50);
  EXPECT_GT(head_pixels, 50);
  EXPECT_GT(head_changed, head_pixels / 2);  // the head is textured
  EXPECT_GT(backdrop, 1000);
}

TEST(CaptureStudio, DeterministicPerSeed) {
  const Strands strands = straight_strands();
  const TriMesh head = testing::make_icosphere(1.5f, 3);
  const HairScene scene = make_scene(strands, &head);
  const Scene rig = make_rig(scene, CaptureRig::kRing8, 48, 32);
  SyntheticCaptureOptions o;
  o.render.samples_per_pixel = 2;
  o.light = CaptureLight::kFixed;
  o.backdrop = CaptureBackdrop::kTextured;
  const Camera& camera = rig.views[2].camera;
  const SyntheticView a = render_synthetic_view(scene, camera, o, 2);
  const SyntheticView b = render_synthetic_view(scene, camera, o, 2);
  EXPECT_EQ(a.color.data, b.color.data);
  for (float c : a.color.data) ASSERT_TRUE(std::isfinite(c));
  o.render.seed += 1;
  const SyntheticView c = render_synthetic_view(scene, camera, o, 2);
  EXPECT_NE(a.color.data, c.color.data);
  EXPECT_EQ(a.mask.data, c.mask.data);
}

TEST(CaptureStudio, BadInput) {
  const Strands strands = straight_strands();
  const HairScene scene = make_scene(strands);
  const Scene rig = make_rig(scene, CaptureRig::kRing8, 32, 24);
  SyntheticCaptureOptions o;
  o.light = CaptureLight::kFixed;
  o.render.integrator = HairIntegrator::kPath;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.render.integrator = HairIntegrator::kDual;
  o.backdrop = CaptureBackdrop::kTextured;
  o.backdrop_radius = 1.5f;  // the cameras are farther
  try {
    render_synthetic_capture(scene, rig, o, [](std::size_t, const SyntheticView&) {});
    ADD_FAILURE() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("backdrop_radius"), std::string::npos) << e.what();
  }
  o.backdrop_radius = 0.5f;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.backdrop_radius = 12.f;
  o.fixed_light.angular_radius_deg = 0.f;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o.fixed_light.angular_radius_deg = NAN;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
