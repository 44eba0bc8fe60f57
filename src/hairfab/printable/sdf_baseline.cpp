// Baseline `sdf` (Chen et al. Fig. 9c, their reference [30]): spheres
// centred on points sampled along the strands, rasterised into a
// narrow-band signed distance field (OpenVDB ParticlesToLevelSet, a CSG
// union), closed morphologically and meshed at the zero level.
//
// Closing (dilation by c, then erosion by c) of a union of spheres of
// radius r: the dilation of a union of balls is the union of the dilated
// balls, so the spheres are rasterised directly with radius r + c and only
// the erosion remains. The rasterised field is not a distance inside (a
// minimum over spheres underestimates the depth between them, exactly where
// the closing builds its bridges), so it is first rebuilt into a true
// signed distance field over its narrow band, which is made c + 2 voxels
// deep (OpenVDB sdfToSdf: fast sweeping, Zhao 2005, solves the eikonal
// equation from the zero crossing), and the eroded surface is its level -c.
// This is the exact erosion up to the voxel discretisation, and much faster
// than a level-set motion by c (LevelSetFilter::offset: CFL-limited steps,
// each renormalising the band) or a rebuild through a mesh.
#include "hairfab/printable/sdf_baseline.h"
#include "hairfab/printable/vdb_iso_surface.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/printable/voxel_baseline.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// Most sample spheres accepted (24 bytes each, and each rasterised over
// ~(2 (r + band))^3 voxels): beyond this the run time, not memory, is the
// problem.
constexpr double kMaxParticles = 1e8;

// The particle list interface ParticlesToLevelSet reads (see its header).
struct Particles {
  using PosType = openvdb::Vec3R;  // read by the point partitioner
  std::vector<openvdb::Vec3R> positions;
  openvdb::Real radius = 0;
  std::size_t size() const { return positions.size(); }
  void getPos(std::size_t n, openvdb::Vec3R& xyz) const { xyz = positions[n]; }
  void getPosRad(std::size_t n, openvdb::Vec3R& xyz, openvdb::Real& rad) const {
    xyz = positions[n];
    rad = radius;
  }
};

}  // namespace

void SdfOptions::validate(const std::string& path) const { validate_fields(*this, path); }

TriMesh sdf_baseline(const Strands& strands, const SdfOptions& options) {
  options.validate();
  const double radius_voxels = options.sample_radius_voxels + options.closing_voxels;
  // Narrow band of the rasterisation, voxels: deep enough to hold the
  // eroded surface at -c with the sweeping stencil around it.
  const double half_width = std::max(3.0, options.closing_voxels + 2.0);
  const double dx = detail::checked_voxel_size(
      strands, options.voxel_size,
      radius_voxels + half_width + 1.0, "sdf baseline");

  // Sample count first, so that an absurd spacing fails before allocating.
  const double spacing = options.sample_spacing_voxels * dx;
  double count = 0;
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    count += 1;
    for (std::size_t i = 1; i < pts.size(); ++i)
      count += std::ceil(double((pts[i] - pts[i - 1]).norm()) / spacing);
  }
  if (!(count <= kMaxParticles))
    throw InvalidData("sdf baseline: " + std::to_string(count) +
                      " sample spheres (at most 1e8); raise sample_spacing_voxels or voxel_size");
  init_openvdb();

  Particles particles;
  particles.radius = radius_voxels * dx;
  particles.positions.reserve(std::size_t(count));
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    auto at = [](const Vec3f& p) { return openvdb::Vec3R(p.x(), p.y(), p.z()); };
    particles.positions.push_back(at(pts[0]));
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const openvdb::Vec3R a = at(pts[i - 1]), b = at(pts[i]);
      const double n = std::ceil((b - a).length() / spacing);
      for (double k = 1; k <= n; ++k) particles.positions.push_back(a + (b - a) * (k / n));
    }
  }

  using openvdb::FloatGrid;
  FloatGrid::Ptr grid = openvdb::createLevelSet<FloatGrid>(dx, half_width);
  {
    openvdb::tools::ParticlesToLevelSet<FloatGrid> raster(*grid);
    raster.rasterizeSpheres(particles);
    raster.finalize(/*prune=*/true);
  }
  particles.positions = {};
  double iso = 0.0;
  if (options.closing_voxels > 0.0) {
    grid = openvdb::tools::sdfToSdf(*grid, 0.f, 1);
    iso = -options.closing_voxels * dx;  // negative inside: erosion by c
  }

  return detail::vdb_iso_surface(*grid, iso, strands.unit, "sdf baseline");
}

}  // namespace hairfab
