// Orientation tensor back-projection and combination (Echevarria et al. 2014
// section 6.3, eqs. 5-7): stage 3 of `hairfab stylize`. The structure
// tensors of the photos (section 6.1) are carried onto the proxy mesh's
// vertices and combined over the views that see each vertex, so that the
// mesh gets a smooth orientation field that does not follow the seams of
// the single-best-view colours (Fig. 9 c, d).
//
// Back-projection ("we project the normalized gradient direction onto the
// tangent plane at x"). Let J = d pixel / d world (2x3) be the Jacobian of
// view j's projection at the vertex x, n its unit normal and
// P_T = I - n n^T the tangent-plane projector. The image gradient g (unit,
// lambda1's eigenvector of the view's tensor at the vertex's pixel) is a
// covector: it measures how fast the intensity changes per pixel. A surface
// displacement t (tangent) moves the pixel by J t, so the intensity changes
// by g . (J t) = (J^T g) . t: the pull-back of g onto the surface is the
// tangent vector
//     g^j = P_T J^T g / |P_T J^T g|,
// the surface gradient direction of the pattern that the view saw. For an
// orthographic view along -d, J = (the image axes as rows), so this is
// exactly "projecting the gradient direction onto the tangent plane"; under
// perspective and at oblique views J^T is what keeps the result right (a
// tilted plane foreshortens the directions across the tilt, so the lifted
// direction is not the projected one). Its perpendicular in the tangent
// plane, t^j = n x g^j, is the back-projected image tangent: J t^j is along
// the image tangent since g . (J t^j) = (P_T J^T g) . t^j = 0. Both the
// image and the pixel Jacobian use the same axes (x right, y down: COLMAP
// pixels and the tensor's index space differ only by 0.5), so the downward
// image y needs no flip. J is analytic for the pinhole part
// (fx, fy, x/z, y/z) and by central differences of Camera::distort on the
// normalised image plane for the distortion (which knows which coefficients
// each model uses); the tensor is sampled with orientation_at at the
// vertex's pixel from VertexViews (COLMAP pixel - 0.5 in index space).
//
// Magnitudes: |O_g^j| = lambda1 and |O_t^j| = lambda2 of that view.
// Sign: both directions are sign-free, so g^j is reversed where
// <g^j, g^{j*}> < 0, j* the single-best view (VertexViews::best).
// Combination (5)-(7): theta^j = <g^j, g^{j*}> >= 0 after the flip (6),
//     O_g = 1/w sum_j omega^j theta^j g^j,  w = sum_j omega^j theta^j    (5)
//     |O_{g,t}| = 1/w sum_j omega^j theta^j |O_{g,t}^j|                 (7)
// O_g re-projected onto the tangent plane and normalised, O_t = n x O_g.
// A view at 90 degrees to the best one gets no weight; the best gets
// omega^{j*}, so w > 0 and eq. 5's sum has a positive component along g^{j*}:
// it never cancels.
//
// Ours, where the paper is silent:
// - A sample whose tensor has no preferred direction (flat or exactly
//   isotropic: local_orientation returns its default axes, anisotropy 0)
//   carries no direction and is left out of eqs. 5-7: its default +x axis
//   would otherwise enter eq. 5 as if measured. So is a sample whose
//   pull-back vanishes (the view sees the tangent plane edge-on) or that is
//   behind its camera. If the best view's sample is left out, the reference
//   of the sign and of eq. 6 is the remaining sample of largest omega.
// - Vertices that are unseen (VertexViews::best < 0), or with no usable
//   sample, or a zero normal, get VertexTensor{} (unknown).
#pragma once

#include <span>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/stylize/vertex_tensor.h"
#include "hairfab/stylize/vertex_views.h"

namespace hairfab {

// The Jacobian d pixel / d world (2x3, COLMAP pixels per world unit) of
// camera.project at `world`; false (and J untouched) when the point is not
// in front of the camera.
bool projection_jacobian(const Camera& camera, const Eigen::Vector3d& world, Eigen::Matrix<double, 2, 3>& J);

// One combined orientation tensor per vertex (#V).
//   mesh     with unit vertex normals (mesh.normals, #V)
//   cameras  the views; tensors[j] is structure_tensor() of view j's image
//            (3 channels E F G, camera j's width x height)
//   views    compute_vertex_views(mesh, cameras, ...)
// Parallel over vertices. Throws InvalidArgument: tensors.size() !=
// cameras.size(), a tensor of the wrong size or channel count, mesh without
// normals, views not built for this mesh (sizes, offsets, best or a view
// index out of range), an invalid camera.
std::vector<VertexTensor> transfer_tensors(const TriMesh& mesh, std::span<const Camera> cameras,
                                           std::span<const Image> tensors, const VertexViews& views);

}  // namespace hairfab
