// What the mesh filters of Echevarria et al. 2014 section 6.2 read: the
// line integral convolution (mesh_lic.h) and the shock filter
// (mesh_shock.h) run per vertex on a TriMesh with a per-vertex orientation
// tensor (vertex_tensor.h) and the size of one input-image pixel on the
// surface (the re-projection of section 8: "the parameters given in 6.1 were
// determined for input images ... and transferred to the mesh domain for the
// 3D filter via re-projection onto the proxy geometry").
//
// Rules both filters share (ours, the paper does not discuss them):
// - A vertex is filtered when it is active, its tensor is known and its
//   pixel_size is > 0; every other vertex keeps its values exactly.
// - A sample point x_k (a SurfacePoint) is readable when no inactive vertex
//   has a barycentric weight > 1e-6 in it: inactive values never enter an
//   average or a min/max, as the image filters' mask. A walk (the flow line
//   of the LIC, the gradient line of the shock filter) ends at its first
//   unreadable sample: hair is not smoothed across a gap of background.
// - Walks start at the vertex in one of its non-degenerate faces; a vertex
//   with no such face keeps its values.
#pragma once

#include <cstdint>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/geometry/surface_trace.h"
#include "hairfab/stylize/vertex_tensor.h"

namespace hairfab {

struct MeshFilterField {
  const TriMesh& mesh;
  const MeshTopology& topology;                // MeshTopology(mesh)
  const std::vector<VertexTensor>& tensors;    // #V, sign-free O_g / O_t; unknown = zero
  const std::vector<float>& pixel_size;        // #V, mesh units per input pixel; 0 = unseen
  const std::vector<char>* active = nullptr;   // #V, vertices filtered and sampled (hair); null = all
  double step = 0;                             // arc length per step, mesh units; 0 = mean_edge_length(mesh)
};

// The longest walk either filter takes, in steps, each way: a huge
// pixel_size / step ratio (a coarse mesh seen by a close camera, or a bad
// re-projection) costs at most this much per vertex instead of hanging.
inline constexpr int kMaxMeshFilterSteps = 200;

namespace detail {

// The validated field, ready for per-vertex work.
struct PreparedMeshField {
  double step = 0;  // resolved (> 0 unless the mesh has no usable edge)
  // Per vertex: a SurfacePoint at the vertex in a non-degenerate incident
  // face; face == MeshTopology::kInvalid when it has none.
  std::vector<SurfacePoint> start;
  const std::vector<char>* active = nullptr;

  bool is_active(std::size_t v) const { return !active || (*active)[v] != 0; }
};

// Checks every input of a mesh filter (sizes, finiteness, signs; `what`
// names the filter in messages) and prepares it. Throws InvalidArgument on
// size mismatches and bad values, InvalidData when topology is not the
// mesh's.
PreparedMeshField prepare_mesh_field(const MeshFilterField& field, const std::vector<float>& values,
                                     std::size_t channels, const char* what);

// Whether the vertex is filtered at all (see the rules above).
bool filters_vertex(const MeshFilterField& field, const PreparedMeshField& prepared, std::size_t v);

// Whether sample point sp reads an inactive vertex (see the rules above).
bool reads_inactive(const MeshFilterField& field, const PreparedMeshField& prepared, const SurfacePoint& sp);

}  // namespace detail
}  // namespace hairfab
