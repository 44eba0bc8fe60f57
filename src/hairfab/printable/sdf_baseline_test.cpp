#include "hairfab/printable/sdf_baseline.h"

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

const Strands& small_hairstyle() {
  static const Strands s = testing::generated_hairstyle(HairStyle::kShort, 300);
  return s;
}

// Straight strands along y, `gap` mm apart along x (mm, 1 mm voxels).
Strands parallel_strands(int count, float gap) {
  Strands s;
  s.unit = LengthUnit::kMillimeter;
  for (int i = 0; i < count; ++i) {
    std::vector<Vec3f> pts;
    for (int k = 0; k <= 40; ++k) pts.emplace_back(gap * float(i), float(k), 0.f);
    s.add_strand(pts);
  }
  return s;
}

TEST(SdfBaselineTest, OutputIsClosedManifoldAndEnclosesEveryStrand) {
  const Strands& s = small_hairstyle();
  SdfOptions o;
  o.grid.voxel_size = 0.15;  // cm
  const TriMesh m = sdf_baseline(s, o);
  EXPECT_EQ(m.unit, s.unit);
  EXPECT_TRUE(testing::closed_oriented_2_manifold(m));
  // The weighted mean of a strand point's neighbours lies on the strand
  // (or, at a tip, within 0.28 R of it), closer than r: every strand point
  // is inside.
  const MeshDistance dist(m, {.require_closed = true});
  std::size_t outside = 0;
  for (const Vec3f& p : s.points) outside += dist.signed_distance(p) >= 0.f ? 1 : 0;
  EXPECT_EQ(outside, 0u);
}

TEST(SdfBaselineTest, LoneStrandIsATubeOfTheParticleRadius) {
  // phi = |x - x_bar| - r with x_bar on the axis (symmetric neighbours):
  // away from the ends, the surface is at r from the strand.
  SdfOptions o;
  o.grid.voxel_size = 1.0;
  o.kernel_radius_spacings = 4.0;
  o.particle_radius_voxels = 2.0;
  const TriMesh m = sdf_baseline(parallel_strands(1, 0.f), o);
  double sum = 0;
  std::size_t n = 0;
  for (const Vec3f& p : m.positions)
    if (p.y() > 10.f && p.y() < 30.f) sum += std::hypot(p.x(), p.z()), ++n;
  ASSERT_GT(n, 20u);
  EXPECT_NEAR(sum / double(n), 2.0, 0.15);
}

TEST(SdfBaselineTest, StrandsCloserThanTheKernelFuse) {
  // R = 2 voxels, r = 1: strands 2.5 voxels apart share kernel support, so
  // x_bar lies between them and the gap fills (on the voxels between them
  // phi < 0); 6 apart (> 2 R) they stay two tubes.
  SdfOptions o;
  o.grid.voxel_size = 1.0;
  const TriMesh near = sdf_baseline(parallel_strands(2, 2.5f), o);
  const TriMesh far = sdf_baseline(parallel_strands(2, 6.f), o);
  EXPECT_EQ(check_printability(near).shells, 1u);
  EXPECT_EQ(check_printability(far).shells, 2u);
}

TEST(SdfBaselineTest, VoxelSizeSetsTheResolution) {
  const Strands& s = small_hairstyle();
  SdfOptions coarse;
  coarse.grid.voxel_size = 0.3;
  SdfOptions fine = coarse;
  fine.grid.voxel_size = 0.15;
  // The spheres scale with the voxel, so the finer grid also gives a thinner
  // shape: more faces and less volume.
  const TriMesh a = sdf_baseline(s, coarse);
  const TriMesh b = sdf_baseline(s, fine);
  EXPECT_GT(b.num_faces(), a.num_faces());
  EXPECT_LT(b.signed_volume(), a.signed_volume());
}

TEST(SdfBaselineTest, BadOptionsAreInvalidArgument) {
  const Strands s = testing::make_helix_strands(10, 16);
  auto run = [&](SdfOptions o) { sdf_baseline(s, o); };
  SdfOptions o;
  o.grid.voxel_size = -0.1;
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.particle_radius_voxels = 2.0;  // = R: phi < 0 up to the kernel's edge
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.sample_spacing_voxels = 0.0;
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.kernel_radius_spacings = std::nan("");
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.grid.diagonal_divisions = 5;
  EXPECT_THROW(run(o), InvalidArgument);
}

TEST(SdfBaselineTest, AbsurdGridsAndBadStrandsAreInvalidData) {
  const Strands s = testing::make_helix_strands(10, 16);
  SdfOptions o;
  o.grid.voxel_size = 1e-6;
  EXPECT_THROW(sdf_baseline(s, o), InvalidData);
  EXPECT_THROW(sdf_baseline(Strands{}), InvalidData);
  Strands nan = s;
  nan.points[0].z() = std::nanf("");
  EXPECT_THROW(sdf_baseline(nan), InvalidData);
}

}  // namespace
}  // namespace hairfab
