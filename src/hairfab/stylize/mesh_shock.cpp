// Shock filter on a mesh (Echevarria et al. 2014 sections 6.1-6.2); see
// mesh_shock.h.
#include "hairfab/stylize/mesh_shock.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

// Walks `count` samples of spacing h from the start along dir (straight on
// the surface), writing them to points; returns how many were readable
// before the walk ended.
int walk(const MeshFilterField& field, const detail::PreparedMeshField& prepared, SurfacePoint at, Vec3f dir,
         float h, int count, SurfacePoint* points) {
  for (int k = 0; k < count; ++k) {
    const SurfaceStep s = trace_on_surface(field.mesh, field.topology, at, dir, h);
    if (s.stop != StopReason::kDistance || detail::reads_inactive(field, prepared, s.end)) return k;
    points[k] = at = s.end;
    dir = s.direction;
  }
  return count;
}

float value_at(const TriMesh& mesh, const SurfacePoint& sp, const std::vector<float>& values, std::size_t channels,
               std::size_t c) {
  const Face& t = mesh.faces[sp.face];
  return sp.bary[0] * values[t[0] * channels + c] + sp.bary[1] * values[t[1] * channels + c] +
         sp.bary[2] * values[t[2] * channels + c];
}

}  // namespace

std::vector<float> mesh_shock_filter(const MeshFilterField& field, const std::vector<float>& values,
                                     std::size_t channels, std::size_t value_channel, const ShockOptions& options) {
  validate_fields(options, "shock");
  const detail::PreparedMeshField prepared = detail::prepare_mesh_field(field, values, channels, "mesh_shock");
  if (value_channel >= channels)
    throw InvalidArgument("mesh_shock.value_channel", "must be in [0, " + std::to_string(channels - 1) +
                                                          "], got " + std::to_string(value_channel));
  std::vector<float> out = values;
  if (!(options.radius > 0)) return out;
  const TriMesh& mesh = field.mesh;
  const std::size_t nv = mesh.num_vertices(), vc = value_channel;
  const double step = prepared.step;

  parallel_for(0, nv, [&](std::size_t v) {
    if (!detail::filters_vertex(field, prepared, v)) return;
    const Vec3f g = field.tensors[v].gradient;
    const double ps = field.pixel_size[v];
    // Skip a vertex whose gradient is normal to its start face (a fold):
    // there is no direction to walk in.
    {
      const Vec3f n = mesh.face_normal(prepared.start[v].face).normalized();
      if (!((g - g.dot(n) * n).norm() > 1e-3f * g.norm())) return;
    }
    SurfacePoint points[2][kMaxMeshFilterSteps];
    int got[2];

    // The sign of the LoG across the structure (see the header).
    const double sigma = std::max(options.sigma_g * ps, step);
    const int m = int(std::min<double>(kMaxMeshFilterSteps, std::ceil(3 * sigma / step)));
    const float v0 = values[v * channels + vc];
    for (int side = 0; side < 2; ++side)
      got[side] = walk(field, prepared, prepared.start[v], side ? Vec3f(-g) : g, float(step), m, points[side]);
    double log = 0;
    for (int side = 0; side < 2; ++side) {
      float last = v0;
      for (int k = 1; k <= m; ++k) {
        if (k <= got[side]) last = value_at(mesh, points[side][k - 1], values, channels, vc);
        const double s2 = double(k) * k * step * step / (sigma * sigma);
        log += (s2 - 1) * std::exp(-0.5 * s2) * double(last - v0);
      }
    }
    if (log == 0) return;
    const bool dilate = log < 0;

    // Min/max over the radius along the same line.
    const double r = options.radius * ps;
    const int n = int(std::min<double>(kMaxMeshFilterSteps, std::ceil(r / step)));
    const float h = float(r / n);
    const SurfacePoint* best = nullptr;
    float best_value = v0;
    for (int side = 0; side < 2; ++side) {
      got[side] = walk(field, prepared, prepared.start[v], side ? Vec3f(-g) : g, h, n, points[side]);
      for (int k = 0; k < got[side]; ++k) {
        const float s = value_at(mesh, points[side][k], values, channels, vc);
        if (dilate ? s > best_value : s < best_value) best_value = s, best = &points[side][k];
      }
    }
    if (!best) return;
    const Face& t = mesh.faces[best->face];
    for (std::size_t c = 0; c < channels; ++c)
      out[v * channels + c] = best->bary[0] * values[t[0] * channels + c] +
                              best->bary[1] * values[t[1] * channels + c] +
                              best->bary[2] * values[t[2] * channels + c];
  });
  return out;
}

}  // namespace hairfab
