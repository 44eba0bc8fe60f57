// Baseline `sdf` (Chen et al. Fig. 9c, their reference [30]: Zhu & Bridson,
// "Animating sand as a fluid", SIGGRAPH 2005, section 4.2): the surface of
// particles sampled along the strands, from weighted averages of the
// particles' positions and radii,
//
//   phi(x) = |x - x_bar| - r_bar,  x_bar = sum_i w_i x_i / sum_i w_i,
//   r_bar = sum_i w_i r_i / sum_i w_i,  w_i = k(|x - x_i| / R),
//   k(s) = max(0, (1 - s^2)^3),
//
// on a sparse grid of the voxels within R of a particle (elsewhere
// outside), meshed at phi = 0 (OpenVDB volume-to-mesh). A lone strand
// becomes a tube of radius r; strands closer than ~2 R fuse, since x_bar
// then lies between them. Zhu & Bridson take R about twice the particle
// spacing; the particles here are every sample_spacing_voxels along each
// strand with radius particle_radius_voxels (the spacing: a tube as thick
// as the grid resolves).
//
// Resolution: not given by Chen et al.; as the voxel baseline, the voxel is
// the bounding-box diagonal / diagonal_divisions, 200 ("strong", default)
// or 100 ("paper-like").
#pragma once

#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/printable/voxel_baseline.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct SdfOptions {
  VoxelGridOptions grid;
  // Particle spacing along strands, in voxels.
  double sample_spacing_voxels = 1.0;
  // Kernel radius R in particle spacings (Zhu & Bridson: about 2).
  double kernel_radius_spacings = 2.0;
  // Particle radius r in voxels.
  double particle_radius_voxels = 1.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("grid", s.grid);
    v("sample_spacing_voxels", s.sample_spacing_voxels,
      {.min = 0.25, .max = 100, .help = "particle spacing along strands in voxels"});
    v("kernel_radius_spacings", s.kernel_radius_spacings,
      {.min = 1, .max = 10, .help = "kernel radius R in particle spacings",
       .ref = "Zhu & Bridson 2005 sec. 4.2: about 2"});
    v("particle_radius_voxels", s.particle_radius_voxels,
      {.min = 0.5, .max = 100, .help = "particle radius r in voxels (a lone strand's tube radius)"});
  }
  // The fields, and r < R (else phi < 0 at the kernel's edge: no surface).
  void validate(const std::string& path = "sdf") const;
};

// Closed iso-surface, outward oriented, in the strands' frame and unit.
// Throws InvalidArgument / InvalidData (empty strands, NaN, grid > 2^30
// voxels).
TriMesh sdf_baseline(const Strands& strands, const SdfOptions& options = {});

}  // namespace hairfab
