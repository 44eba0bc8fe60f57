// Direction field (Chen et al. section 5, "Database"): every vertex of the
// printable mesh carries the hair direction at its nearest input strand
// point, so the growing trend of the strands survives on the surface
// (texturing, rendering, learning). Strand tangents follow the strands'
// vertex order (root to tip): central differences inside, one-sided at the
// ends. Nearest neighbours by a k-d tree (nanoflann).
//
// Chen et al. copy the nearest point's tangent. Ours, by default: the
// principal direction of the tangents around that point (the dominant
// eigenvector of the Gaussian-weighted tensor sum t t^T over a ball of
// radius_mm at print size, oriented like the nearest tangent). A surface
// vertex stands for the strands beneath it, not for whichever one passes
// closest: on dense wavy hair the nearest tangent is one wave's phase, and
// the field flickered between neighbouring strands (issue 10's direction
// agreement, docs/printable.md). radius_mm = 0 is Chen's nearest tangent.
#pragma once

#include <memory>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct DirectionFieldOptions {
  // Radius of the ball of strand points whose tangents are averaged, in mm
  // at print size (0 = the nearest point's tangent, as Chen et al.). 2 mm is
  // about the size of a lock at 200 mm print height and 2-3 remeshing edges.
  double radius_mm = 2.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("radius_mm", s.radius_mm,
      {.min = 0.0, .max = 50.0, .unit = "mm",
       .help = "average strand tangents over this ball around the nearest strand point (mm at print size; 0 = the nearest tangent, as Chen et al.)",
       .ref = "ours; Chen et al. section 5 copy the nearest tangent"});
  }
};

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
  // Dominant direction of the tangents within `radius` of point `center`
  // (Gaussian-weighted, sigma = radius / 2), signed like its own tangent;
  // radius <= 0: the point's own tangent.
  Vec3f principal_tangent(std::size_t center, float radius) const;
  std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Sets mesh.directions (#V unit tangents) from the strand points around the
// nearest one of every vertex (see above). mm_per_unit converts radius_mm
// to strand units. Throws InvalidData for strands with no points and
// InvalidArgument for a bad mm_per_unit or options.
void embed_direction_field(TriMesh& mesh, const Strands& strands, double mm_per_unit = 1.0,
                           const DirectionFieldOptions& options = {});
// The same from the strands' point index.
void embed_direction_field(TriMesh& mesh, const StrandPointIndex& index, double mm_per_unit = 1.0,
                           const DirectionFieldOptions& options = {});

}  // namespace hairfab
