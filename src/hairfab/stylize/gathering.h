// Directional gathering (Echevarria et al. 2014 section 6.3, eq. 8): stage 4
// of `hairfab stylize`. The high-frequency colours come from the single-best
// view, so they have seams, while the combined orientation tensor
// (transfer_tensors) is smooth; around the seams the two disagree and the
// directional smoothing would blur across colour boundaries (Fig. 9 h).
// Gathering re-establishes the consistency (Fig. 9 e):
//
//   beta = 1 - |<O_g, O'_g>|                                           (8)
//
// O_g the combined view gradient, O'_g the gradient of the mesh colours' own
// structure tensor (mesh_structure_tensor of the current values). The paper
// writes <O_g, O'_g>; both are line fields (sign-free eigenvectors), so the
// absolute value is what measures their agreement: beta in [0, 1], 0 when
// aligned, 1 when perpendicular. Where either tensor is unknown (a flat or
// isotropic colour patch, an unseen vertex) beta = 0: there is no evidence of
// a disagreement there (ours).
//
// For a vertex with beta > tau (tau = 0.02, the paper's) the search follows
// the tangent field O_t of the combined tensor in both directions with
// trace_along_field (RK2, step = mean edge length, as the directional
// smoothing of section 6.2) to the first sample whose interpolated beta is
// below tau. With the two samples' colours c1, c2 at geodesic (traced arc
// length) distances d1, d2 the vertex gets their linear interpolation
//   c = (d2 c1 + d1 c2) / (d1 + d2),
// the nearer sample weighing more; with one side found, that sample's
// colour; with none, it is left unchanged. beta is updated the same way (so
// an updated vertex ends with beta < tau). All reads are from the values
// and beta before the update (Jacobi: deterministic and parallel).
//
// Ours, where the paper is silent:
// - The search reaches at most max_distance_px pixels, converted per vertex
//   by its pixel size (VertexViews::pixel_size; 0 or none: one mean edge
//   length per pixel), default 20 px = 2 sigma_t, the LIC kernel's reach
//   (eq. 4: l = ceil(2 sigma~_t), sigma_t = 10): a sample farther away than
//   the smoothing would ever look is not this vertex's structure; and at
//   most max_steps RK2 steps.
// - Only `active` vertices change, and a side's search stops at the first
//   sample in a face with an inactive corner (it left the region, e.g. the
//   hair), so values of inactive vertices are never used.
// - The returned beta is what the LIC uses to attenuate its samples by
//   (1 - beta).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/stylize/mesh_structure_tensor.h"
#include "hairfab/stylize/vertex_tensor.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct GatheringOptions {
  double tau = 0.02;              // discrepancy threshold
  double max_distance_px = 20.0;  // search reach, pixels
  int max_steps = 64;             // search reach, RK2 steps
  double step = 0.0;              // mesh units; 0 = mean edge length
  MeshStructureTensorOptions mesh_tensor;  // O'_g of the colours (directional_gathering)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("tau", s.tau, {.min = 0, .max = 1, .help = "vertices with discrepancy beta above this gather colours",
                     .ref = "Echevarria et al. 2014 sec. 6.3: tau = 0.02"});
    v("max_distance_px", s.max_distance_px,
      {.min = 0, .max = 1000, .unit = "px",
       .help = "how far along the tangents the search looks, in pixels of the best view",
       .ref = "ours: 2 sigma_t, the reach of the directional smoothing (Echevarria et al. 2014 eq. 4)"});
    v("max_steps", s.max_steps, {.min = 1, .max = 10'000, .help = "most RK2 steps of the search each way",
                                 .ref = "ours: bounds the search where pixels are large"});
    v("step", s.step, {.min = 0, .help = "RK2 step of the search in mesh units (0 = mean edge length)",
                       .ref = "Echevarria et al. 2014 sec. 6.2: delta = average edge length"});
    v("mesh_tensor", s.mesh_tensor);
  }
};

struct GatheringResult {
  std::vector<float> values;     // #V x channels, vertex-major
  std::vector<float> beta;       // #V, after the update
  std::size_t num_updated = 0;   // vertices whose colour changed (a sample was found)
};

// Eq. 8 per vertex: 1 - |<combined.gradient, mesh.gradient>|, 0 where either
// is unknown. Throws InvalidArgument when the sizes differ.
std::vector<float> discrepancy(const std::vector<VertexTensor>& combined,
                               const std::vector<VertexTensor>& mesh_tensors);

// The gathering step with a given beta (#V, e.g. from discrepancy()).
//   combined  #V, transfer_tensors(); its tangents are the field traced
//   values    #V x channels, vertex-major
//   active    optional #V: vertices that may change and be sampled
//   pixel_size optional #V: mesh units per pixel (0 = unknown)
// Parallel over vertices. Throws InvalidArgument: sizes, channels 0, a
// non-finite value or beta, a negative pixel size, bad options;
// InvalidData: topology not built from this mesh, an invalid mesh.
GatheringResult gather(const TriMesh& mesh, const MeshTopology& topology, const std::vector<VertexTensor>& combined,
                       const std::vector<float>& values, std::size_t channels, const std::vector<float>& beta,
                       const GatheringOptions& options = {}, const std::vector<char>* active = nullptr,
                       const std::vector<float>* pixel_size = nullptr);

// The whole step: O'_g = mesh_structure_tensor(values, options.mesh_tensor,
// active, pixel_size), beta = discrepancy(combined, O'), then gather.
// Needs mesh.normals (#V).
GatheringResult directional_gathering(const TriMesh& mesh, const MeshTopology& topology,
                                      const std::vector<VertexTensor>& combined, const std::vector<float>& values,
                                      std::size_t channels, const GatheringOptions& options = {},
                                      const std::vector<char>* active = nullptr,
                                      const std::vector<float>* pixel_size = nullptr);

}  // namespace hairfab
