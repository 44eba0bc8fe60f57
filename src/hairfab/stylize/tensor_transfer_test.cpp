// Orientation tensor back-projection and combination (eqs. 5-7).
#include "hairfab/stylize/tensor_transfer.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hairfab/orient/structure_tensor.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// An n x n grid in the z = 0 plane, side `size`, centred, faces counter-
// clockwise from +z; then rotated and moved.
TriMesh make_plane(int n, float size, const Eigen::Matrix3f& rotation = Eigen::Matrix3f::Identity(),
                   const Vec3f& offset = Vec3f::Zero()) {
  return testing::transformed(testing::make_centred_grid_mesh(n, size), rotation, offset);
}

// What camera sees of the plane (point p0, normal n) painted with stripes
// 0.5 + 0.4 sin(2 pi <k, x - p0> / period): each pixel's ray hits the plane.
Image render_stripes(const Camera& camera, const Vec3d& p0, const Vec3d& n, const Vec3d& k, double period) {
  Image image(camera.width, camera.height, 1);
  const Vec3d c = camera.center();
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Vec3d d = camera.ray_direction({x + 0.5, y + 0.5});
      const double t = (p0 - c).dot(n) / d.dot(n);
      const Vec3d hit = c + t * d;
      image.at(x, y) = float(0.5 + 0.4 * std::sin(2 * kPi * k.dot(hit - p0) / period));
    }
  return image;
}

// Every view that sees each vertex from the front, its pixel at least
// `margin` px inside the image; best = the largest omega.
VertexViews views_for(const TriMesh& mesh, const std::vector<Camera>& cameras, double margin = 12) {
  VertexViews views;
  views.offsets.push_back(0);
  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3d p = mesh.positions[v].cast<double>(), n = mesh.normals[v].cast<double>();
    std::int32_t best = -1;
    float best_w = 0;
    for (std::size_t j = 0; j < cameras.size(); ++j) {
      const auto px = cameras[j].project(p);
      const double w = n.dot((cameras[j].center() - p).normalized());
      if (!px || w <= 0 || px->x() < margin || px->y() < margin || px->x() > cameras[j].width - margin ||
          px->y() > cameras[j].height - margin)
        continue;
      if (w > best_w) best_w = float(w), best = std::int32_t(views.samples.size());
      views.samples.push_back({std::uint32_t(j), float(w), px->cast<float>()});
    }
    views.offsets.push_back(std::uint32_t(views.samples.size()));
    views.best.push_back(best);
    views.pixel_size.push_back(best >= 0 ? 0.01f : 0.f);
  }
  return views;
}

double line_angle_deg(const Vec3d& a, const Vec3d& b) {
  const double c = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return std::acos(c) * 180 / kPi;
}

struct Scene {
  TriMesh mesh;
  Vec3d p0, n, k;  // plane point, normal, stripe gradient direction (unit, in the plane)
};

// A plane tilted by `tilt_deg` about x with stripes whose gradient is at
// `stripe_deg` from the plane's x axis.
Scene tilted_scene(double tilt_deg, double stripe_deg) {
  const Eigen::Matrix3f r = Eigen::AngleAxisf(float(tilt_deg * kPi / 180), Vec3f::UnitX()).toRotationMatrix();
  Scene s;
  s.mesh = make_plane(21, 1.f, r);
  s.p0 = Vec3d::Zero();
  s.n = (r * Vec3f::UnitZ()).cast<double>();
  const double a = stripe_deg * kPi / 180;
  s.k = (r.cast<double>() * Vec3d(std::cos(a), std::sin(a), 0)).normalized();
  return s;
}

// Max over seen vertices of the angle between the transferred tangent and
// the true stripe direction n x k; also checks the tensor's own shape.
double max_tangent_error(const Scene& s, const std::vector<VertexTensor>& t, const VertexViews& views,
                         std::size_t* known = nullptr) {
  double worst = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < t.size(); ++v) {
    if (!views.seen(v)) {
      EXPECT_FALSE(t[v].known()) << v;
      continue;
    }
    EXPECT_TRUE(t[v].known()) << v;
    if (!t[v].known()) continue;
    ++count;
    const Vec3d g = t[v].gradient.cast<double>(), tan = t[v].tangent.cast<double>();
    EXPECT_NEAR(g.norm(), 1, 1e-5);
    EXPECT_NEAR(tan.norm(), 1, 1e-5);
    EXPECT_NEAR(g.dot(s.n), 0, 1e-5);
    EXPECT_NEAR(g.dot(tan), 0, 1e-5);
    EXPECT_GE(t[v].gradient_magnitude, t[v].tangent_magnitude);
    worst = std::max(worst, line_angle_deg(tan, s.n.cross(s.k)));
  }
  if (known) *known = count;
  return worst;
}

TEST(TensorTransfer, FrontalPlaneRecoversTheStripeDirection) {
  const Scene s = tilted_scene(0, 30);
  const std::vector<Camera> cams = {Camera::look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 40, 256, 256)};
  const std::vector<Image> tensors = {structure_tensor(render_stripes(cams[0], s.p0, s.n, s.k, 0.1))};
  const VertexViews views = views_for(s.mesh, cams);
  const auto t = transfer_tensors(s.mesh, cams, tensors, views);
  std::size_t known = 0;
  EXPECT_LT(max_tangent_error(s, t, views, &known), 1.5);
  EXPECT_GT(known, 300u);
}

TEST(TensorTransfer, TiltedPlaneOffAxisPerspectiveNeedsTheJacobian) {
  const Scene s = tilted_scene(50, 35);
  const std::vector<Camera> cams = {Camera::look_at({0.7, -0.2, 1.4}, {0.1, 0.1, 0}, {0, 1, 0}, 70, 384, 384)};
  const Image tensor = structure_tensor(render_stripes(cams[0], s.p0, s.n, s.k, 0.15));
  const std::vector<Image> tensors = {tensor};
  const VertexViews views = views_for(s.mesh, cams);
  const auto t = transfer_tensors(s.mesh, cams, tensors, views);
  std::size_t known = 0;
  EXPECT_LT(max_tangent_error(s, t, views, &known), 2.0);
  EXPECT_GT(known, 300u);

  // The setup is one where the Jacobian matters: lifting the image tangent
  // as a 3D vector of the camera frame and projecting it onto the tangent
  // plane (what one would do without J) is off by several degrees.
  double naive_worst = 0;
  for (std::size_t v = 0; v < s.mesh.num_vertices(); ++v) {
    if (!views.seen(v)) continue;
    const ViewSample& vs = views.best_sample(v);
    const LocalOrientation o = orientation_at(tensor, vs.pixel.x() - 0.5f, vs.pixel.y() - 0.5f);
    Vec3d lifted = cams[0].rotation.transpose() * Vec3d(o.tangent.x(), o.tangent.y(), 0);
    lifted -= lifted.dot(s.n) * s.n;
    naive_worst = std::max(naive_worst, line_angle_deg(lifted, s.n.cross(s.k)));
  }
  EXPECT_GT(naive_worst, 6.0);
}

TEST(TensorTransfer, OppositeGradientSignsDoNotCancel) {
  // The second camera is the first rolled by 180 degrees: its pixel axes are
  // reversed, the image tensor is the same, so the eigenvector that
  // local_orientation picks pulls back to the opposite world direction.
  const Scene s = tilted_scene(20, 60);
  const std::vector<Camera> cams = {Camera::look_at({0.1, -0.3, 2}, {0, 0, 0}, {0, 1, 0}, 40, 256, 256),
                                    Camera::look_at({0.1, -0.3, 2}, {0, 0, 0}, {0, -1, 0}, 40, 256, 256)};
  const std::vector<Image> tensors = {structure_tensor(render_stripes(cams[0], s.p0, s.n, s.k, 0.1)),
                                      structure_tensor(render_stripes(cams[1], s.p0, s.n, s.k, 0.1))};
  const VertexViews both = views_for(s.mesh, cams);
  // Each view alone.
  auto only = [&](std::uint32_t j) {
    VertexViews one;
    one.offsets.push_back(0);
    for (std::size_t v = 0; v < s.mesh.num_vertices(); ++v) {
      std::int32_t best = -1;
      for (const ViewSample& x : both.of(v))
        if (x.view == j) best = std::int32_t(one.samples.size()), one.samples.push_back(x);
      one.offsets.push_back(std::uint32_t(one.samples.size()));
      one.best.push_back(best);
      one.pixel_size.push_back(0.f);
    }
    return transfer_tensors(s.mesh, cams, tensors, one);
  };
  const auto t0 = only(0), t1 = only(1), t = transfer_tensors(s.mesh, cams, tensors, both);
  std::size_t opposite = 0, seen = 0;
  for (std::size_t v = 0; v < t.size(); ++v) {
    if (!both.seen(v) || both.of(v).size() != 2) continue;
    ++seen;
    ASSERT_TRUE(t0[v].known() && t1[v].known()) << v;
    if (t0[v].gradient.dot(t1[v].gradient) < -0.99f) ++opposite;
    ASSERT_TRUE(t[v].known()) << v;
    EXPECT_LT(line_angle_deg(t[v].tangent.cast<double>(), s.n.cross(s.k)), 1.5) << v;
    // Both views weigh the same (same omega, theta = 1): eq. 7 is their mean.
    const float mean = 0.5f * (t0[v].gradient_magnitude + t1[v].gradient_magnitude);
    EXPECT_NEAR(t[v].gradient_magnitude, mean, 1e-3f * mean) << v;
    EXPECT_GT(t[v].gradient_magnitude, 0.5f * t0[v].gradient_magnitude) << v;
  }
  EXPECT_GT(seen, 300u);
  EXPECT_EQ(opposite, seen);  // the setup: the raw signs disagree everywhere
}

// Constant tensor image: gradient at image angle phi (pixel axes, y down).
Image constant_tensor(const Camera& cam, double phi, float l1, float l2) {
  const Eigen::Vector2f g(float(std::cos(phi)), float(std::sin(phi))), t(-g.y(), g.x());
  const Eigen::Matrix2f s = l1 * g * g.transpose() + l2 * t * t.transpose();
  Image image(cam.width, cam.height, 3);
  for (std::size_t i = 0; i < image.data.size(); i += 3) {
    image.data[i] = s(0, 0);
    image.data[i + 1] = s(0, 1);
    image.data[i + 2] = s(1, 1);
  }
  return image;
}

TEST(TensorTransfer, WeightsAreOmegaTimesTheta) {
  // One vertex at the origin (normal +z) seen straight from above by three
  // cameras rolled differently: on the optical axis J = f/z (R row 0; R row 1),
  // so the image gradient g pulls back to g.x R^T e_x + g.y R^T e_y.
  TriMesh mesh;
  mesh.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  mesh.faces = {{0, 1, 2}};
  mesh.normals = {Vec3f::UnitZ(), Vec3f::UnitZ(), Vec3f::UnitZ()};
  const std::vector<Camera> cams = {Camera::look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 40, 64, 64),
                                    Camera::look_at({0, 0, 3}, {0, 0, 0}, {1, 1, 0}, 40, 64, 64),
                                    Camera::look_at({0, 0, 1.5}, {0, 0, 0}, {-1, 0.3, 0}, 40, 64, 64),
                                    Camera::look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 40, 64, 64)};
  const double phi[3] = {0.3, 2.0, -1.1};
  const float l1[3] = {2.f, 1.f, 4.f}, l2[3] = {0.5f, 0.2f, 1.f};
  const float omega[3] = {0.9f, 0.6f, 0.4f};
  std::vector<Image> tensors;
  for (int j = 0; j < 3; ++j) tensors.push_back(constant_tensor(cams[j], phi[j], l1[j], l2[j]));
  tensors.push_back(Image(64, 64, 3, 0.f));  // a flat view: no direction, left out
  VertexViews views;
  views.offsets = {0, 4, 4, 4};
  for (std::uint32_t j = 0; j < 4; ++j) views.samples.push_back({j, j < 3 ? omega[j] : 0.95f, {32.f, 32.f}});
  views.best = {0, -1, -1};
  views.pixel_size = {0.01f, 0.f, 0.f};

  // By hand: the world gradients, flipped to agree with view 0, eqs. 5-7.
  // (local_orientation picks a sign of its own: read it back.)
  Vec3d gw[3];
  for (int j = 0; j < 3; ++j) {
    const LocalOrientation o = orientation_at(tensors[j], 31.5f, 31.5f);
    gw[j] = (o.gradient.x() * cams[j].rotation.row(0).transpose() + o.gradient.y() * cams[j].rotation.row(1).transpose())
                .normalized();
  }
  Vec3d sum = Vec3d::Zero();
  double w = 0, m1 = 0, m2 = 0;
  for (int j = 0; j < 3; ++j) {
    const double dot = gw[j].dot(gw[0]);
    const double weight = omega[j] * std::abs(dot);
    sum += weight * (dot < 0 ? -gw[j] : gw[j]);
    w += weight, m1 += weight * l1[j], m2 += weight * l2[j];
  }
  const Vec3d expected = sum.normalized();
  // The hand values are not trivial: theta ranges well below 1.
  EXPECT_LT(std::abs(gw[1].dot(gw[0])), 0.9);

  const auto t = transfer_tensors(mesh, cams, tensors, views);
  ASSERT_TRUE(t[0].known());
  EXPECT_GT(t[0].gradient.cast<double>().dot(expected), 1 - 1e-6);
  EXPECT_NEAR(t[0].gradient_magnitude, m1 / w, 1e-4);
  EXPECT_NEAR(t[0].tangent_magnitude, m2 / w, 1e-4);
  EXPECT_LT((t[0].tangent.cast<double>() - Vec3d::UnitZ().cross(expected)).norm(), 1e-5);
  EXPECT_FALSE(t[1].known());
  EXPECT_FALSE(t[2].known());

  // Zero foreshortening everywhere: nothing to weigh with.
  for (ViewSample& s : views.samples) s.weight = 0.f;
  EXPECT_FALSE(transfer_tensors(mesh, cams, tensors, views)[0].known());
}

TEST(TensorTransfer, JacobianMatchesFiniteDifferencesOfProject) {
  Camera cam = Camera::look_at({0.3, -0.2, 2}, {0, 0.1, 0}, {0, 1, 0}, 50, 320, 240);
  cam.model = CameraModel::kOpenCV;
  cam.k1 = -0.2, cam.k2 = 0.05, cam.p1 = 0.01, cam.p2 = -0.02;
  for (const Vec3d& x : {Vec3d(0, 0, 0), Vec3d(0.4, -0.3, 0.2), Vec3d(-0.5, 0.5, -0.3)}) {
    Eigen::Matrix<double, 2, 3> J;
    ASSERT_TRUE(projection_jacobian(cam, x, J));
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-5;
      const Vec3d e = Vec3d::Unit(k) * h;
      const Eigen::Vector2d fd = (*cam.project(x + e) - *cam.project(x - e)) / (2 * h);
      EXPECT_LT((J.col(k) - fd).norm(), 1e-4 * fd.norm() + 1e-6) << k;
    }
  }
  Eigen::Matrix<double, 2, 3> J;
  EXPECT_FALSE(projection_jacobian(cam, Vec3d(0.3, -0.2, 3), J));  // behind the camera
}

TEST(TensorTransfer, BadInputThrows) {
  const Scene s = tilted_scene(0, 0);
  const std::vector<Camera> cams = {Camera::look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 40, 64, 64)};
  const std::vector<Image> tensors = {Image(64, 64, 3, 0.f)};
  const VertexViews views = views_for(s.mesh, cams, 1);
  EXPECT_NO_THROW(transfer_tensors(s.mesh, cams, tensors, views));
  // One tensor per camera.
  EXPECT_THROW(transfer_tensors(s.mesh, cams, std::vector<Image>{}, views), InvalidArgument);
  EXPECT_THROW(transfer_tensors(s.mesh, cams, std::vector<Image>{Image(64, 64, 3), Image(64, 64, 3)}, views),
               InvalidArgument);
  // Of the camera's size, 3 channels.
  EXPECT_THROW(transfer_tensors(s.mesh, cams, std::vector<Image>{Image(32, 64, 3)}, views), InvalidArgument);
  EXPECT_THROW(transfer_tensors(s.mesh, cams, std::vector<Image>{Image(64, 64, 1)}, views), InvalidArgument);
  // Normals.
  TriMesh no_normals = s.mesh;
  no_normals.normals.clear();
  EXPECT_THROW(transfer_tensors(no_normals, cams, tensors, views), InvalidArgument);
  // Views of another mesh.
  const Scene other = {make_plane(5, 1.f), {}, {}, {}};
  EXPECT_THROW(transfer_tensors(other.mesh, cams, tensors, views), InvalidArgument);
  // A sample of a camera that does not exist; a best that is not the vertex's.
  VertexViews bad = views;
  ASSERT_FALSE(bad.samples.empty());
  bad.samples[0].view = 1;
  EXPECT_THROW(transfer_tensors(s.mesh, cams, tensors, bad), InvalidArgument);
  bad = views;
  bad.best[0] = std::int32_t(bad.samples.size());
  EXPECT_THROW(transfer_tensors(s.mesh, cams, tensors, bad), InvalidArgument);
  // An invalid camera.
  std::vector<Camera> bad_cams = cams;
  bad_cams[0].fx = -1;
  EXPECT_THROW(transfer_tensors(s.mesh, bad_cams, tensors, views), InvalidArgument);
  // Non-finite pixels are skipped, never NaN.
  bad = views;
  for (auto& x : bad.samples) x.pixel.x() = std::nanf("");
  for (const VertexTensor& t : transfer_tensors(s.mesh, cams, tensors, bad)) EXPECT_FALSE(t.known());
}

}  // namespace
}  // namespace hairfab
