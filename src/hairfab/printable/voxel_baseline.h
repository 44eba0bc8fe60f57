// Baseline `voxel` (Chen et al. Fig. 9b: the preprocessing of Zhang et al.,
// "A data-driven approach to four-view image-based hair modeling", 2017):
// a signed distance field of the strands (tubes of strand_radius_voxels
// around every strand), blurred with a Gaussian filter, and its iso-surface
// at level_voxels (OpenVDB volume-to-mesh). Smooth, loses strand-scale
// detail: the blur raises the field over thin, isolated strands (a lone
// strand thinner than about 1.25 sigma disappears) and fills the grooves
// between locks.
//
// Resolution: neither Chen et al. nor Zhang et al. give one. The voxel is
// the bounding-box diagonal / diagonal_divisions: 200 (the default, the
// "strong" baseline: ~1.5 mm voxels on a 200 mm print) or 100 ("paper-like":
// ~3 mm, the coarse look of Fig. 9b).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// The grid of the voxel and sdf baselines.
struct VoxelGridOptions {
  // Voxel edge in strand units; 0 = auto (bounding-box diagonal /
  // diagonal_divisions).
  double voxel_size = 0.0;
  double diagonal_divisions = 200.0;  // strong; 100 = paper-like

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("voxel_size", s.voxel_size,
      {.min = 0, .help = "voxel edge in strand units (0 = bounding-box diagonal / diagonal_divisions)"});
    v("diagonal_divisions", s.diagonal_divisions,
      {.min = 10, .max = 2000, .help = "auto voxel = bounding-box diagonal / this (200 strong, 100 paper-like)",
       .ref = "not in the papers: 100 gives Fig. 9's coarse look"});
  }
};

struct VoxelOptions {
  VoxelGridOptions grid;
  // Radius of the tubes whose signed distance is blurred, in voxels. The
  // blur raises the field over a lone tube by ~sigma sqrt(pi / 2) at its
  // axis, so tubes thinner than ~1.25 sigma vanish: a radius of sigma keeps
  // lone strands (at 1.5 voxels a sparse 600-strand hairstyle kept 36% of
  // its points inside or within 0.8 mm, at 2 voxels 90%).
  double strand_radius_voxels = 2.0;
  // Gaussian blur width in voxels (sigma).
  double blur_sigma_voxels = 2.0;
  // Level of the blurred distance field that is the surface, in voxels
  // (0 = the tubes' surface; > 0 grows it).
  double level_voxels = 0.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("grid", s.grid);
    v("strand_radius_voxels", s.strand_radius_voxels,
      {.min = 1.5, .max = 100, .help = "radius of the strand tubes of the distance field, voxels (OpenVDB: >= 1.5)"});
    v("blur_sigma_voxels", s.blur_sigma_voxels,
      {.min = 0, .max = 100, .min_exclusive = true, .help = "Gaussian blur sigma in voxels",
       .ref = "Chen et al. Fig. 9b (Zhang et al. 2017)"});
    v("level_voxels", s.level_voxels,
      {.min = -100, .max = 100, .help = "iso-level of the blurred distance field, voxels (> 0 grows the surface)"});
  }
  void validate(const std::string& path = "voxel") const;
};

// Closed iso-surface, outward oriented, in the strands' frame and unit.
// Throws InvalidArgument / InvalidData (empty strands, NaN, grid > 2^30
// voxels, nothing left after the blur).
TriMesh voxel_baseline(const Strands& strands, const VoxelOptions& options = {});

namespace detail {

// Internal, shared by the voxel and sdf baselines (not part of the API).

// Largest number of voxels of the (dense) bounding grid either baseline
// accepts; the sparse VDB grids hold far fewer, but the bound keeps index
// coordinates in range and run times finite.
inline constexpr double kMaxGridVoxels = 1073741824.0;  // 2^30

// The voxel size in force: grid.voxel_size when > 0, else the bounding-box
// diagonal / grid.diagonal_divisions. Validates the strands (InvalidData: none, NaN, empty
// strands, a zero-extent box with auto voxel size) and checks that the
// bounding box grown by pad_voxels on every side holds at most
// kMaxGridVoxels voxels (InvalidData naming `what` otherwise), before
// anything is allocated.
double checked_voxel_size(const Strands& strands, const VoxelGridOptions& grid, double pad_voxels,
                          const char* what);

// Points every `spacing` (at most) along every strand, its points included.
// Throws InvalidData naming `what` beyond 1e8 samples (before allocating).
std::vector<Vec3f> strand_samples(const Strands& strands, double spacing, const char* what);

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
