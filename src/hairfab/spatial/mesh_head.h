// MeshHead: a head given as a closed triangle mesh (a user's head, or
// ParametricHead::mesh), as a HeadModel for hair growth: distances from
// MeshDistance, a scalp chosen by a bounding-box heuristic, and roots
// stratified by area over the scalp faces. Convention as in
// parametric_head.h: +y up, +z front, centimetres.
#pragma once

#include <cstdint>
#include <vector>

#include "hairfab/core/trimesh.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// Scalp heuristic for a head given as a mesh, in fractions of the mesh's
// bounding box (height H = max.y - min.y, half depth D = (max.z - min.z) / 2,
// front = +z): a face is scalp when its centroid is at least
// scalp_min_height * H above the bottom, its normal is not pointing down
// (n.y >= min_normal_y), and it is not in the face region, which is the part
// more than face_front * D in front of the box centre and below
// forehead_height * H.
struct MeshHeadOptions {
  float scalp_min_height = 0.55f;
  float face_front = 0.25f;
  float forehead_height = 0.78f;
  float min_normal_y = -0.3f;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("scalp_min_height", s.scalp_min_height,
      {.min = 0,
       .max = 1,
       .help = "scalp faces lie at least this fraction of the height above the bottom"});
    v("face_front", s.face_front,
      {.min = -1,
       .max = 1,
       .help = "the face region starts this fraction of the half depth in front of the centre"});
    v("forehead_height", s.forehead_height,
      {.min = 0,
       .max = 1,
       .help = "the face region ends this fraction of the height above the bottom"});
    v("min_normal_y", s.min_normal_y,
      {.min = -1, .max = 1, .help = "scalp normals point at most this far down"});
  }
  void validate() const;
};

// A head given as a closed, outward-oriented triangle mesh: distances by
// MeshDistance, scalp by the MeshHeadOptions heuristic. Positions are
// converted to centimetres from mesh.unit (kUnknown counts as cm). Roots are
// stratified by area over the scalp faces, with normals interpolated from
// area-weighted vertex normals; uv is scalp_uv of the direction from the box
// centre at scalp height, normalised by the box's half extents.
class MeshHead final : public HeadModel {
 public:
  // Throws InvalidData when the mesh is invalid or has no face, and
  // InvalidArgument when the heuristic leaves no scalp face.
  explicit MeshHead(const TriMesh& mesh, const MeshHeadOptions& options = {});

  float signed_distance(const Vec3f& p) const override;
  Vec3f gradient(const Vec3f& p) const override;
  float signed_distance(const Vec3f& p, Vec3f& gradient_out) const override;
  bool is_exact_distance() const override { return true; }
  // Whether the face closest to p is a scalp face.
  bool in_scalp(const Vec3f& p) const override;
  std::vector<ScalpSample> sample_scalp(std::size_t count, std::uint64_t seed) const override;

  // The mesh in centimetres.
  const TriMesh& mesh() const { return mesh_; }
  const std::vector<std::uint8_t>& scalp_faces() const { return scalp_face_; }  // #F, 1 = scalp
  double scalp_area() const { return sampler_.total_area(); }

 private:
  TriMesh mesh_;
  MeshDistance distance_;
  std::vector<std::uint8_t> scalp_face_;
  TriangleAreaSampler sampler_;
  Vec3f uv_centre_ = Vec3f::Zero(), uv_half_extent_ = Vec3f::Ones();
};

}  // namespace hairfab
