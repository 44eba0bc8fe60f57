// Mesh previews: a TriMesh with per-vertex colours (or one base colour)
// rendered with a headlight (a point light at the camera), an optional key
// light that casts shadows, and ambient light; ray cast with Embree
// (geometry/ray_caster.h), jittered supersampling. The previews of every
// pipeline's output (printable, stylized) and of the demo.
#pragma once

#include <Eigen/Core>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct MeshRenderOptions {
  // Colour of meshes without per-vertex colours (linear RGB).
  Eigen::Vector3f base_color{0.72f, 0.72f, 0.72f};
  // Background (linear RGB); its pixels get alpha 0.
  Eigen::Vector3f background{1.f, 1.f, 1.f};
  float headlight = 0.75f;
  float key_light = 0.35f;
  float ambient = 0.15f;
  // Key light direction in camera space (x right, y down, z forward), from
  // the scene towards the light: above and to the left of the camera.
  Eigen::Vector3f key_direction{-0.5f, -0.8f, -0.4f};
  bool shadows = true;
  bool smooth = true;
  int samples_per_pixel = 4;
  unsigned seed = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("base_color", s.base_color,
      {.min = 0, .max = 1, .help = "colour of faces without vertex colours (linear RGB)"});
    v("background", s.background,
      {.min = 0, .help = "background radiance (linear RGB); alpha 0 there"});
    v("headlight", s.headlight,
      {.min = 0, .help = "diffuse albedo scale of the headlight (a light at the camera)"});
    v("key_light", s.key_light, {.min = 0, .help = "diffuse albedo scale of the key light"});
    v("ambient", s.ambient, {.min = 0, .help = "ambient term"});
    v("key_direction", s.key_direction,
      {.help = "key light direction in camera space (towards the light), non-zero"});
    v("shadows", s.shadows,
      {.help = "Mesh: the key light casts shadows (this flag: none)", .flag = "no-shadows"});
    v("smooth", s.smooth,
      {.help = "Mesh: interpolated vertex normals (this flag: flat shading, face normals)",
       .flag = "flat"});
    v("samples_per_pixel", s.samples_per_pixel,
      {.min = 1, .max = 1024, .help = "jittered samples per pixel"});
    v("seed", s.seed, {.help = "seed of the jitter"});
  }
  // The ranges above; key_direction must not be zero.
  void validate() const;
};

// RGBA image (camera.width x camera.height, linear RGB; alpha = the pixel's
// mesh coverage). Throws InvalidArgument for bad options or camera and
// InvalidData for an invalid or empty mesh.
Image render_mesh(const TriMesh& mesh, const Camera& camera, const MeshRenderOptions& options = {});

}  // namespace hairfab
