// Directional sharpening on a triangle mesh: the shock filter of Echevarria
// et al. 2014 section 6.1 (the image version is shock_filter.h) on an
// irregular manifold (section 6.2). Per vertex, along the gradient
// direction O_g over a radius r, the vertex takes the sample of largest
// value (dilation) where the Laplacian of Gaussian of the value channel is
// negative and of smallest value (erosion) where it is positive; all
// channels of the chosen sample are copied together. sigma_g and r are in
// input-image pixels, turned into mesh units by the vertex's pixel_size.
//
// The walk along O_g is straight on the surface (trace_on_surface, both
// ways: the image filter's straight segment, unfolded across edges), with
// samples every r / ceil(r / step) (<= step, as the image filter's
// r / ceil(r) px), interpolated barycentrically.
//
// The LoG on the mesh (ours): the second derivative across the structure,
// d^2/ds^2 (G_sigma_g * I) along the same straight gradient line through
// the vertex, from samples every step out to 3 sigma_g both ways:
//   LoG(x0) ~ sum_k G''(s_k) (I(x_k) - I(x0)),  G''(s) ~ (s^2/sigma^2 - 1) exp(-s^2 / 2 sigma^2)
// (only its sign is used; subtracting I(x0) removes the bias of the
// truncated discrete kernel, whose sum is not exactly 0, so a flat patch has
// LoG 0 and is left alone, as in the image filter). Why not a mesh
// Laplacian of a Gaussian-smoothed field: the shock acts only along O_g,
// and for the flow-like pattern it is meant for (after the LIC has
// smoothed along O_t) the image LoG is that second derivative across the
// strands; the 1D form uses the walk the min/max needs anyway, takes a
// per-vertex sigma (pixel_size varies over the mesh) with no global
// diffusion, and is independent of the tessellation. It does not smooth
// along O_t, so run it after the LIC as the paper does. sigma_g is clamped
// to at least one step: finer than the tessellation there is no curvature
// to measure (values are linear inside a face).
// Where a gradient line ends early (a boundary, an inactive vertex: see
// mesh_filter_input.h) the LoG repeats the last sample (the image filter's
// replicated border) and the min/max uses the samples it has.
// Inactive vertices, unknown tensors and pixel_size 0 keep their values.
// Every output is an interpolation of input values, so no channel leaves
// its input range.
#pragma once

#include <cstddef>
#include <vector>

#include "hairfab/stylize/mesh_filter_input.h"
#include "hairfab/stylize/shock_filter.h"

namespace hairfab {

// The filtered values (#V x channels, vertex-major, as `values`).
// value_channel: the channel whose LoG and extrema decide (V of HSV).
// Throws InvalidArgument on size mismatches, non-finite values, a channel
// out of range, bad options and bad field entries; InvalidData when the
// topology is not the mesh's.
std::vector<float> mesh_shock_filter(const MeshFilterField& field, const std::vector<float>& values,
                                     std::size_t channels, std::size_t value_channel,
                                     const ShockOptions& options = {});

}  // namespace hairfab
