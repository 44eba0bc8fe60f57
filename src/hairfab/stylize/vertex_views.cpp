#include "hairfab/stylize/vertex_views.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>

#include "hairfab/geometry/surface_trace.h"
#include "hairfab/spatial/ray_caster.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

std::size_t VertexViews::num_unseen() const {
  return static_cast<std::size_t>(std::count_if(best.begin(), best.end(), [](std::int32_t b) { return b < 0; }));
}

namespace {

// What one view says about one vertex before the visibility ray: the
// foreshortening weight and the pixel, or nothing. Pure and deterministic,
// so the fill pass recomputes exactly what the count pass decided on.
struct Candidate {
  float weight = 0.f;
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();
};

struct ViewData {
  const Camera* camera = nullptr;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  const Image* mask = nullptr;
};

std::optional<Candidate> candidate(const ViewData& view, const Vec3f& p, const Vec3f& n, bool is_hair,
                                   float min_weight) {
  const Eigen::Vector3d pd = p.cast<double>();
  const Eigen::Vector3d to_camera = view.center - pd;
  const double distance = to_camera.norm();
  if (!(distance > 0)) return std::nullopt;
  // omega^j = <n, v^j> (eq. 1); min_weight > 0, so a NaN or zero normal
  // never passes.
  const float weight = static_cast<float>(n.cast<double>().dot(to_camera) / distance);
  if (!(weight >= min_weight)) return std::nullopt;
  const std::optional<Eigen::Vector2d> pixel = view.camera->project(pd);
  if (!pixel || !pixel->allFinite()) return std::nullopt;
  const Eigen::Vector2f px = pixel->cast<float>();
  // in_mask works in index space (COLMAP pixel - 0.5) and is the one
  // "inside the image and the mask" test of the 2D filters: the same pixels
  // count here as there.
  if (!in_mask(is_hair ? view.mask : nullptr, view.camera->width, view.camera->height, px.x() - 0.5f,
               px.y() - 0.5f))
    return std::nullopt;
  return Candidate{weight, px};
}

}  // namespace

VertexViews compute_vertex_views(const TriMesh& mesh, std::span<const Camera> cameras,
                                 std::span<const Image* const> masks, const VertexViewsOptions& options) {
  validate_fields(options, "views");
  mesh.validate();
  if (mesh.faces.empty()) throw InvalidData("mesh has no faces: visibility needs a surface");
  const std::size_t nv = mesh.num_vertices();
  if (mesh.normals.size() != nv)
    throw InvalidArgument("mesh.normals", "must hold one unit normal per vertex (" + std::to_string(nv) + "), got " +
                                              std::to_string(mesh.normals.size()));
  if (cameras.empty()) throw InvalidArgument("cameras", "is empty: no view to take colours from");
  if (cameras.size() > kMaxVertexViews)
    throw InvalidArgument("cameras", "at most " + std::to_string(kMaxVertexViews) + " views are supported, got " +
                                         std::to_string(cameras.size()) + " (the paper uses 8)");
  if (!masks.empty() && masks.size() != cameras.size())
    throw InvalidArgument("masks", "must be empty or one per camera (" + std::to_string(cameras.size()) +
                                       "), got " + std::to_string(masks.size()));
  std::vector<ViewData> views(cameras.size());
  for (std::size_t j = 0; j < cameras.size(); ++j) {
    const Camera& camera = cameras[j];
    try {
      camera.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("cameras[" + std::to_string(j) + "]", e.what());
    }
    views[j].camera = &camera;
    views[j].center = camera.center();
    if (!masks.empty() && masks[j]) {
      const Image& m = *masks[j];
      if (m.width != camera.width || m.height != camera.height || m.channels != 1 ||
          m.data.size() != std::size_t(m.width) * m.height)
        throw InvalidArgument("masks[" + std::to_string(j) + "]",
                              "must be " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                                  " with 1 channel (its camera's size), got " + std::to_string(m.width) + "x" +
                                  std::to_string(m.height) + " with " + std::to_string(m.channels));
      views[j].mask = &m;
    }
  }

  const RayCaster caster(mesh);
  const float lift = static_cast<float>(options.visibility_offset * mean_edge_length(mesh));
  // A positive floor even at min_foreshortening = 0: eq. 1's max(<n, v>, 0)
  // gives a zero weight there, i.e. no sample.
  const float min_weight = std::max(static_cast<float>(options.min_foreshortening), 1e-6f);
  const bool has_hair_mask = !mesh.hair_mask.empty();
  const auto is_hair = [&](std::size_t v) { return !has_hair_mask || mesh.hair_mask[v] > 0.5f; };

  // Pass 1: which views see each vertex, as a bit set (the expensive part,
  // one shadow ray per candidate view); pass 2 fills the compressed rows by
  // recomputing the cheap weight and pixel of the views in the set.
  std::vector<std::uint64_t> visible(nv, 0);
  parallel_for(0, nv, [&](std::size_t v) {
    const Vec3f& p = mesh.positions[v];
    const Vec3f& n = mesh.normals[v];
    const bool hair = is_hair(v);
    std::uint64_t bits = 0;
    for (std::size_t j = 0; j < views.size(); ++j) {
      if (!candidate(views[j], p, n, hair, min_weight)) continue;
      // The segment from the lifted vertex to the camera centre (t in
      // [0, 1] of the unnormalised direction): any face on it occludes.
      const Vec3f origin = p + lift * n;
      const Vec3f direction = views[j].center.cast<float>() - origin;
      if (!direction.allFinite() || direction.squaredNorm() == 0.f) continue;
      if (caster.occluded(origin, direction, 0.f, 1.f)) continue;
      bits |= std::uint64_t(1) << j;
    }
    visible[v] = bits;
  }, 256);

  VertexViews out;
  out.offsets.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v)
    out.offsets[v + 1] = out.offsets[v] + static_cast<std::uint32_t>(std::popcount(visible[v]));
  out.samples.resize(out.offsets[nv]);
  out.best.assign(nv, -1);
  out.pixel_size.assign(nv, 0.f);

  parallel_for(0, nv, [&](std::size_t v) {
    const std::uint64_t bits = visible[v];
    if (!bits) return;
    const Vec3f& p = mesh.positions[v];
    const Vec3f& n = mesh.normals[v];
    const bool hair = is_hair(v);
    std::uint32_t k = out.offsets[v];
    std::int32_t best = -1;
    float best_weight = -1.f;
    for (std::size_t j = 0; j < views.size(); ++j) {
      if (!(bits >> j & 1)) continue;
      const std::optional<Candidate> c = candidate(views[j], p, n, hair, min_weight);
      if (!c) throw InternalError("compute_vertex_views: a view's candidate changed between the passes");
      out.samples[k] = ViewSample{static_cast<std::uint32_t>(j), c->weight, c->pixel};
      // Strictly larger: the lowest view index wins a tie, deterministically.
      if (c->weight > best_weight) best_weight = c->weight, best = static_cast<std::int32_t>(k);
      ++k;
    }
    out.best[v] = best;
    const Camera& camera = *views[out.samples[std::size_t(best)].view].camera;
    const double depth = camera.world_to_camera(p.cast<double>()).z();
    // One pixel at depth z spans z / f (the mean focal length for
    // non-square pixels) on a fronto-parallel plane.
    out.pixel_size[v] = static_cast<float>(depth / (0.5 * (camera.fx + camera.fy)));
  }, 256);
  return out;
}

}  // namespace hairfab
