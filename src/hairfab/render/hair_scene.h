// HairScene: the ray-tracing scene of the hair renderer, on Embree 3 curve
// primitives (RTC_GEOMETRY_TYPE_*_CURVE: real round fibre surfaces or
// ray-facing ribbons, with a per-vertex radius, intersected without
// tessellating the hair into triangles), plus an optional triangle mesh for
// the head or body. Closest-hit and any-hit (shadow) queries, single rays.
// A built HairScene is immutable; queries are const and thread-safe.
//
// Each segment of each strand (points i, i+1 of Strands' CSR layout) is one
// Embree curve primitive; segments of zero length are left out. Curve types:
//   kRoundLinear      RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE: cones between the
//                     points with spheres at the joints and at both ends (a
//                     capsule per segment when the radius is constant).
//   kFlatLinear       RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE: ribbons of half
//                     width `radius` that always face the ray (fast, for
//                     distant hair; Embree's "flat" mode).
//   kRoundCatmullRom  RTC_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE (Embree >=
//                     3.11): a smooth tube through every point of the strand
//                     (tangent (p[i+1] - p[i-1]) / 2 at point i; the first and
//                     last points are repeated as phantom control points).
//
// Conventions of a strand hit (those of hair_bsdf.h's local fibre frame):
//   tangent  x: unit curve tangent at the hit, root to tip.
//   normal   z (fibre_normal): the unit direction from the fibre axis towards
//            the ray's origin side, perpendicular to x: the component of
//            -direction perpendicular to x, normalised. So the outgoing
//            direction wo = -direction has azimuth phi = 0 in this frame.
//   bitangent y (fibre_bitangent) = z x x.
//   h = dot(origin - axis(u), y) / radius(u), clamped to [-1, 1]: the signed
//            distance of the ray from the fibre axis along y, in radii
//            (y is perpendicular to the ray, so every point of the ray gives
//            the same value). For a round fibre the hit lies at
//            axis + radius (sqrt(1 - h^2) z + h y), so h = sin(gamma_o), gamma_o
//            the angle from z to the surface normal, positive towards +y.
//            Example: a fibre along +x, a ray along -z passing at y = +0.5 r
//            gives z = +z, y = +y, h = +0.5.
//   geometric_normal: the unit surface normal at the hit, flipped to face the
//            ray origin (dot(normal, direction) <= 0). Round curves: Embree's
//            Ng. Flat curves (Embree's Ng is the tangent there): z.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class HairCurveType { kRoundLinear, kFlatLinear, kRoundCatmullRom };

template <>
struct EnumNames<HairCurveType> {
  static constexpr std::array<std::pair<HairCurveType, std::string_view>, 3> kNames{
      {{HairCurveType::kRoundLinear, "round"},
       {HairCurveType::kFlatLinear, "flat"},
       {HairCurveType::kRoundCatmullRom, "smooth"}}};
};

// Bonneel et al.'s fibre radius (sec. 3.1: 120 um, thicker than real hair
// to make up for the sparsity of hair models) in the strands' unit. Files
// without a unit (TressFX, cyHair) are taken to be a head of hair 25 cm
// tall (logged). The default of HairSceneOptions::radius.
float bonneel_fibre_radius(const Strands& strands);

struct HairSceneOptions {
  HairCurveType curve_type = HairCurveType::kRoundLinear;
  // Fibre radius in the strands' unit. Unset (auto): bonneel_fibre_radius.
  // > 0: every fibre has this radius. 0: the strands' per-point thickness / 2
  // (then thickness is required).
  std::optional<float> radius;
  // RTC_SCENE_FLAG_ROBUST: no traversal shortcuts that can lose hits at mesh
  // edges (slower; for rays that start on the mesh surface).
  bool robust = false;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("curve_type", s.curve_type,
      {.help =
           "Fibre primitive: round (linear tubes), flat (ribbons facing the ray) or smooth (round "
           "Catmull-Rom spline)",
       .flag = "curve"});
    v("radius", s.radius,
      {.min = 0,
       .help =
           "Fibre radius in the strands' unit, 0: half the strands' thickness; auto: Bonneel et "
           "al.'s 120 um",
       .ref = "Bonneel et al. 2009 sec. 3.1",
       .flag = "radius"});
    v("robust", s.robust,
      {.help = "no Embree traversal shortcuts (for rays that start on the mesh)"});
  }
  // The ranges above and a known curve type.
  void validate() const;
};

enum class HairHitKind : std::uint8_t { kStrand, kMesh };

struct HairHit {
  HairHitKind kind = HairHitKind::kStrand;
  float distance = 0.f;                    // along direction, in units of |direction|
  Vec3f position = Vec3f::Zero();          // origin + distance * direction
  Vec3f geometric_normal = Vec3f::Zero();  // unit, facing the ray origin

  // Strand hits (kind == kStrand); see the conventions above.
  std::uint32_t strand = 0;               // index in the Strands
  std::uint32_t segment = 0;              // global point index of the segment's start point
  float u = 0.f;                          // curve parameter along the segment, in [0, 1]
  float radius = 0.f;                     // fibre radius at u
  float h = 0.f;                          // offset across the fibre, in [-1, 1]
  Vec3f tangent = Vec3f::Zero();          // x, unit, root to tip
  Vec3f fibre_normal = Vec3f::Zero();     // z, unit
  Vec3f fibre_bitangent = Vec3f::Zero();  // y = z x x, unit

  // Mesh hits (kind == kMesh).
  std::uint32_t face = 0;            // triangle index in the mesh
  float bary_u = 0.f, bary_v = 0.f;  // barycentrics of vertices 1 and 2 of the face
  bool front_face = false;           // the ray hit the outer side (by the face's winding)
};

class HairScene {
 public:
  // Copies the geometry. mesh may be null. Throws InvalidArgument when
  // options.validate() fails or options.radius == 0 and the strands carry no
  // thickness; InvalidData when strands.validate() fails (NaN/Inf points,
  // bad offsets or attribute sizes; empty strands are allowed and skipped),
  // when mesh->validate() fails or the mesh has no faces, when the strands
  // and the mesh have different known units, when there is nothing to trace
  // (no segment of non-zero length and no mesh), or when the input exceeds
  // 32-bit indices.
  HairScene(const Strands& strands, const TriMesh* mesh, const HairSceneOptions& options = {});
  ~HairScene();
  HairScene(HairScene&&) noexcept;
  HairScene& operator=(HairScene&&) noexcept;

  // Closest hit of origin + t * direction for t in [t_min, t_max] (an empty
  // range, t_min > t_max, hits nothing); direction need not be normalised.
  // nullopt when nothing is hit. Throws InvalidArgument for a non-finite
  // origin, a zero or non-finite direction, t_min < 0 or infinite, or a NaN
  // t_max.
  //
  // ignore_segment: the HairHit::segment of the fibre a ray leaves (path
  // continuation and shadow rays start on its surface). That segment and
  // its neighbours on the same strand are not hit: a ray leaving a round
  // fibre cannot meet the same fibre again within a segment or two, but
  // float error would let it hit the surface it starts on (a TT direction
  // even starts into the tube).
  static constexpr std::uint32_t kNoSegment = std::numeric_limits<std::uint32_t>::max();
  std::optional<HairHit> intersect(const Vec3f& origin, const Vec3f& direction, float t_min = 0.f,
                                   float t_max = std::numeric_limits<float>::infinity(),
                                   std::uint32_t ignore_segment = kNoSegment) const;
  // Whether anything is hit in [t_min, t_max] (shadow rays); same checks.
  bool occluded(const Vec3f& origin, const Vec3f& direction, float t_min = 0.f,
                float t_max = std::numeric_limits<float>::infinity(),
                std::uint32_t ignore_segment = kNoSegment) const;

  // Forward-scattering count for shadow rays (the dual scattering
  // approximation of Zinke et al. 2008 needs the number of fibres between a
  // shading point and a light): the distinct fibres the ray crosses in
  // [t_min, t_max], ignore_segment as above. An Embree filter counts each
  // strand hit and rejects it, so traversal goes on; hits on the same
  // strand's segments s-1..s+1 (a tube's entry and exit, the joint between
  // two segments) count once. Counting stops at max_count (then `count` ==
  // max_count and `saturated`); a mesh hit stops it too and sets
  // `blocked_by_mesh` (the light is then fully shadowed; `count` is not
  // meaningful). max_count is clamped to [1, kMaxStrandCount]. Same checks
  // as intersect().
  static constexpr std::uint32_t kMaxStrandCount = 256;
  struct StrandCrossings {
    std::uint32_t count = 0;
    bool blocked_by_mesh = false;
    bool saturated = false;
  };
  StrandCrossings count_strand_hits(const Vec3f& origin, const Vec3f& direction, float t_min = 0.f,
                                    float t_max = std::numeric_limits<float>::infinity(),
                                    std::uint32_t ignore_segment = kNoSegment,
                                    std::uint32_t max_count = kMaxStrandCount) const;

  std::size_t num_strands() const;   // strands given (including skipped ones)
  std::size_t num_segments() const;  // curve primitives (non-zero-length segments)
  std::size_t num_faces() const;     // mesh triangles, 0 without a mesh
  HairCurveType curve_type() const;
  // Axis-aligned box (min, max) containing all geometry, fibre radii
  // included (Embree's scene bounds: conservative, may be slightly larger).
  std::pair<Vec3f, Vec3f> bounds() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hairfab
