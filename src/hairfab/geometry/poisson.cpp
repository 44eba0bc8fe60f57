// Screened Poisson reconstruction through Open3D; see poisson.h.
#include "hairfab/geometry/poisson.h"

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

// Uniform in [-1, 1) from 21 bits of h starting at `shift`.
double unit_from_bits(std::uint64_t h, int shift) {
  return static_cast<double>((h >> shift) & 0x1fffffull) / static_cast<double>(1ull << 20) - 1.0;
}

struct ArrayHash {
  std::size_t operator()(const Eigen::Vector3d& p) const {
    std::uint64_t h = 0;
    for (int k = 0; k < 3; ++k) {
      double v = p[k] == 0.0 ? 0.0 : p[k];  // -0 == +0
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h = splitmix64(h ^ bits);
    }
    return static_cast<std::size_t>(h);
  }
};
struct ArrayEqual {
  bool operator()(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const { return a == b; }
};

}  // namespace

void PoissonOptions::validate(const std::string& path) const {
  validate_fields(*this, path);
  // A range cannot say "< 1": quantile 1 would trim every shell.
  if (trim_density_quantile >= 1)
    throw InvalidArgument(path + ".trim_density_quantile",
                          "must be < 1, got " + detail::format_number(trim_density_quantile),
                          InvalidArgument::kSentence);
}

TriMesh screened_poisson(const OrientedPoints& points, LengthUnit unit,
                         const PoissonOptions& options) {
  options.validate();
  const std::size_t n = points.points.size();
  if (points.normals.size() != n)
    throw InvalidData("points: " + std::to_string(n) + " points but " +
                      std::to_string(points.normals.size()) + " normals");
  if (n < 10)
    throw InvalidData("points: Poisson reconstruction needs at least 10 oriented points, got " +
                      std::to_string(n));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!points.points[i].allFinite())
      throw InvalidData("points: point " + std::to_string(i) + " is not finite");
    if (!points.normals[i].allFinite() || !(points.normals[i].squaredNorm() > 0))
      throw InvalidData("points: normal " + std::to_string(i) + " is not finite and non-zero");
    lo = lo.cwiseMin(points.points[i].cast<double>());
    hi = hi.cwiseMax(points.points[i].cast<double>());
  }
  const double diagonal = (hi - lo).norm();
  if (!(diagonal > 0)) throw InvalidData("points: all points coincide");

  open3d::geometry::PointCloud cloud;
  cloud.points_.resize(n);
  cloud.normals_.resize(n);
  const double amplitude = options.jitter * diagonal;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t h = splitmix64(i);
    const Eigen::Vector3d jitter(unit_from_bits(h, 0), unit_from_bits(h, 21),
                                 unit_from_bits(h, 42));
    cloud.points_[i] = points.points[i].cast<double>() + amplitude * jitter;
    cloud.normals_[i] = points.normals[i].cast<double>().normalized();
  }

  auto [o3d_mesh, densities] = open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(
      cloud, static_cast<std::size_t>(options.depth), 0.f, static_cast<float>(options.scale),
      false, options.threads > 0 ? options.threads : -1);
  if (!o3d_mesh || o3d_mesh->triangles_.empty())
    throw InvalidData("points: the Poisson solver returned no surface (" + std::to_string(n) +
                      " points)");

  // Weld: the iso-surface extraction emits a vertex per octree edge and
  // slice, some twice; merge bitwise-equal positions (a vertex keeps the
  // smallest of its copies' densities).
  const auto& verts = o3d_mesh->vertices_;
  std::unordered_map<Eigen::Vector3d, std::uint32_t, ArrayHash, ArrayEqual> index;
  index.reserve(verts.size());
  std::vector<std::uint32_t> remap(verts.size());
  TriMesh mesh;
  mesh.unit = unit;
  std::vector<double> density;
  for (std::size_t v = 0; v < verts.size(); ++v) {
    const auto [it, inserted] =
        index.emplace(verts[v], static_cast<std::uint32_t>(mesh.positions.size()));
    if (inserted) {
      mesh.positions.push_back(verts[v].cast<float>());
      density.push_back(v < densities.size() ? densities[v] : 0.0);
    } else if (v < densities.size()) {
      density[it->second] = std::min(density[it->second], densities[v]);
    }
    remap[v] = it->second;
  }
  for (const Eigen::Vector3i& t : o3d_mesh->triangles_) {
    const Face f = {remap[t[0]], remap[t[1]], remap[t[2]]};
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;  // collapsed by the weld
    mesh.faces.push_back(f);
  }
  o3d_mesh.reset();
  if (mesh.faces.empty()) throw InvalidData("points: the Poisson surface is degenerate");

  // Trim whole shells (connected components) of low mean density, so that
  // the result stays closed; the densest shell always survives.
  if (options.trim_density_quantile > 0) {
    const MeshTopology topology(mesh);
    std::size_t num_shells = 0;
    const std::vector<std::uint32_t> shell = topology.face_components(&num_shells);
    std::vector<double> sorted = density;
    const std::size_t q = std::min(sorted.size() - 1,
                                   static_cast<std::size_t>(options.trim_density_quantile *
                                                            static_cast<double>(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(q), sorted.end());
    const double threshold = sorted[q];
    std::vector<double> sum(num_shells, 0.0);
    std::vector<std::size_t> count(num_shells, 0);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      for (std::uint32_t v : mesh.faces[f]) {
        sum[shell[f]] += density[v];
        ++count[shell[f]];
      }
    std::size_t densest = 0;
    std::vector<char> keep(num_shells, 0);
    for (std::size_t c = 0; c < num_shells; ++c) {
      const double mean = count[c] ? sum[c] / static_cast<double>(count[c]) : 0.0;
      keep[c] = mean >= threshold;
      if (count[c] && sum[c] / static_cast<double>(count[c]) >
                          sum[densest] / static_cast<double>(std::max<std::size_t>(count[densest], 1)))
        densest = c;
    }
    keep[densest] = 1;
    std::vector<Face> kept;
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      if (keep[shell[f]]) kept.push_back(mesh.faces[f]);
    mesh.faces = std::move(kept);
  }

  // Drop vertices no face uses (trimmed shells, welded duplicates).
  std::vector<std::uint32_t> new_index(mesh.positions.size(), MeshTopology::kInvalid);
  std::vector<Vec3f> used;
  for (Face& f : mesh.faces)
    for (std::uint32_t& v : f) {
      if (new_index[v] == MeshTopology::kInvalid) {
        new_index[v] = static_cast<std::uint32_t>(used.size());
        used.push_back(mesh.positions[v]);
      }
      v = new_index[v];
    }
  mesh.positions = std::move(used);

  // TriMesh faces point outward: PoissonRecon orients the surface by the
  // normals, so a negative volume means the input normals pointed inward.
  if (mesh.signed_volume() < 0)
    for (Face& f : mesh.faces) std::swap(f[1], f[2]);
  return mesh;
}

}  // namespace hairfab
