// Direction field (Chen et al. section 5, "Database"): every vertex of the
// printable mesh carries the hair direction of the nearest input strand
// point, so the growing trend of the strands survives on the surface
// (texturing, rendering, learning). Strand tangents follow the strands'
// vertex order (root to tip): central differences inside, one-sided at the
// ends. Nearest neighbours by a k-d tree (nanoflann).
#pragma once

#include <memory>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"

namespace hairfab {

// Unit tangent at every strand point (#P; zero for points of strands with a
// single point or no extent).
std::vector<Vec3f> strand_tangents(const Strands& strands);

// Nearest strand point queries with its tangent (built once, queried often;
// const queries are thread-safe).
class StrandPointIndex {
 public:
  // Throws InvalidData for strands with no points.
  explicit StrandPointIndex(const Strands& strands);
  ~StrandPointIndex();
  StrandPointIndex(StrandPointIndex&&) noexcept;
  StrandPointIndex& operator=(StrandPointIndex&&) noexcept;

  // Index of the point nearest to p, and the distance to it.
  std::size_t nearest(const Vec3f& p, float* distance = nullptr) const;
  const Vec3f& point(std::size_t i) const;
  const Vec3f& tangent(std::size_t i) const;
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Sets mesh.directions (#V unit tangents) from the nearest strand point of
// every vertex. Throws InvalidData for strands with no points.
void embed_direction_field(TriMesh& mesh, const Strands& strands);

}  // namespace hairfab
