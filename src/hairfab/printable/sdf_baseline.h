// Baseline `sdf` (Chen et al. Fig. 9c, their reference [30]): a signed
// distance field from volumetric point samples around the strands (points
// along every strand, rasterised as spheres into a narrow-band level set:
// OpenVDB ParticlesToLevelSet), then the zero iso-surface.
#pragma once

#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct SdfOptions {
  // Voxel edge in strand units; 0 = auto (bounding-box diagonal / 200).
  double voxel_size = 0.0;
  // Radius of the sample spheres in voxels; >= 1.5 (OpenVDB needs
  // particles wider than a voxel).
  double sample_radius_voxels = 2.0;
  // Sample spacing along strands in voxels.
  double sample_spacing_voxels = 1.0;
  // Morphological closing of the level set (dilate then erode) by this many
  // voxels, to fuse neighbouring strands into one surface.
  double closing_voxels = 2.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("voxel_size", s.voxel_size, {.min = 0, .help = "voxel edge in strand units (0 = bounding-box diagonal / 200)"});
    v("sample_radius_voxels", s.sample_radius_voxels,
      {.min = 1.5, .max = 100, .help = "radius of the sample spheres in voxels (OpenVDB: > 1 voxel)",
       .ref = "Chen et al. Fig. 9c"});
    v("sample_spacing_voxels", s.sample_spacing_voxels,
      {.min = 0, .min_exclusive = true, .help = "sample spacing along strands in voxels"});
    v("closing_voxels", s.closing_voxels,
      {.min = 0, .max = 100, .help = "morphological closing (dilate, erode) in voxels"});
  }
  void validate(const std::string& path = "sdf") const;
};

// Closed iso-surface, outward oriented, in the strands' frame and unit.
TriMesh sdf_baseline(const Strands& strands, const SdfOptions& options = {});

}  // namespace hairfab
