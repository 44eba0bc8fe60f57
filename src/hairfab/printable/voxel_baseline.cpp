// Baseline `voxel` (Chen et al. Fig. 9b, after Zhang et al. 2017): the
// signed distance field of tubes around the strands on a sparse grid,
// blurred with an almost-Gaussian filter, then the iso-surface by OpenVDB's
// volume-to-mesh.
//
// The tubes are spheres every voxel along each strand, rasterised as a
// narrow-band level set (OpenVDB ParticlesToLevelSet, a CSG union: outside
// it is the exact distance to the union). The band is then widened by fast
// sweeping (dilateSdf, Zhao 2005) to the blur's reach, so that every value
// the blur reads near the surface is a distance, not the band's clamp.
//
// The Gaussian is approximated by successive box (mean) filters: n passes of
// a box of odd width m have variance n (m^2 - 1) / 12 (Wells, "Efficient
// synthesis of Gaussian filters by cascaded uniform filters", IEEE PAMI
// 8(2), 1986), and mixing two widths m and m + 2 matches a given sigma
// closely (Kovesi, "Fast almost-Gaussian filtering", DICTA 2010). OpenVDB's
// own Filter::gaussian is four passes of one width, which only reaches
// sigmas sqrt(4 w (w + 1) / 3) = 1.63, 2.83, 4.0, ... voxels.
#include "hairfab/printable/voxel_baseline.h"
#include "hairfab/printable/vdb_iso_surface.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/Filter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

// Half-widths w (box of 2 w + 1 voxels) of kPasses box filters whose
// cascade has variance closest to sigma^2 (Kovesi 2010). Passes of width 0
// are left out.
constexpr int kPasses = 4;
std::vector<int> box_half_widths(double sigma) {
  const double var = sigma * sigma;
  const double m_ideal = std::sqrt(12.0 * var / kPasses + 1.0);
  int ml = int(std::floor(m_ideal));
  if (ml % 2 == 0) --ml;
  ml = std::max(ml, 1);
  const int mu = ml + 2;
  int best_k = 0;  // passes of width ml; kPasses - k of width mu
  double best_err = HUGE_VAL;
  for (int k = 0; k <= kPasses; ++k) {
    const double v = (k * (ml * ml - 1.0) + (kPasses - k) * (mu * mu - 1.0)) / 12.0;
    if (std::abs(v - var) < best_err) {
      best_err = std::abs(v - var);
      best_k = k;
    }
  }
  std::vector<int> widths;
  for (int i = 0; i < kPasses; ++i) {
    const int m = i < best_k ? ml : mu;
    if (m > 1) widths.push_back(m / 2);
  }
  return widths;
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

namespace detail {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

std::vector<Vec3f> strand_samples(const Strands& strands, double spacing, const char* what) {
  double count = 0;  // first, so that an absurd spacing fails before allocating
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    count += 1;
    for (std::size_t i = 1; i < pts.size(); ++i)
      count += std::ceil(double((pts[i] - pts[i - 1]).norm()) / spacing);
  }
  if (!(count <= kMaxParticles))
    throw InvalidData(std::string(what) + ": " + std::to_string(count) +
                      " strand samples (at most 1e8); raise the voxel size");
  std::vector<Vec3f> out;
  out.reserve(std::size_t(count));
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    out.push_back(pts[0]);
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Vec3f a = pts[i - 1], b = pts[i];
      const double n = std::ceil(double((b - a).norm()) / spacing);
      for (double k = 1; k <= n; ++k) out.push_back(a + (b - a) * float(k / n));
    }
  }
  return out;
}

double checked_voxel_size(const Strands& strands, const VoxelGridOptions& grid, double pad_voxels,
                          const char* what) {
  if (strands.empty()) throw InvalidData(std::string(what) + ": no strands");
  strands.validate();  // NaN / Inf points, empty strands, broken offsets
  if (strands.num_points() == 0) throw InvalidData(std::string(what) + ": strands have no points");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL), hi = -lo;
  for (const Vec3f& p : strands.points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const double diag = (hi - lo).norm();
  double dx = grid.voxel_size;
  if (!(dx > 0.0)) {
    if (!(diag > 0.0))
      throw InvalidData(std::string(what) +
                        ": the strands' bounding box is a point; give grid.voxel_size explicitly");
    dx = diag / grid.diagonal_divisions;
  }
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a) voxels *= (hi[a] - lo[a]) / dx + 2.0 * pad_voxels + 1.0;
  const double far = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) / dx + pad_voxels;
  if (!(voxels <= kMaxGridVoxels) || !(far < 1e9))
    throw InvalidData(std::string(what) + ": voxel size " + std::to_string(dx) +
                      " gives a grid of " + std::to_string(voxels) + " voxels (at most 2^30); " +
                      "raise grid.voxel_size");
  return dx;
}

TriMesh vdb_polygons_to_mesh(std::vector<Vec3f> points,
                             const std::vector<std::array<std::uint32_t, 3>>& triangles,
                             const std::vector<std::array<std::uint32_t, 4>>& quads,
                             LengthUnit unit, const char* what) {
  TriMesh mesh;
  mesh.unit = unit;
  mesh.positions = std::move(points);
  mesh.faces.reserve(triangles.size() + 2 * quads.size());
  for (const auto& t : triangles) mesh.faces.push_back({t[0], t[1], t[2]});
  for (const auto& q : quads) {
    // The shorter diagonal gives the better-shaped pair of triangles.
    const auto& p = mesh.positions;
    if ((p[q[0]] - p[q[2]]).squaredNorm() <= (p[q[1]] - p[q[3]]).squaredNorm()) {
      mesh.faces.push_back({q[0], q[1], q[2]});
      mesh.faces.push_back({q[0], q[2], q[3]});
    } else {
      mesh.faces.push_back({q[0], q[1], q[3]});
      mesh.faces.push_back({q[1], q[2], q[3]});
    }
  }
  if (mesh.faces.empty())
    throw InvalidData(std::string(what) + ": the iso-surface is empty");
  // OpenVDB winds faces for its level-set convention (negative inside);
  // which way that lands relative to ours depends on the sign convention of
  // the field, so the sign of the volume decides.
  if (mesh.signed_volume() < 0.0)
    for (Face& f : mesh.faces) std::swap(f[1], f[2]);
  return mesh;
}

TriMesh vdb_iso_surface(const openvdb::FloatGrid& grid, double iso, LengthUnit unit,
                        const char* what) {
  std::vector<openvdb::Vec3s> vdb_points;
  std::vector<openvdb::Vec3I> vdb_tris;
  std::vector<openvdb::Vec4I> vdb_quads;
  openvdb::tools::volumeToMesh(grid, vdb_points, vdb_tris, vdb_quads, iso, 0.0);
  std::vector<Vec3f> points(vdb_points.size());
  for (std::size_t i = 0; i < vdb_points.size(); ++i)
    points[i] = Vec3f(vdb_points[i].x(), vdb_points[i].y(), vdb_points[i].z());
  std::vector<std::array<std::uint32_t, 3>> tris(vdb_tris.size());
  for (std::size_t i = 0; i < vdb_tris.size(); ++i)
    tris[i] = {vdb_tris[i][0], vdb_tris[i][1], vdb_tris[i][2]};
  std::vector<std::array<std::uint32_t, 4>> quads(vdb_quads.size());
  for (std::size_t i = 0; i < vdb_quads.size(); ++i)
    quads[i] = {vdb_quads[i][0], vdb_quads[i][1], vdb_quads[i][2], vdb_quads[i][3]};
  return vdb_polygons_to_mesh(std::move(points), tris, quads, unit, what);
}

}  // namespace detail

void VoxelOptions::validate(const std::string& path) const { validate_fields(*this, path); }

TriMesh voxel_baseline(const Strands& strands, const VoxelOptions& options) {
  options.validate();
  const std::vector<int> widths = box_half_widths(options.blur_sigma_voxels);
  int support = 0;  // voxels the blur reaches
  for (int w : widths) support += w;
  // Band: the blur's reach beyond the (shifted) surface, and a voxel more
  // for the iso-crossing.
  const int band = support + 2 + int(std::ceil(std::abs(options.level_voxels)));
  const double dx = detail::checked_voxel_size(strands, options.grid,
                                               options.strand_radius_voxels + band + 1, "voxel baseline");
  detail::init_openvdb();

  // 1. Signed distance of the tubes: spheres every voxel along the strands.
  using openvdb::FloatGrid;
  constexpr int kRasterBand = 3;  // voxels; widened below
  FloatGrid::Ptr grid = openvdb::createLevelSet<FloatGrid>(dx, kRasterBand);
  {
    Particles particles;
    particles.radius = options.strand_radius_voxels * dx;
    for (const Vec3f& p : detail::strand_samples(strands, dx, "voxel baseline"))
      particles.positions.emplace_back(p.x(), p.y(), p.z());
    openvdb::tools::ParticlesToLevelSet<FloatGrid> raster(*grid);
    raster.rasterizeSpheres(particles);
    raster.finalize(/*prune=*/true);
  }
  if (band > kRasterBand)
    grid = openvdb::tools::dilateSdf(*grid, band - kRasterBand, openvdb::tools::NN_FACE_EDGE_VERTEX);

  // 2. Blur (the filter updates the band's voxels, reading its neighbours).
  {
    openvdb::tools::Filter<FloatGrid> filter(*grid);
    for (int w : widths) filter.mean(w, 1);
  }

  // 3. Iso-surface (adaptivity 0: uniform, watertight).
  return detail::vdb_iso_surface(*grid, options.level_voxels * dx, strands.unit, "voxel baseline");
}

}  // namespace hairfab
