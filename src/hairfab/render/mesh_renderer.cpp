// Mesh previews; see mesh_renderer.h.
#include "hairfab/render/mesh_renderer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {
void MeshRenderOptions::validate() const {
  validate_fields(*this, "mesh_render");
  if (!(key_direction.norm() > 0.f))
    throw InvalidArgument("mesh_render.key_direction", "must not be zero",
                          InvalidArgument::kSentence);
}

Image render_mesh(const TriMesh& mesh, const Camera& camera, const MeshRenderOptions& options) {
  options.validate();
  camera.validate();
  mesh.validate();
  if (mesh.num_faces() == 0) throw InvalidData("render_mesh: the mesh has no faces");
  const RayCaster caster(mesh);

  TriMesh shading;  // the normals (and colours) interpolated at hits
  shading.positions = mesh.positions;
  shading.faces = mesh.faces;
  if (options.smooth) {
    if (mesh.normals.size() == mesh.positions.size())
      shading.normals = mesh.normals;
    else
      shading.compute_vertex_normals();
  }
  const bool colored = mesh.colors.size() == mesh.positions.size();

  const Eigen::Vector3f eye = camera.center().cast<float>();
  const Eigen::Matrix3f cam_to_world = camera.rotation.transpose().cast<float>();
  const Eigen::Vector3f key = (cam_to_world * options.key_direction).normalized();
  const auto [lo, hi] = mesh.bounds();
  const float eps = 1e-4f * std::max((hi - lo).norm(), 1e-12f);

  Image image(camera.width, camera.height, 4);
  const int spp = options.samples_per_pixel;
  parallel_for(0, std::size_t(camera.height), [&](std::size_t row) {
    const int y = int(row);
    for (int x = 0; x < camera.width; ++x) {
      Rng rng = Rng::for_item(options.seed, std::uint64_t(y) * camera.width + x);
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float coverage = 0.f;
      for (int s = 0; s < spp; ++s) {
        // One sample at the pixel centre, the others jittered over it.
        const double jx = spp == 1 ? 0.5 : rng.uniform(), jy = spp == 1 ? 0.5 : rng.uniform();
        const Eigen::Vector3f dir =
            camera.ray_direction(Eigen::Vector2d(x + jx, y + jy)).cast<float>();
        const auto hit = caster.intersect(eye, dir);
        if (!hit) {
          sum += options.background;
          continue;
        }
        coverage += 1.f;
        const Face& f = mesh.faces[hit->face];
        const float w0 = 1.f - hit->u - hit->v;
        Eigen::Vector3f n = hit->geometric_normal;
        if (options.smooth) {
          const Eigen::Vector3f s = w0 * shading.normals[f[0]] + hit->u * shading.normals[f[1]] +
                                    hit->v * shading.normals[f[2]];
          if (s.norm() > 1e-12f) n = s.normalized();
        }
        // Two-sided: light the side the camera sees.
        if (n.dot(dir) > 0.f) n = -n;
        const Eigen::Vector3f albedo =
            colored ? Eigen::Vector3f(w0 * mesh.colors[f[0]] + hit->u * mesh.colors[f[1]] +
                                      hit->v * mesh.colors[f[2]])
                    : options.base_color;
        float light = options.ambient + options.headlight * std::max(0.f, -n.dot(dir));
        const float key_cos = n.dot(key);
        if (key_cos > 0.f) {
          const Eigen::Vector3f p = eye + hit->distance * dir;
          const bool shadowed =
              options.shadows && caster.occluded(p + eps * n, key, 0.f);
          if (!shadowed) light += options.key_light * key_cos;
        }
        sum += light * albedo;
      }
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = sum[c] / float(spp);
      image.at(x, y, 3) = coverage / float(spp);
    }
  });
  return image;
}

}  // namespace hairfab
