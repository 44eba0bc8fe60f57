#include "hairfab/printable/voxel_baseline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/testing/mesh_checks.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// A dense little hairstyle (cm): 600 short strands.
const Strands& dense_hairstyle() {
  static const Strands s = testing::generated_hairstyle(HairStyle::kShort, 600);
  return s;
}

// Fraction of the strand points inside the mesh.
double inside_fraction(const TriMesh& mesh, const Strands& s) {
  const MeshDistance dist(mesh, {.require_closed = true});
  std::size_t inside = 0;
  for (const Vec3f& p : s.points) inside += dist.inside(p) ? 1 : 0;
  return double(inside) / double(s.num_points());
}

TEST(VoxelBaselineTest, OutputIsClosedManifoldAndEnclosesTheHair) {
  const Strands& s = dense_hairstyle();
  VoxelOptions o;
  o.grid.voxel_size = 0.25;  // cm: 2.5 mm voxels on a ~20 cm hairstyle
  const TriMesh m = voxel_baseline(s, o);
  EXPECT_EQ(m.unit, s.unit);
  EXPECT_TRUE(testing::closed_oriented_2_manifold(m));
  // The blur smooths away isolated strands but keeps the bulk.
  EXPECT_GT(inside_fraction(m, s), 0.8);
}

TEST(VoxelBaselineTest, VoxelSizeSetsTheResolution) {
  const Strands& s = dense_hairstyle();
  VoxelOptions coarse;
  coarse.grid.voxel_size = 0.4;
  VoxelOptions fine = coarse;
  fine.grid.voxel_size = 0.2;
  const TriMesh a = voxel_baseline(s, coarse);
  const TriMesh b = voxel_baseline(s, fine);
  // Face count grows like 1 / voxel^2 (a factor ~4 here).
  EXPECT_GT(double(b.num_faces()), 2.5 * double(a.num_faces()));
  // Every edge of the iso-surface is within a voxel diagonal.
  for (const Face& f : b.faces)
    for (int k = 0; k < 3; ++k)
      ASSERT_LE((b.positions[f[k]] - b.positions[f[(k + 1) % 3]]).norm(), 0.2f * 1.75f);
}

TEST(VoxelBaselineTest, HigherLevelGivesALargerVolume) {
  const Strands& s = dense_hairstyle();
  VoxelOptions o;
  o.grid.voxel_size = 0.4;
  const double tight = voxel_baseline(s, o).signed_volume();
  o.level_voxels = 1.0;
  const double loose = voxel_baseline(s, o).signed_volume();
  EXPECT_GT(loose, tight);
  EXPECT_GT(tight, 0.0);
}

TEST(VoxelBaselineTest, BlurredDistanceKeepsAThickTubeAndErodesAThinOne) {
  // A lone straight strand (mm, 1 mm voxels). Unblurred (sigma -> small),
  // the surface is the tube of strand_radius_voxels; the blur raises the
  // distance field over it (the mean of |x| - r over a Gaussian), so a
  // thin tube vanishes and a thick one shrinks.
  Strands s;
  s.unit = LengthUnit::kMillimeter;
  std::vector<Vec3f> pts;
  for (int k = 0; k <= 40; ++k) pts.emplace_back(0.f, float(k), 0.f);
  s.add_strand(pts);
  VoxelOptions o;
  o.grid.voxel_size = 1.0;
  o.strand_radius_voxels = 4.0;
  o.blur_sigma_voxels = 0.3;
  auto mean_radius = [](const TriMesh& m) {
    double sum = 0;
    std::size_t n = 0;
    for (const Vec3f& p : m.positions)
      if (p.y() > 12.f && p.y() < 28.f) sum += std::hypot(p.x(), p.z()), ++n;
    return n ? sum / double(n) : 0.0;
  };
  EXPECT_NEAR(mean_radius(voxel_baseline(s, o)), 4.0, 0.2);
  o.blur_sigma_voxels = 2.0;
  const double blurred = mean_radius(voxel_baseline(s, o));
  EXPECT_LT(blurred, 3.8);
  EXPECT_GT(blurred, 1.0);
  o.strand_radius_voxels = 1.5;
  o.blur_sigma_voxels = 4.0;
  EXPECT_THROW(voxel_baseline(s, o), InvalidData);  // nothing left: a clear error
}

TEST(VoxelBaselineTest, BadOptionsAreInvalidArgument) {
  const Strands s = testing::make_helix_strands(20, 16);
  auto run = [&](VoxelOptions o) { voxel_baseline(s, o); };
  VoxelOptions o;
  o.grid.voxel_size = -1;
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.grid.voxel_size = std::nan("");
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.blur_sigma_voxels = 0;
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.strand_radius_voxels = 1.0;  // OpenVDB drops spheres below 1.5 voxels
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.level_voxels = std::nan("");
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.grid.diagonal_divisions = 1e6;
  EXPECT_THROW(run(o), InvalidArgument);
}

TEST(VoxelBaselineTest, AbsurdGridsAndBadStrandsAreInvalidData) {
  const Strands s = testing::make_helix_strands(20, 16);
  VoxelOptions o;
  o.grid.voxel_size = 1e-6;  // (2 / 1e-6)^3 voxels: refused before allocating
  EXPECT_THROW(voxel_baseline(s, o), InvalidData);
  EXPECT_THROW(voxel_baseline(Strands{}), InvalidData);
  Strands nan = s;
  nan.points[3].x() = std::numeric_limits<float>::infinity();
  EXPECT_THROW(voxel_baseline(nan), InvalidData);

}

}  // namespace
}  // namespace hairfab
