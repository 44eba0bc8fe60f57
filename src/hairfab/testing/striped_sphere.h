// An analytic capture for the stylization tests and benchmarks: a sphere
// painted with stripes along its meridians (the "hair" flows from the crown
// down, so the true flow direction of every point is known), photographed
// by rings of cameras with one exact ray per pixel centre.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/color_space.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/parallel.h"

namespace hairfab::testing {

// sRGB color of the sphere at p: value stripes that vary with the
// longitude, brown hue.
inline Eigen::Vector3f stripe_srgb(const Eigen::Vector3d& p, int stripes = 28) {
  const double phi = std::atan2(p.z(), p.x());
  const float v = float(0.45 + 0.3 * std::sin(stripes * phi));
  return hsv_to_rgb({0.08f, 0.6f, v});
}

// The meridian direction (towards the crown, +y) at a point of the sphere.
inline Vec3f meridian(const Vec3f& p) {
  const Vec3f n = p.normalized();
  return (Vec3f::UnitY() - n.y() * n).normalized();
}

// `count` cameras on a ring at `elevation_deg`, distance 4 radii, looking at
// the origin.
inline std::vector<Camera> sphere_ring_cameras(int count, double elevation_deg, int width, int height,
                                               double radius = 1.0) {
  std::vector<Camera> cams;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * std::numbers::pi * i / count, e = elevation_deg * std::numbers::pi / 180;
    const Eigen::Vector3d eye =
        4.0 * radius * Eigen::Vector3d(std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a));
    cams.push_back(Camera::look_at(eye, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 38.0, width, height));
  }
  return cams;
}

// The photo of the striped sphere of `radius` at the origin (blue backdrop).
inline Image photograph_striped_sphere(const Camera& cam, double radius = 1.0, int stripes = 28) {
  Image im(cam.width, cam.height, 3);
  const Eigen::Vector3d c = cam.center();
  parallel_for(0, std::size_t(cam.height), [&](std::size_t y) {
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = cam.ray_direction({x + 0.5, double(y) + 0.5});
      const double b = c.dot(d), disc = b * b - (c.squaredNorm() - radius * radius);
      Eigen::Vector3f rgb(0.1f, 0.15f, 0.8f);
      if (disc > 0) rgb = stripe_srgb(c + (-b - std::sqrt(disc)) * d, stripes);
      for (int k = 0; k < 3; ++k) im.at(x, int(y), k) = rgb[k];
    }
  });
  return im;
}

// The sphere's mask in that photo (1 where the pixel centre's ray hits it).
inline Image striped_sphere_mask(const Camera& cam, double radius = 1.0) {
  Image im(cam.width, cam.height, 1);
  const Eigen::Vector3d c = cam.center();
  parallel_for(0, std::size_t(cam.height), [&](std::size_t y) {
    for (int x = 0; x < cam.width; ++x) {
      const Eigen::Vector3d d = cam.ray_direction({x + 0.5, double(y) + 0.5});
      const double b = c.dot(d);
      im.at(x, int(y)) = b * b - (c.squaredNorm() - radius * radius) > 0 ? 1.f : 0.f;
    }
  });
  return im;
}

// A closed latitude-longitude sphere: `rings` rings of `segments` vertices
// between the poles (rings * segments + 2 vertices), outward faces.
inline TriMesh make_uv_sphere(float radius, int rings, int segments) {
  TriMesh m;
  m.positions.push_back({0, radius, 0});
  for (int r = 1; r <= rings; ++r) {
    const double t = std::numbers::pi * r / (rings + 1);
    for (int s = 0; s < segments; ++s) {
      const double p = 2 * std::numbers::pi * s / segments;
      m.positions.push_back(radius * Vec3f(float(std::sin(t) * std::cos(p)), float(std::cos(t)),
                                           float(std::sin(t) * std::sin(p))));
    }
  }
  m.positions.push_back({0, -radius, 0});
  const auto at = [&](int r, int s) { return std::uint32_t(1 + (r - 1) * segments + (s % segments + segments) % segments); };
  const std::uint32_t bottom = std::uint32_t(m.positions.size() - 1);
  for (int s = 0; s < segments; ++s) m.faces.push_back({0, at(1, s + 1), at(1, s)});
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.faces.push_back({at(r, s), at(r, s + 1), at(r + 1, s)});
      m.faces.push_back({at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
    }
  for (int s = 0; s < segments; ++s) m.faces.push_back({bottom, at(rings, s), at(rings, s + 1)});
  return m;
}

}  // namespace hairfab::testing
