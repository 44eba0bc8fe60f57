// Head models for hair growth: a signed distance field plus a scalp region
// with area-uniform root sampling. ParametricHead is an analytic head (the
// embedded default of the hairstyle generator and of the demo); a head given
// as a mesh is adapted by MeshHead (geometry/mesh_head.h).
//
// Coordinate convention, shared by every head model and the generator (later
// code calibrates user heads to it): centimetres (as USC-HairSalon), +y up
// (towards the crown), +z front (the face looks along +z), +x towards the
// head's left ear (right-handed), origin near the centre of the head.
//
// ParametricHead's shape, at scale 1 (all in cm):
//   cranium  ellipsoid, centre (0, 1.5, -0.8), semi-axes (7.6, 9.0, 9.6)
//   face/jaw ellipsoid, centre (0, -3.6, 2.4), semi-axes (5.8, 6.9, 6.2)
//   neck     vertical cylinder about x = 0, z = -1.6, radius 5.4, from
//            y = -16 to y = 0, bottom rim rounded with radius 1.5
// joined by polynomial smooth unions (Quilez, "smooth minimum", blend radii
// 3.0 and 2.5 cm). The head is 21 cm from chin (y = -10.5) to crown
// (y = 10.5), 19.2 cm deep and 15.2 cm wide. Each part is convex and contains
// the projection centre (0, -1, -1), so the head is star-shaped about it:
// mesh() and the root sampler find surface points along rays from there.
//
// Scalp region (ParametricHead): a surface point p is scalp when its
// elevation above the cranium's equator, measured in the cranium's
// normalised frame q = normalize((p - centre) / semi_axes),
// asin(q.y), is at least the hairline elevation at its azimuth
// phi = atan2(q.x, q.z) (0 = front):
//   hairline(phi) = side + (front - back)/2 cos(phi) + ((front + back)/2 - side) cos^2(phi)
// which passes through the forehead (front, default 25 deg), above the ears
// (side, 0 deg) and the nape (back, -45 deg).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/rng.h"

namespace hairfab {

using Vec2f = Eigen::Vector2f;

// One hair root on a scalp.
struct ScalpSample {
  Vec3f position = Vec3f::Zero();    // on the head surface, cm
  Vec3f normal = Vec3f::UnitY();     // unit outward surface normal
  Vec2f uv = Vec2f::Constant(0.5f);  // scalp parameterization in [0, 1]^2 (scalp_uv)
};

// A head for hair growth: distances, outward directions and a scalp.
// Implementations are immutable after construction; every query is const
// and thread-safe.
class HeadModel {
 public:
  virtual ~HeadModel() = default;

  // Signed distance in cm from p to the head surface: negative inside,
  // positive outside, zero on the surface.
  virtual float signed_distance(const Vec3f& p) const = 0;
  // Unit direction in which signed_distance grows fastest at p (the outward
  // surface normal for p on the surface).
  virtual Vec3f gradient(const Vec3f& p) const = 0;
  // Both at once (implementations may share work); returns the distance.
  virtual float signed_distance(const Vec3f& p, Vec3f& gradient_out) const {
    gradient_out = gradient(p);
    return signed_distance(p);
  }
  // True when signed_distance is the exact Euclidean distance (1-Lipschitz),
  // so callers may skip queries by the triangle inequality.
  virtual bool is_exact_distance() const { return false; }

  // Whether the surface point p lies in the scalp region.
  virtual bool in_scalp(const Vec3f& p) const = 0;
  // `count` roots uniform by area over the scalp, stratified (systematic
  // sampling of the area distribution with per-sample jitter, so each small
  // patch holds its expected share). Every position is on the surface with
  // signed_distance >= 0 (moved out by at most ~0.01 cm along the normal
  // where rounding put it inside) and in_scalp. Sample i depends only on
  // (count, seed, i): the result is the same for any thread count.
  virtual std::vector<ScalpSample> sample_scalp(std::size_t count, std::uint64_t seed) const = 0;
};

// p itself when head.signed_distance(p) >= 0, else p moved along the
// gradient by the smallest of 1e-4 |p|_inf * 2^k (k < 16) that puts it
// outside (for surface points that rounding left just inside).
Vec3f push_outside(const HeadModel& head, const Vec3f& p);

// Scalp parameterization from a unit direction d in a head's normalised
// frame (+y up, +z front): the azimuthal equidistant projection about the
// crown, u = 0.5 + 0.5 (theta/pi) d.x/|d.xz|, v = 0.5 + 0.5 (theta/pi) d.z/|d.xz|
// with theta = acos(d.y). Continuous over the whole scalp (no seam), in
// [0, 1]^2; the crown maps to (0.5, 0.5), the front hairline towards v = 1.
Vec2f scalp_uv(const Vec3f& direction);

// Stratified area sampling over a subset of a mesh's triangles: sample i of
// n falls at area-CDF position (i + jitter)/n, so every triangle receives
// the floor or ceiling of its expected share (stratified sampling, Mitchell,
// "Consequences of stratified sampling in graphics", SIGGRAPH 1996). The
// faces are ordered along a Morton curve of their centroids, so consecutive
// strata are neighbours on the surface and samples spread evenly in 2D
// (about a third of the near-coincident pairs of independent sampling).
class TriangleAreaSampler {
 public:
  struct Sample {
    std::uint32_t face = 0;             // index into the mesh's faces
    Vec3f barycentric = Vec3f::Zero();  // weights of the face's 3 vertices
    Vec3f point = Vec3f::Zero();        // the point itself
  };

  TriangleAreaSampler() = default;
  // positions #V, faces #F, selected: indices of the faces to sample from
  // (zero-area ones are never drawn). The corners are copied.
  TriangleAreaSampler(std::span<const Vec3f> positions, std::span<const Face> faces,
                      std::span<const std::uint32_t> selected);

  // Stratified sample i of n (i < n), with jitter drawn from rng.
  Sample stratified(std::size_t i, std::size_t n, Rng& rng) const;
  // Unstratified area-uniform sample.
  Sample uniform(Rng& rng) const;

  double total_area() const { return cdf_.empty() ? 0.0 : cdf_.back(); }
  bool empty() const { return total_area() <= 0.0; }

 private:
  Sample at(double cdf_position, Rng& rng) const;
  std::vector<std::array<Vec3f, 3>> corners_;  // per selected face
  std::vector<std::uint32_t> selected_;        // original face indices
  std::vector<double> cdf_;                    // cumulative area over selected_
};

struct ParametricHeadOptions {
  float scale = 1.f;
  bool neck = true;
  float hairline_front_deg = 25.f;
  float hairline_side_deg = 0.f;
  float hairline_back_deg = -45.f;
  int sampling_resolution = 48;
  int mesh_resolution = 48;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("scale", s.scale,
      {.min = 0.01, .max = 100, .help = "uniform size factor; 1 = 21 cm chin to crown"});
    v("neck", s.neck, {.help = "include the neck (down to 16 cm below the centre)"});
    v("hairline_front_deg", s.hairline_front_deg,
      {.min = -85,
       .max = 85,
       .unit = "deg",
       .help = "scalp's lower edge above the forehead (elevation)"});
    v("hairline_side_deg", s.hairline_side_deg,
      {.min = -85, .max = 85, .unit = "deg", .help = "scalp's lower edge above the ears"});
    v("hairline_back_deg", s.hairline_back_deg,
      {.min = -85, .max = 85, .unit = "deg", .help = "scalp's lower edge at the nape"});
    v("sampling_resolution", s.sampling_resolution,
      {.min = 4,
       .max = 256,
       .help = "icosphere subdivision of the mesh the root sampler stratifies over"});
    v("mesh_resolution", s.mesh_resolution,
      {.min = 4,
       .max = 512,
       .help = "Tessellation of the head mesh (mesh()): 20 r^2 triangles",
       .flag = "head-resolution"});
  }
  void validate() const;
};

class ParametricHead final : public HeadModel {
 public:
  // Builds the head and its scalp sampling mesh (20 * sampling_resolution^2
  // triangles, a few tens of milliseconds at the default). Throws
  // InvalidArgument on bad options.
  explicit ParametricHead(const ParametricHeadOptions& options = {});

  float signed_distance(const Vec3f& p) const override;
  Vec3f gradient(const Vec3f& p) const override;
  float signed_distance(const Vec3f& p, Vec3f& gradient_out) const override;
  bool in_scalp(const Vec3f& p) const override;
  std::vector<ScalpSample> sample_scalp(std::size_t count, std::uint64_t seed) const override;

  // Closed, 2-manifold (genus 0), outward-oriented triangle mesh of the
  // surface: a geodesic icosphere (each icosahedron edge split into
  // `resolution` segments; 10 r^2 + 2 vertices, 20 r^2 faces) whose vertices
  // are moved along rays from the projection centre onto the surface (|sdf|
  // below 1e-5 cm). Connectivity is that of the icosphere, so the mesh is
  // exactly closed. Fills normals (analytic) and the vertex scalar "scalp"
  // (1 on scalp vertices, else 0); unit cm. resolution in [1, 512].
  TriMesh mesh(int resolution) const;
  // The mesh at options().mesh_resolution.
  TriMesh mesh() const { return mesh(options_.mesh_resolution); }

  // The surface point on the ray from the projection centre through p.
  Vec3f project_to_surface(const Vec3f& p) const;
  // Scalp parameterization of a point (scalp_uv in the cranium's frame).
  Vec2f uv(const Vec3f& p) const;
  // Centre of the star-shaped projection (inside the head), cm.
  Vec3f projection_centre() const { return centre_.cast<float>(); }
  // Area of the scalp region in cm^2 (faces of the sampling mesh whose
  // centroid is scalp).
  double scalp_area() const { return scalp_area_; }
  const ParametricHeadOptions& options() const { return options_; }

 private:
  double sdf(const Eigen::Vector3d& p) const;
  Eigen::Vector3d sdf_gradient(const Eigen::Vector3d& p) const;
  Eigen::Vector3d surface_along(const Eigen::Vector3d& direction) const;
  Eigen::Vector3d cranium_direction(const Eigen::Vector3d& p) const;
  double hairline_elevation(double azimuth) const;

  ParametricHeadOptions options_;
  Eigen::Vector3d centre_;
  // Sampling mesh, its scalp-candidate faces and their area sampler.
  std::vector<Vec3f> sample_positions_;
  std::vector<Face> sample_faces_;
  std::vector<std::uint8_t> sample_vertex_in_scalp_;
  TriangleAreaSampler sampler_;
  double scalp_area_ = 0.0;
};

}  // namespace hairfab
