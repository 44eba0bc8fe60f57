// The studio of a synthetic capture that a real client can calibrate
// (issue 12): a light fixed in the world and a textured backdrop and head,
// so that a structure-from-motion program (COLMAP: SIFT features, matching,
// bundle adjustment) recovers the cameras from the photographs alone, as
// Luo et al. 2012 do with their real rig.
//
// Fixed light (Luo et al. 2012 sec. 6: "A large area light source was
// used"; its placement is not given). Here a disc of isotropic emitters that
// faces the scene centre from `distance` scene radii (the radius of the
// scene's bounding sphere) in the direction (elevation, azimuth), azimuth 0
// towards +z (the face) and +90 towards +x, elevation towards +y (hairfab's
// hair convention, render/capture_rig.h), with an angular radius `angular_
// radius_deg` seen from the centre. It does not move with the camera, so
// every view sees the same lighting, soft shadows included. The dual
// integrator (render/dual_scattering.h) takes point lights: each camera
// sample draws one point on the disc (uniform in area), a Monte Carlo
// estimate of the area light whose expectation is the disc's irradiance.
// Strength: for a disc of area A and total radiant intensity I, uniform in
// area, the irradiance at the centre is I / A * 2 pi (1 - cos alpha)
// (integrate cos / r^2 over the disc, alpha its angular radius); I is set so
// that it equals pi x strength, the flash's convention (hair_renderer.h: a
// white diffuse surface facing the light at the centre has radiance
// `strength`).
//
// Textured backdrop: SIFT needs texture that belongs to the world, not to
// the image, or the matches are garbage; and a texture at infinity (a
// function of the ray direction only) gives matches without parallax, which
// leave the camera centres unconstrained. So the backdrop is a finite
// surface: a sphere about the scene centre, `radius` scene radii, seen from
// inside (every camera must lie inside it), emissive (a view-independent
// radiance, i.e. a Lambertian surface under a lighting fixed in the world,
// with no shadows of the subject on it). Its radiance is a colour value noise
// of the world point (texture_color), so a point looks the same from every
// view. The head mesh's albedo is modulated by the same kind of noise at a
// finer scale (the head is a few scene radii closer than the backdrop).
// Neither is hair: the ground truth (mask, depth, normal, orientation) and
// the hair coverage do not change.
//
// Value noise (Perlin 1985's lattice noise without gradients; "ours" for the
// exact form): a hash of the integer lattice point (seeded) gives a value in
// [0, 1] at each corner of the unit cube, interpolated with the quintic fade
// 6t^5 - 15t^4 + 10t^3 (C2, so no lattice artefacts that SIFT could latch
// onto). texture_value sums `octaves` of it, frequency doubling and
// amplitude 0.65 each octave (more high frequency than 1/f noise: features
// at several SIFT scales), normalised to [0, 1].
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "hairfab/render/hair_bsdf.h"

namespace hairfab {

// One octave of value noise at p (lattice period 1), in [0, 1]; seed picks
// an independent field. Deterministic and thread-safe.
float value_noise(const Eigen::Vector3f& p, std::uint32_t seed);
// `octaves` (>= 1) octaves, coarsest lattice period `cell` (> 0), in [0, 1].
float texture_value(const Eigen::Vector3f& p, float cell, int octaves, std::uint32_t seed);
// Three independent texture_value fields (one per channel), mapped to
// [lo, hi] per channel.
Rgb texture_color(const Eigen::Vector3f& p, float cell, int octaves, std::uint32_t seed, float lo,
                  float hi);

// A disc light fixed in the world (see the header comment).
struct FixedAreaLight {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // of the disc
  Eigen::Vector3f axis_u = Eigen::Vector3f::UnitX();  // unit, in the disc's plane
  Eigen::Vector3f axis_v = Eigen::Vector3f::UnitY();  // unit, in the disc's plane
  float disc_radius = 0.f;
  float intensity = 0.f;  // total radiant intensity (grey) of the disc

  // scene_centre/scene_radius: the bounding sphere of the scene (> 0).
  static FixedAreaLight place(const Eigen::Vector3f& scene_centre, float scene_radius,
                              float elevation_deg, float azimuth_deg, float distance,
                              float angular_radius_deg, float strength);
  // The point of the disc for (u1, u2) in [0, 1)^2, uniform in area.
  Eigen::Vector3f sample(double u1, double u2) const;
};

// The textured studio's backdrop sphere and head texture.
struct StudioTexture {
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius = 1.f;         // backdrop sphere
  float backdrop_cell = 1.f;  // coarsest lattice period on the backdrop
  float head_cell = 1.f;      // ... on the head
  std::uint32_t seed = 0;

  // Backdrop radius = radius_in_scene_radii x scene_radius; cells: radius / 12
  // (a few hundred coarse cells around the sphere) and scene_radius / 6.
  static StudioTexture place(const Eigen::Vector3f& scene_centre, float scene_radius,
                             float radius_in_scene_radii, std::uint32_t seed);
  // Where a ray from inside the sphere leaves it (the far root); nullopt
  // for an origin outside or a zero direction.
  std::optional<Eigen::Vector3f> backdrop_hit(const Eigen::Vector3f& origin,
                                              const Eigen::Vector3f& direction) const;
  // Emitted radiance of the backdrop point p, in [0.04, 0.85] per channel.
  Rgb backdrop_radiance(const Eigen::Vector3f& p) const;
  // base albedo times a texture factor in [0.2, 1.8] per channel, clamped to [0, 1].
  Rgb head_albedo(const Eigen::Vector3f& p, const Rgb& base) const;
};

}  // namespace hairfab
