// Baseline `sdf` (Chen et al. Fig. 9c, their reference [30]): a signed
// distance field from volumetric point samples around the strands (points
// along every strand, rasterised as spheres into a narrow-band level set:
// OpenVDB ParticlesToLevelSet), then the zero iso-surface.
#pragma once

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"

namespace hairfab {

struct SdfOptions {
  // Voxel edge in strand units; 0 = auto (bounding-box diagonal / 200). >= 0.
  double voxel_size = 0.0;
  // Radius of the sample spheres in voxels; >= 1.5 (OpenVDB needs
  // particles wider than a voxel).
  double sample_radius_voxels = 2.0;
  // Sample spacing along strands in voxels; > 0.
  double sample_spacing_voxels = 1.0;
  // Morphological closing of the level set (dilate then erode) by this many
  // voxels, to fuse neighbouring strands into one surface; >= 0.
  double closing_voxels = 2.0;

  void validate() const;
};

// Closed iso-surface, outward oriented, in the strands' frame and unit.
TriMesh sdf_baseline(const Strands& strands, const SdfOptions& options = {});

}  // namespace hairfab
