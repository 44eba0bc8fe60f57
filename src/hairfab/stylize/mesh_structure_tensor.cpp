#include "hairfab/stylize/mesh_structure_tensor.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "hairfab/geometry/surface_trace.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
// The symmetric 3x3 tensor (xx, xy, xz, yy, yz, zz) times area, and the area.
using Acc = std::array<double, 7>;

bool is_active(const std::vector<char>* active, std::size_t v) { return !active || (*active)[v] != 0; }

// Compressed rows: list of (vertex -> indices) built from pairs, sorted and unique per row.
struct Csr {
  std::vector<std::uint32_t> offsets, items;
};

}  // namespace

std::vector<VertexTensor> mesh_structure_tensor(const TriMesh& mesh, const MeshTopology& topology,
                                                const std::vector<float>& values, std::size_t channels,
                                                const MeshStructureTensorOptions& options,
                                                const std::vector<char>* active,
                                                const std::vector<float>* pixel_size) {
  validate_fields(options, "mesh_tensor");
  mesh.validate();
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (topology.num_vertices() != nv || topology.num_faces() != nf)
    throw InvalidData("mesh_structure_tensor: the topology was not built from this mesh");
  if (mesh.normals.size() != nv)
    throw InvalidArgument("mesh.normals", "has " + std::to_string(mesh.normals.size()) + " normals, expected " +
                                              std::to_string(nv) + " (compute_vertex_normals)");
  if (channels == 0) throw InvalidArgument("channels", "must be at least 1");
  if (values.size() != channels * nv)
    throw InvalidArgument("values", "has " + std::to_string(values.size()) + " floats, expected " +
                                        std::to_string(channels) + " channels x " + std::to_string(nv) + " vertices");
  if (active && active->size() != nv)
    throw InvalidArgument("active", "has " + std::to_string(active->size()) + " entries, expected " +
                                        std::to_string(nv));
  if (pixel_size && pixel_size->size() != nv)
    throw InvalidArgument("pixel_size", "has " + std::to_string(pixel_size->size()) + " entries, expected " +
                                            std::to_string(nv));
  for (std::size_t v = 0; v < nv; ++v) {
    if (pixel_size && !(std::isfinite((*pixel_size)[v]) && (*pixel_size)[v] >= 0.f))
      throw InvalidArgument("pixel_size", "of vertex " + std::to_string(v) + " must be finite and >= 0");
    if (!is_active(active, v)) continue;
    for (std::size_t c = 0; c < channels; ++c)
      if (!std::isfinite(values[v * channels + c]))
        throw InvalidArgument("values", "of vertex " + std::to_string(v) + " are not finite");
  }
  std::vector<VertexTensor> out(nv);
  if (nv == 0 || nf == 0) return out;

  // Per face: area A_f and the 3x3 tensor sum_c g_c g_c^T of the linear
  // gradients; faces with an inactive corner or no area get A_f = 0.
  std::vector<Acc> face(nf);
  parallel_for(0, nf, [&](std::size_t f) {
    Acc& a = face[f];
    a.fill(0.0);
    const Face& t = mesh.faces[f];
    for (int i = 0; i < 3; ++i)
      if (!is_active(active, t[i])) return;
    const Vec3d p[3] = {mesh.positions[t[0]].cast<double>(), mesh.positions[t[1]].cast<double>(),
                        mesh.positions[t[2]].cast<double>()};
    const Vec3d nrm = (p[1] - p[0]).cross(p[2] - p[0]);
    const double twice_area = nrm.norm();
    const double scale = std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(),
                                   (p[0] - p[2]).squaredNorm()});
    if (!(twice_area > 1e-12 * scale)) return;  // degenerate: no plane, no gradient
    const Vec3d nf_unit = nrm / twice_area;
    Vec3d grad_phi[3];
    for (int i = 0; i < 3; ++i) grad_phi[i] = nf_unit.cross(p[(i + 2) % 3] - p[(i + 1) % 3]) / twice_area;
    for (std::size_t c = 0; c < channels; ++c) {
      const Vec3d g = double(values[t[0] * channels + c]) * grad_phi[0] +
                      double(values[t[1] * channels + c]) * grad_phi[1] +
                      double(values[t[2] * channels + c]) * grad_phi[2];
      a[0] += g.x() * g.x(), a[1] += g.x() * g.y(), a[2] += g.x() * g.z();
      a[3] += g.y() * g.y(), a[4] += g.y() * g.z(), a[5] += g.z() * g.z();
    }
    const double area = 0.5 * twice_area;
    for (int k = 0; k < 6; ++k) a[k] *= area;
    a[6] = area;
  });

  // Vertex -> faces and vertex -> neighbours (active ones), built once.
  Csr vf, vn;
  vf.offsets.assign(nv + 1, 0);
  for (const Face& t : mesh.faces)
    for (int i = 0; i < 3; ++i) ++vf.offsets[t[i] + 1];
  for (std::size_t v = 0; v < nv; ++v) vf.offsets[v + 1] += vf.offsets[v];
  vf.items.resize(vf.offsets[nv]);
  {
    std::vector<std::uint32_t> fill(vf.offsets.begin(), vf.offsets.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i) vf.items[fill[mesh.faces[f][i]]++] = std::uint32_t(f);
  }
  vn.offsets.assign(nv + 1, 0);
  for (std::uint32_t h = 0; h < topology.num_halfedges(); ++h) {
    ++vn.offsets[topology.from_vertex(h) + 1];
    ++vn.offsets[topology.to_vertex(h) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) vn.offsets[v + 1] += vn.offsets[v];
  vn.items.resize(vn.offsets[nv]);
  {
    std::vector<std::uint32_t> fill(vn.offsets.begin(), vn.offsets.end() - 1);
    for (std::uint32_t h = 0; h < topology.num_halfedges(); ++h) {
      const std::uint32_t a = topology.from_vertex(h), b = topology.to_vertex(h);
      vn.items[fill[a]++] = b;
      vn.items[fill[b]++] = a;
    }
  }
  // Sort, unique and keep active neighbours, per row; rows shrink in place.
  std::vector<std::uint32_t> count(nv, 0);
  parallel_for(0, nv, [&](std::size_t v) {
    auto b = vn.items.begin() + vn.offsets[v], e = vn.items.begin() + vn.offsets[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    e = std::remove_if(b, e, [&](std::uint32_t u) { return !is_active(active, u); });
    count[v] = std::uint32_t(e - b);
  });

  // Area-weighted sums per vertex.
  std::vector<Acc> acc(nv);
  parallel_for(0, nv, [&](std::size_t v) {
    Acc& a = acc[v];
    a.fill(0.0);
    if (!is_active(active, v)) return;
    for (std::uint32_t k = vf.offsets[v]; k < vf.offsets[v + 1]; ++k)
      for (int i = 0; i < 7; ++i) a[i] += face[vf.items[k]][i];
  });

  // Smoothing: per-vertex lambda so that K Jacobi steps spread sigma_v.
  if (options.sigma_d > 0 && options.max_iterations > 0) {
    const double edge = mean_edge_length(mesh);
    std::vector<double> target(nv, 0.0);  // 2 sigma_v^2 / h_v^2
    parallel_for(0, nv, [&](std::size_t v) {
      if (!is_active(active, v) || count[v] == 0) return;
      double h2 = 0;
      const Vec3d p = mesh.positions[v].cast<double>();
      for (std::uint32_t k = 0; k < count[v]; ++k)
        h2 += (mesh.positions[vn.items[vn.offsets[v] + k]].cast<double>() - p).squaredNorm();
      h2 /= count[v];
      const double px = pixel_size && (*pixel_size)[v] > 0.f ? double((*pixel_size)[v]) : edge;
      const double sigma = options.sigma_d * px;
      if (h2 > 0) target[v] = 2 * sigma * sigma / h2;
    });
    constexpr double kMaxLambda = 0.5;
    const double most = *std::max_element(target.begin(), target.end());
    const int iterations = int(std::min<double>(options.max_iterations, std::ceil(most / kMaxLambda)));
    std::vector<double> lambda(nv, 0.0);
    for (std::size_t v = 0; v < nv; ++v)
      lambda[v] = iterations > 0 ? std::min(kMaxLambda, target[v] / iterations) : 0.0;
    std::vector<Acc> next(nv);
    for (int it = 0; it < iterations; ++it) {
      parallel_for(0, nv, [&](std::size_t v) {
        Acc& o = next[v];
        o = acc[v];
        if (lambda[v] <= 0) return;
        Acc mean{};
        const std::uint32_t* nb = vn.items.data() + vn.offsets[v];
        for (std::uint32_t k = 0; k < count[v]; ++k)
          for (int i = 0; i < 7; ++i) mean[i] += acc[nb[k]][i];
        const double l = lambda[v], inv = 1.0 / count[v];
        for (int i = 0; i < 7; ++i) o[i] = (1 - l) * acc[v][i] + l * mean[i] * inv;
      });
      acc.swap(next);
    }
  }

  // Tangent-plane eigen-analysis.
  parallel_for(0, nv, [&](std::size_t v) {
    if (!is_active(active, v)) return;
    const Acc& a = acc[v];
    if (!(a[6] > 0)) return;
    Vec3d n = mesh.normals[v].cast<double>();
    const double nn = n.norm();
    if (!(nn > 0) || !std::isfinite(nn)) return;
    n /= nn;
    Eigen::Matrix3d T;
    T << a[0], a[1], a[2], a[1], a[3], a[4], a[2], a[4], a[5];
    T /= a[6];
    const Vec3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    const double e = e1.dot(T * e1), f = e1.dot(T * e2), g = e2.dot(T * e2);
    const double trace = e + g, root = std::sqrt((e - g) * (e - g) + 4 * f * f);
    if (!(trace > 0) || !(root > 1e-9 * trace) || !std::isfinite(root)) return;  // no preferred direction
    const double l1 = 0.5 * (trace + root), l2 = std::max(0.0, 0.5 * (trace - root));
    // Eigenvector of l1 from the better-conditioned row.
    const Eigen::Vector2d q = e >= g ? Eigen::Vector2d(l1 - g, f) : Eigen::Vector2d(f, l1 - e);
    const double qn = q.norm();
    if (!(qn > 0)) return;
    const Vec3d grad = (q.x() * e1 + q.y() * e2) / qn;
    VertexTensor& t = out[v];
    t.gradient = grad.cast<float>();
    t.tangent = n.cross(grad).cast<float>();
    t.gradient_magnitude = float(l1);
    t.tangent_magnitude = float(l2);
    if (!t.gradient.allFinite() || !t.tangent.allFinite() || !std::isfinite(t.gradient_magnitude))
      t = VertexTensor{};
  });
  return out;
}

}  // namespace hairfab
