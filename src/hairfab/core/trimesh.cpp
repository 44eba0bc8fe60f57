#include "hairfab/core/trimesh.h"

#include <Eigen/Geometry>
#include <limits>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab {

void TriMesh::validate() const {
  const std::size_t nv = positions.size();
  auto check_size = [&](std::size_t actual, const std::string& name) {
    if (actual != 0 && actual != nv)
      throw InvalidData("mesh: " + name + " has " + std::to_string(actual) +
                        " entries, expected 0 or " + std::to_string(nv));
  };
  check_size(normals.size(), "normals");
  check_size(colors.size(), "colors");
  check_size(directions.size(), "directions");
  check_size(hair_mask.size(), "hair_mask");
  for (const auto& s : scalars) check_size(s.values.size(), "property '" + s.name + "'");
  for (std::size_t v = 0; v < nv; ++v)
    if (!positions[v].allFinite())
      throw InvalidData("mesh: vertex " + std::to_string(v) + " is not finite");
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::uint32_t i : faces[f])
      if (i >= nv)
        throw InvalidData("mesh: face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(i) + " of " + std::to_string(nv));
}

Vec3f TriMesh::face_normal(std::size_t f) const {
  const Face& t = faces[f];
  return (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
}

void TriMesh::compute_vertex_normals() {
  normals.assign(positions.size(), Vec3f::Zero());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    Vec3f n = face_normal(f);  // length = 2 * area: area weighting for free
    for (std::uint32_t i : faces[f]) normals[i] += n;
  }
  for (auto& n : normals) {
    float len = n.norm();
    n = len > 0 ? Vec3f(n / len) : Vec3f(0, 0, 1);
  }
}

double TriMesh::area() const {
  double a = 0;
  for (std::size_t f = 0; f < faces.size(); ++f) a += 0.5 * face_normal(f).cast<double>().norm();
  return a;
}

double TriMesh::signed_volume() const {
  double v = 0;
  for (const Face& t : faces) {
    Eigen::Vector3d a = positions[t[0]].cast<double>(), b = positions[t[1]].cast<double>(),
                    c = positions[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

std::pair<Vec3f, Vec3f> TriMesh::bounds() const {
  if (positions.empty()) return {Vec3f::Zero(), Vec3f::Zero()};
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

void TriMesh::append(const TriMesh& other) {
  const std::uint32_t base = static_cast<std::uint32_t>(positions.size());
  const bool both_empty = positions.empty();
  auto merge = [&](auto& mine, const auto& theirs) {
    if ((both_empty || !mine.empty()) && !theirs.empty())
      mine.insert(mine.end(), theirs.begin(), theirs.end());
    else
      mine.clear();
  };
  merge(normals, other.normals);
  merge(colors, other.colors);
  merge(directions, other.directions);
  merge(hair_mask, other.hair_mask);
  if (!both_empty) scalars.clear();
  else scalars = other.scalars;
  positions.insert(positions.end(), other.positions.begin(), other.positions.end());
  for (const Face& f : other.faces) faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  if (unit == LengthUnit::kUnknown) unit = other.unit;
}

}  // namespace hairfab
