// TriMesh: an indexed triangle mesh with optional per-vertex attributes.
//
//   positions   #V list of vertex positions, in `unit`
//   faces       #F list of vertex index triples, counter-clockwise seen from
//               outside (outward normals by the right-hand rule)
// Optional, each empty or sized #V:
//   normals     unit vertex normals
//   colors      linear RGB in [0, 1]
//   directions  per-vertex hair direction field (unit tangents, Chen et al.)
//   hair_mask   1 where the vertex is hair, 0 elsewhere (e.g. the head)
//   scalars     further named float properties (PLY custom properties)
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/core/units.h"

namespace hairfab {

using Vec3f = Eigen::Vector3f;
using Face = std::array<std::uint32_t, 3>;

struct NamedScalars {
  std::string name;
  std::vector<float> values;  // #V
  bool operator==(const NamedScalars&) const = default;
};

class TriMesh {
 public:
  std::vector<Vec3f> positions;
  std::vector<Face> faces;
  std::vector<Vec3f> normals;
  std::vector<Vec3f> colors;
  std::vector<Vec3f> directions;
  std::vector<float> hair_mask;
  std::vector<NamedScalars> scalars;
  LengthUnit unit = LengthUnit::kUnknown;

  std::size_t num_vertices() const { return positions.size(); }
  std::size_t num_faces() const { return faces.size(); }

  // Throws InvalidData: face index out of range, attribute size wrong,
  // non-finite positions.
  void validate() const;

  // Area-weighted vertex normals from the faces (overwrites `normals`).
  void compute_vertex_normals();
  // Unnormalised face normal (twice the area).
  Vec3f face_normal(std::size_t f) const;
  // Sum of face areas; signed enclosed volume (positive for outward faces).
  double area() const;
  double signed_volume() const;
  // Axis-aligned bounds; (min, max), both zero for an empty mesh.
  std::pair<Vec3f, Vec3f> bounds() const;

  // Appends `other` (attributes present in both are kept, others dropped).
  void append(const TriMesh& other);

  bool operator==(const TriMesh& other) const = default;
};

}  // namespace hairfab
