// RayCaster: closest-hit and any-hit ray queries against a triangle mesh,
// on Embree 3 (Intel's ray tracing kernels; robust watertight
// intersection). Used by the thickness check of printability and by the
// renderer. A built RayCaster is immutable; queries are const and
// thread-safe.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "hairfab/core/trimesh.h"

namespace hairfab {

class RayCaster {
 public:
  struct Hit {
    float distance = 0.f;          // along the (unit) direction
    std::uint32_t face = 0;        // triangle index in the mesh
    float u = 0.f, v = 0.f;        // barycentrics of vertices 1 and 2 of the face
    Vec3f geometric_normal = Vec3f::Zero();  // unit, by the face's winding
  };

  // Copies the mesh. Throws InvalidData when mesh.validate() fails or it has
  // no faces.
  explicit RayCaster(const TriMesh& mesh);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  // Closest hit of origin + t * direction for t in [t_min, t_max] (Embree's
  // segment; an empty one, t_min > t_max, hits nothing); direction need not
  // be normalised (distance is in units of |direction| when it is not).
  // nullopt when nothing is hit. ignore_face: a triangle to skip (the one
  // the ray starts on), or kNoFace. Degenerate triangles are never hit.
  // Throws InvalidArgument for a non-finite origin, a zero or non-finite
  // direction, t_min < 0 or infinite, or a NaN t_max.
  static constexpr std::uint32_t kNoFace = std::numeric_limits<std::uint32_t>::max();
  std::optional<Hit> intersect(const Vec3f& origin, const Vec3f& direction, float t_min = 0.f,
                               float t_max = std::numeric_limits<float>::infinity(),
                               std::uint32_t ignore_face = kNoFace) const;
  // Whether anything is hit in [t_min, t_max] (shadow rays); same checks.
  bool occluded(const Vec3f& origin, const Vec3f& direction, float t_min = 0.f,
                float t_max = std::numeric_limits<float>::infinity()) const;

  std::size_t num_faces() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hairfab
