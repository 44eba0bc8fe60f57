// How well a colored proxy shows the hair: the evaluation of `hairfab
// stylize` (docs/stylize.md), for the stylized colors and for the two plain
// colorizations Echevarria et al. 2014 compare with in Fig. 6: (a) the
// single best view, all frequencies; (b) the foreshortening-weighted
// average of all views, all frequencies.
//
//   flow_error_deg   mean angle between the colors' own dominant direction
//                    (mesh_structure_tensor of the sRGB colors: its tangent)
//                    and the true strand tangent at the vertex, degrees in
//                    [0, 90] (sign-free); lower = the colors follow the hair
//   seam_jump        mean sRGB color distance across the mesh edges whose two
//                    vertices have different best views, divided by the mean
//                    across the other edges (1 = no seam); lower = fewer seams
//   gradient_energy  mean squared V (HSV value) difference across edges,
//                    weighted by cos^2 of the edge's angle to the combined
//                    view gradient O_g, per unit edge length squared (in
//                    pixels of the best view), of V smoothed along the
//                    tangents first (LIC, sigma 10 px: what runs along the
//                    hair counts, speckle noise does not); higher = sharper
//                    across the hair (averaging blurs it)
// Only hair vertices that some view sees count.
#pragma once

#include <span>
#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/stylize/vertex_tensor.h"
#include "hairfab/stylize/vertex_views.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class PlainColoring { kBestView, kAverage };

// Linear RGB per vertex from the photos (as stored, sRGB-encoded), sampled
// bilinearly at the vertex's pixels: the best view's, or the omega-weighted
// average of every view's (eq. 1 on all frequencies). Unseen vertices: 0.
std::vector<Vec3f> plain_vertex_colors(const VertexViews& views, std::span<const Image> photos,
                                       PlainColoring coloring);

struct StylizeMetrics {
  double flow_error_deg = 0;
  double seam_jump = 0;
  double gradient_energy = 0;
  std::size_t vertices = 0;  // hair vertices measured

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("flow_error_deg", s.flow_error_deg, {.unit = "deg"});
    v("seam_jump", s.seam_jump);
    v("gradient_energy", s.gradient_energy);
    v("vertices", s.vertices);
  }
};

// mesh: the proxy (positions, faces, normals); colors: linear RGB (#V);
// true_tangents: #V (zero = unknown, left out of flow_error_deg); tensors:
// the combined view tensors (#V); hair: #V. Throws InvalidArgument on size
// mismatches.
StylizeMetrics measure_stylization(const TriMesh& mesh, const std::vector<Vec3f>& colors,
                                   const std::vector<Vec3f>& true_tangents, const VertexViews& views,
                                   const std::vector<VertexTensor>& tensors, const std::vector<char>& hair);

}  // namespace hairfab
