// Directional smoothing along the hair on a triangle mesh: the line integral
// convolution of Echevarria et al. 2014 section 6.1 (eqs. 3-4, the image
// version is line_integral_convolution.h) carried to an irregular manifold
// as section 6.2 describes: per vertex, samples along the tangent field O_t
// at geodesic distances d_k, found by rolling RK2 steps down onto the mesh
// (Fig. 8; trace_along_field in geometry/surface_trace.h), interpolated
// barycentrically.
//
//   sigma~_t = sigma_t / 4 (1 + A)^2                 (3), A = VertexTensor::anisotropy
//   I'(x0) = 1/w [G(0) I(x0) + sum_k G(d_k) (I(x_k+) + I(x_k-))]   (4)
//
// sigma~_t is in input-image pixels (the paper's sigma_t = 10 was set on
// 2592 x 1728 photographs); the vertex's pixel_size turns it into mesh units
// (section 8's re-projection). l = ceil(2 sigma~_t / step) RK2 steps each
// way, step = MeshFilterField::step (section 6.2: a global delta, the mean
// edge length), at most kMaxMeshFilterSteps. LicOptions::step_px is not
// used on the mesh (validated only): the step is a mesh length.
//
// Choices (ours):
// - Sample weights (optional, #V, >= 0; the gathering's 1 - beta, the
//   confidence of a vertex's color) are premultiplied: a sample at x with
//   barycentrics b in face (v0, v1, v2) adds G(d) sum_i b_i w_i I(v_i) to the
//   sum and G(d) sum_i b_i w_i to w. A vertex of weight 0 thus never
//   contributes, not even partly through the faces around it; the centre
//   counts with G(0) w(x0), so a weight-0 vertex takes the average of its
//   flow line (it is filled in). Where the total weight is 0 the vertex
//   keeps its values. Without weights every w_i = 1 and this is eq. 4.
// - Inactive vertices, vertices with an unknown tensor and vertices with
//   pixel_size 0 keep their values; a flow line ends at its first sample
//   that reads an inactive vertex (mesh_filter_input.h). The RK2 midpoints
//   are not checked (they only steer). The tangent field is zero on
//   inactive vertices, so their tensors do not steer either.
// - A flow line also ends at a mesh boundary or where the field vanishes
//   (trace_along_field's stops); the weights renormalise over what is left,
//   as the image filter does at the image border.
// Channels are filtered independently with the same weights (eq. 4 per
// HSV channel).
#pragma once

#include <cstddef>
#include <vector>

#include "hairfab/stylize/line_integral_convolution.h"
#include "hairfab/stylize/mesh_filter_input.h"

namespace hairfab {

// The filtered values (#V x channels, vertex-major, as `values`).
// sample_weights: optional, #V, finite and >= 0 (see above). Throws
// InvalidArgument on size mismatches, non-finite values or weights, bad
// options, bad field entries (mesh_filter_input.h); InvalidData when the
// topology is not the mesh's.
std::vector<float> mesh_line_integral_convolution(const MeshFilterField& field, const std::vector<float>& values,
                                                  std::size_t channels, const LicOptions& options = {},
                                                  const std::vector<float>* sample_weights = nullptr);

}  // namespace hairfab
