// The structure tensor of per-vertex values on a triangle mesh: the mesh
// colours' own orientation, O'_g of Echevarria et al. 2014 eq. 8 (section
// 6.3, the gathering step compares it with the combined view tensor), and
// the evaluation metric "the colour field's dominant direction on the mesh".
// The mesh counterpart of orient/structure_tensor.h:
//
//   S = G_sigma * sum_c (grad u_c)(grad u_c)^T
//
// - grad u_c: per face, the linear (FEM) gradient of channel c,
//   sum_i u_c,i grad phi_i with grad phi_i = n_f x e_i / (2 A_f), e_i the edge
//   opposite corner i (counter-clockwise); it lies in the face plane and is
//   exact for values linear on the face.
// - Per vertex: the area-weighted average over its incident faces (faces
//   with an inactive corner are not used, so values there never matter).
// - G_sigma: smoothing over the mesh by Jacobi iterations of neighbour
//   averaging, x <- (1 - lambda_v) x + lambda_v mean(neighbours), on the
//   area-weighted sums and the areas together (the average stays a weighted
//   average, and a vertex without faces takes its neighbours'). One
//   iteration is a random-walk step that adds lambda_v h_v^2 / 2 of variance
//   per axis (h_v^2: the mean squared length of v's edges), so K iterations
//   with lambda_v = 2 sigma_v^2 / (K h_v^2) spread like a Gaussian of
//   standard deviation sigma_v; K is the smallest count with lambda_v <= 0.5
//   everywhere, at most max_iterations (beyond it the smoothing is
//   narrower than asked). sigma_v = sigma_d (px) times the vertex's pixel
//   size (mesh units per pixel, VertexViews::pixel_size): the same
//   sigma_d = 4 px as the image tensor (section 6.1), re-projected onto the
//   mesh as the paper transfers its pixel parameters (section 8). Without
//   pixel sizes, or where one is 0 (unseen), a pixel is taken as one mean
//   edge length (ours: the proxy's tessellation is about the photos'
//   resolution of the hair).
// - The 3x3 tensor restricted to the vertex's tangent plane (unit normal
//   n_v), its 2x2 eigen-analysis: gradient = dominant eigenvector (across
//   the pattern), tangent = n x gradient, magnitudes = the two eigenvalues
//   (in (value / mesh unit)^2; only their ratio, the anisotropy, and the
//   directions are unit-free).
// Where the tensor has no preferred direction (constant values, an
// isotropic pattern) or the vertex is inactive, the result is VertexTensor{}
// (unknown). Parallel over faces and vertices; double precision.
#pragma once

#include <cstddef>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/stylize/vertex_tensor.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct MeshStructureTensorOptions {
  double sigma_d = 4.0;     // px, converted per vertex by its pixel size
  int max_iterations = 64;  // bound on the Jacobi smoothing iterations

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("sigma_d", s.sigma_d,
      {.min = 0, .max = 100, .unit = "px",
       .help = "smoothing of the mesh structure tensor, in pixels of the best view (0 = none)",
       .ref = "Echevarria et al. 2014 sec. 6.1: sigma_d = 4; on the mesh by the pixel size (sec. 8), ours"});
    v("max_iterations", s.max_iterations,
      {.min = 0, .max = 10'000,
       .help = "most neighbour-averaging iterations of the smoothing (sigma beyond ~4 edges is capped)",
       .ref = "ours: Jacobi neighbour averaging approximates the Gaussian"});
  }
};

// values: #V x channels floats, vertex-major (values[v * channels + c]);
// topology: MeshTopology(mesh); mesh with unit normals (#V); active
// (optional, #V): vertices to consider (non-zero); pixel_size (optional,
// #V): mesh units per pixel, 0 = unknown (one mean edge length).
// Throws InvalidArgument: no normals, channels 0, values / active /
// pixel_size of the wrong size, a non-finite value at an active vertex, a
// negative or non-finite pixel size, bad options; InvalidData: an invalid
// mesh, a topology not built from this mesh.
std::vector<VertexTensor> mesh_structure_tensor(const TriMesh& mesh, const MeshTopology& topology,
                                                const std::vector<float>& values, std::size_t channels,
                                                const MeshStructureTensorOptions& options = {},
                                                const std::vector<char>* active = nullptr,
                                                const std::vector<float>* pixel_size = nullptr);

}  // namespace hairfab
