// Which views see each vertex of a proxy mesh, and how well (Echevarria et
// al. 2014 section 5.1): stage 1 of `hairfab stylize`.
//
// A view j samples vertex p (normal n) when
//   - p is in front of camera j and projects inside its image,
//   - the foreshortening weight omega^j = max(<n, v^j>, 0) is positive, v^j
//     the unit vector from p towards camera j's centre (eq. 1),
//   - the segment from p (lifted by visibility_offset along n) to the camera
//     centre hits no face of the mesh (Embree, spatial/ray_caster.h): the
//     proxy occludes itself (the back of the head, a ponytail), and
//   - with a hair mask for view j, p is a hair vertex (mesh.hair_mask > 0.5)
//     only if its pixel is in the mask (> 0.5): the proxy is a coarse
//     envelope whose silhouette overhangs the hair, and there the photo
//     shows the backdrop. Non-hair vertices ignore the masks; a mesh
//     without hair_mask is all hair (a hair-only proxy).
// "Inside the image" and "in the mask" are core in_mask's test at the
// pixel's index-space position (COLMAP pixel - 0.5), the one the 2D
// filters use: within the outermost pixel centres, nearest mask pixel.
// The single best view j* is the one of largest omega^j (section 5.2).
//
// pixel_size: the length on the mesh (mesh units) that one pixel of the
// best view covers at the vertex, depth_z / f (the re-projection by which
// the paper transfers its pixel parameters to the mesh, section 8); the
// foreshortening is not divided out (it would blow up at grazing views).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct VertexViewsOptions {
  // Lift of the visibility ray's origin along the normal, in mean edge
  // lengths, so a ray does not hit the faces around its own vertex.
  double visibility_offset = 0.5;
  // Views with omega^j below this are not used (grazing views smear colours
  // along the surface). The paper weights them by omega only; ours.
  double min_foreshortening = 0.05;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("visibility_offset", s.visibility_offset,
      {.min = 0, .max = 10, .help = "lift of the visibility ray along the normal, in mean edge lengths"});
    v("min_foreshortening", s.min_foreshortening,
      {.min = 0, .max = 1, .help = "views seeing a vertex at a smaller cos(angle) are not used",
       .ref = "ours; Echevarria et al. 2014 eq. 1 weights by omega = max(<n, v>, 0)"});
  }
};

// The most views compute_vertex_views takes (a per-vertex bit set of the
// views that see it; the paper uses 8 of its 40).
inline constexpr std::size_t kMaxVertexViews = 64;

struct ViewSample {
  std::uint32_t view = 0;                            // index into the cameras
  float weight = 0.f;                                // omega^j = <n, v^j> > 0 (eq. 1)
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();  // COLMAP pixel coordinates (top-left centre at 0.5)
};

struct VertexViews {
  // Compressed rows: the samples of vertex v are samples[offsets[v] ..
  // offsets[v + 1]), in increasing view order.
  std::vector<std::uint32_t> offsets;  // #V + 1
  std::vector<ViewSample> samples;
  std::vector<std::int32_t> best;      // #V: index into `samples` of j* (largest omega), -1 = unseen
  std::vector<float> pixel_size;       // #V: mesh units per pixel of the best view, 0 = unseen

  std::size_t num_vertices() const { return best.size(); }
  std::span<const ViewSample> of(std::size_t v) const {
    return {samples.data() + offsets[v], samples.data() + offsets[v + 1]};
  }
  bool seen(std::size_t v) const { return best[v] >= 0; }
  const ViewSample& best_sample(std::size_t v) const { return samples[static_cast<std::size_t>(best[v])]; }
  std::size_t num_unseen() const;
};

// mesh: validated, with unit vertex normals (mesh.normals, #V) and faces;
// cameras: the views (undistortion is the camera's: project() applies it);
// masks: empty, or one entry per camera, each null (no mask for that view)
// or a 1-channel image of that camera's size. Parallel over vertices.
// Two passes over the vertices: which views see each one (a shadow ray per
// view that passes the cheap tests), then the compressed rows.
// Throws InvalidArgument: no normals, no cameras or more than
// kMaxVertexViews, an invalid camera, masks of the wrong count or size, bad
// options; InvalidData: an invalid mesh or one without faces.
VertexViews compute_vertex_views(const TriMesh& mesh, std::span<const Camera> cameras,
                                 std::span<const Image* const> masks = {},
                                 const VertexViewsOptions& options = {});

}  // namespace hairfab
