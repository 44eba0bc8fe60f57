#include "hairfab/stylize/tensor_transfer.h"

#include <Eigen/Geometry>

#include <cmath>
#include <string>

#include "hairfab/orient/structure_tensor.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// One view's back-projected tensor at a vertex.
struct BackProjected {
  Vec3d gradient = Vec3d::Zero();  // unit, in the tangent plane
  double lambda1 = 0, lambda2 = 0;
  bool valid = false;
};

BackProjected back_project(const Camera& camera, const Image& tensor, const ViewSample& s, const Vec3d& x,
                           const Vec3d& n) {
  BackProjected out;
  if (!(s.weight > 0.f) || !std::isfinite(s.weight) || !s.pixel.allFinite()) return out;
  // Index space = COLMAP pixel - 0.5 (orientation_at samples as sample_bilinear).
  const LocalOrientation o = orientation_at(tensor, s.pixel.x() - 0.5f, s.pixel.y() - 0.5f);
  // No preferred direction: the default axes are not a measurement.
  if (!(o.anisotropy > 0.f) || !(o.lambda1 > 0.f) || !o.gradient.allFinite()) return out;
  Eigen::Matrix<double, 2, 3> J;
  if (!projection_jacobian(camera, x, J)) return out;
  // Pull-back of the gradient covector, restricted to the tangent plane.
  Vec3d a = J.transpose() * o.gradient.cast<double>();
  a -= a.dot(n) * n;
  const double norm = a.norm();
  // Vanishes only when the view sees the tangent plane edge-on.
  if (!(norm > 1e-9 * J.norm()) || !std::isfinite(norm)) return out;
  out.gradient = a / norm;
  out.lambda1 = o.lambda1;
  out.lambda2 = o.lambda2;
  out.valid = std::isfinite(out.lambda1) && std::isfinite(out.lambda2);
  return out;
}

void check_inputs(const TriMesh& mesh, std::span<const Camera> cameras, std::span<const Image> tensors,
                  const VertexViews& views) {
  const std::size_t nv = mesh.num_vertices();
  if (tensors.size() != cameras.size())
    throw InvalidArgument("tensors", "has " + std::to_string(tensors.size()) + " images, expected one per camera (" +
                                         std::to_string(cameras.size()) + ")");
  for (std::size_t j = 0; j < cameras.size(); ++j) {
    cameras[j].validate();
    const Image& t = tensors[j];
    if (t.channels != 3 || t.width != cameras[j].width || t.height != cameras[j].height || t.empty() ||
        t.data.size() != std::size_t(t.width) * t.height * 3)
      throw InvalidArgument("tensors[" + std::to_string(j) + "]",
                            "must be a 3-channel (E F G) image of camera " + std::to_string(j) + "'s size " +
                                std::to_string(cameras[j].width) + "x" + std::to_string(cameras[j].height) +
                                ", got " + std::to_string(t.width) + "x" + std::to_string(t.height) + "x" +
                                std::to_string(t.channels));
  }
  if (mesh.normals.size() != nv)
    throw InvalidArgument("mesh.normals", "has " + std::to_string(mesh.normals.size()) + " normals, expected " +
                                              std::to_string(nv) + " (compute_vertex_normals)");
  if (views.best.size() != nv || views.offsets.size() != nv + 1 ||
      (nv > 0 && views.offsets.back() != views.samples.size()) || (!views.offsets.empty() && views.offsets[0] != 0))
    throw InvalidArgument("views", "were not computed for this mesh (" + std::to_string(views.best.size()) +
                                       " vertices, " + std::to_string(views.offsets.size()) + " offsets, " +
                                       std::to_string(views.samples.size()) + " samples; the mesh has " +
                                       std::to_string(nv) + " vertices)");
  for (std::size_t v = 0; v < nv; ++v) {
    if (views.offsets[v] > views.offsets[v + 1])
      throw InvalidArgument("views.offsets", "decrease at vertex " + std::to_string(v));
    const std::int32_t b = views.best[v];
    if (b >= 0 && (std::uint32_t(b) < views.offsets[v] || std::uint32_t(b) >= views.offsets[v + 1]))
      throw InvalidArgument("views.best", "of vertex " + std::to_string(v) + " is not one of its samples");
  }
  for (const ViewSample& s : views.samples)
    if (s.view >= cameras.size())
      throw InvalidArgument("views.samples", "name view " + std::to_string(s.view) + ", but there are " +
                                                 std::to_string(cameras.size()) + " cameras");
}

}  // namespace

bool projection_jacobian(const Camera& camera, const Eigen::Vector3d& world, Eigen::Matrix<double, 2, 3>& J) {
  const Vec3d c = camera.world_to_camera(world);
  if (!(c.z() > 0) || !c.allFinite()) return false;
  const double iz = 1.0 / c.z(), u = c.x() * iz, v = c.y() * iz;
  // d(u, v) / d camera point.
  Eigen::Matrix<double, 2, 3> N;
  N << iz, 0, -u * iz, 0, iz, -v * iz;
  // d distorted / d (u, v): central differences (the model decides which
  // coefficients apply; distort is a low-order polynomial, so h^2 error).
  Eigen::Matrix2d D = Eigen::Matrix2d::Identity();
  if (camera.is_distorted()) {
    const Eigen::Vector2d uv(u, v);
    const double h = 1e-6 * std::max(1.0, uv.norm());
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[k] = h;
      D.col(k) = (camera.distort(uv + e) - camera.distort(uv - e)) / (2 * h);
    }
  }
  const Eigen::Matrix2d K = Eigen::Vector2d(camera.fx, camera.fy).asDiagonal();
  J = K * D * N * camera.rotation;
  return J.allFinite();
}

std::vector<VertexTensor> transfer_tensors(const TriMesh& mesh, std::span<const Camera> cameras,
                                           std::span<const Image> tensors, const VertexViews& views) {
  check_inputs(mesh, cameras, tensors, views);
  const std::size_t nv = mesh.num_vertices();
  std::vector<VertexTensor> out(nv);
  parallel_for(0, nv, [&](std::size_t v) {
    if (!views.seen(v)) return;
    Vec3d n = mesh.normals[v].cast<double>();
    const double nn = n.norm();
    if (!(nn > 0) || !std::isfinite(nn)) return;
    n /= nn;
    const Vec3d x = mesh.positions[v].cast<double>();
    const std::span<const ViewSample> samples = views.of(v);
    auto project = [&](const ViewSample& s) { return back_project(cameras[s.view], tensors[s.view], s, x, n); };

    // The reference j*: the best view, or the usable sample of largest omega.
    BackProjected ref = project(views.best_sample(v));
    if (!ref.valid) {
      float best_weight = -1.f;
      for (const ViewSample& s : samples) {
        if (s.weight <= best_weight) continue;
        const BackProjected b = project(s);
        if (b.valid) ref = b, best_weight = s.weight;
      }
      if (!ref.valid) return;
    }

    Vec3d sum = Vec3d::Zero();
    double w = 0, l1 = 0, l2 = 0;
    for (const ViewSample& s : samples) {
      const BackProjected b = project(s);
      if (!b.valid) continue;
      // Sign consistency with j*, then eq. 6: theta = <g^j, g^j*> >= 0.
      const double dot = b.gradient.dot(ref.gradient);
      const Vec3d g = dot < 0 ? Vec3d(-b.gradient) : b.gradient;
      const double weight = double(s.weight) * std::abs(dot);  // omega^j theta^j
      sum += weight * g;                                         // eq. 5
      l1 += weight * b.lambda1;                                  // eq. 7
      l2 += weight * b.lambda2;
      w += weight;
    }
    if (!(w > 0)) return;
    sum -= sum.dot(n) * n;
    const double norm = sum.norm();
    if (!(norm > 1e-12 * w) || !std::isfinite(norm)) return;
    const Vec3d g = sum / norm;
    VertexTensor& t = out[v];
    t.gradient = g.cast<float>();
    t.tangent = n.cross(g).normalized().cast<float>();
    t.gradient_magnitude = float(l1 / w);
    t.tangent_magnitude = float(std::min(l2 / w, l1 / w));
    if (!t.gradient.allFinite() || !t.tangent.allFinite() || !std::isfinite(t.gradient_magnitude) ||
        !std::isfinite(t.tangent_magnitude))
      t = VertexTensor{};
  });
  return out;
}

}  // namespace hairfab
