// Baseline `voxel` (Chen et al. Fig. 9b: the preprocessing of Zhang et al.,
// "Data-driven hair modeling from a few views", 2017): the strands are
// rasterised into an occupancy grid, the occupancy is blurred with a
// Gaussian filter, and the iso-surface at `iso` is extracted (OpenVDB
// volume-to-mesh). Smooth, loses strand-scale detail.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct VoxelOptions {
  // Voxel edge in strand units; 0 = auto (bounding-box diagonal / 200).
  double voxel_size = 0.0;
  // Gaussian blur width in voxels (sigma).
  double blur_sigma_voxels = 2.0;
  // Iso-value of the blurred occupancy in (0, 1).
  double iso = 0.2;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("voxel_size", s.voxel_size, {.min = 0, .help = "voxel edge in strand units (0 = bounding-box diagonal / 200)"});
    v("blur_sigma_voxels", s.blur_sigma_voxels,
      {.min = 0, .max = 100, .min_exclusive = true, .help = "Gaussian blur sigma in voxels",
       .ref = "Chen et al. Fig. 9b (Zhang et al. 2017)"});
    v("iso", s.iso, {.min = 0, .max = 1, .min_exclusive = true, .help = "iso-value of the blurred occupancy (< 1)"});
  }
  // The fields, and iso < 1.
  void validate(const std::string& path = "voxel") const;
};

// Closed iso-surface, outward oriented, in the strands' frame and unit.
// Throws InvalidArgument / InvalidData (empty strands, NaN, grid > 2^30
// voxels).
TriMesh voxel_baseline(const Strands& strands, const VoxelOptions& options = {});

namespace detail {

// Internal, shared by the voxel and sdf baselines (not part of the API).

// Largest number of voxels of the (dense) bounding grid either baseline
// accepts; the sparse VDB grids hold far fewer, but the bound keeps index
// coordinates in range and run times finite.
inline constexpr double kMaxGridVoxels = 1073741824.0;  // 2^30

// The voxel size in force: `voxel_size` when > 0, else the bounding-box
// diagonal / 200. Validates the strands (InvalidData: none, NaN, empty
// strands, a zero-extent box with auto voxel size) and checks that the
// bounding box grown by pad_voxels on every side holds at most
// kMaxGridVoxels voxels (InvalidData naming `what` otherwise), before
// anything is allocated.
double checked_voxel_size(const Strands& strands, double voxel_size, double pad_voxels,
                          const char* what);

// The triangles and quads of OpenVDB's volumeToMesh as one TriMesh: quads
// are split along their shorter diagonal and the faces oriented so that the
// enclosed volume is positive. Throws InvalidData naming `what` when there is
// no face (the iso-surface is empty).
TriMesh vdb_polygons_to_mesh(std::vector<Vec3f> points,
                             const std::vector<std::array<std::uint32_t, 3>>& triangles,
                             const std::vector<std::array<std::uint32_t, 4>>& quads,
                             LengthUnit unit, const char* what);

}  // namespace detail

}  // namespace hairfab
