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

TEST(SdfBaselineTest, OutputIsClosedManifoldAndEnclosesEveryStrand) {
  const Strands& s = small_hairstyle();
  SdfOptions o;
  o.voxel_size = 0.15;  // cm
  const TriMesh m = sdf_baseline(s, o);
  EXPECT_EQ(m.unit, s.unit);
  EXPECT_TRUE(testing::closed_oriented_2_manifold(m));
  // Spheres of radius 2 voxels on every strand, closed (dilate + erode by
  // the same amount): every strand point stays inside, about the radius
  // deep (up to the voxel discretisation).
  const MeshDistance dist(m, {.require_closed = true});
  float shallowest = -std::numeric_limits<float>::max();
  for (const Vec3f& p : s.points) shallowest = std::max(shallowest, dist.signed_distance(p));
  EXPECT_LT(shallowest, -0.5f * float(o.sample_radius_voxels * o.voxel_size));
}

TEST(SdfBaselineTest, ClosingFusesNeighbouringStrands) {
  // Two parallel strands 5 voxels apart: spheres of radius 2 leave a gap of
  // 1 voxel, which a closing by 2 voxels bridges.
  Strands s;
  s.unit = LengthUnit::kMillimeter;
  std::vector<Vec3f> a, b;
  for (int k = 0; k <= 20; ++k) {
    a.emplace_back(0.f, float(k), 0.f);
    b.emplace_back(5.f, float(k), 0.f);
  }
  s.add_strand(a);
  s.add_strand(b);
  SdfOptions o;
  o.voxel_size = 1.0;
  o.closing_voxels = 0.0;
  const TriMesh open = sdf_baseline(s, o);
  o.closing_voxels = 2.0;
  const TriMesh closed = sdf_baseline(s, o);
  EXPECT_EQ(check_printability(open).shells, 2u);
  EXPECT_EQ(check_printability(closed).shells, 1u);
  EXPECT_GT(closed.signed_volume(), open.signed_volume());
}

TEST(SdfBaselineTest, VoxelSizeSetsTheResolution) {
  const Strands& s = small_hairstyle();
  SdfOptions coarse;
  coarse.voxel_size = 0.3;
  SdfOptions fine = coarse;
  fine.voxel_size = 0.15;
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
  o.voxel_size = -0.1;
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.sample_radius_voxels = 1.0;  // OpenVDB drops spheres below 1.5 voxels
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.sample_spacing_voxels = 0.0;
  EXPECT_THROW(run(o), InvalidArgument);
  o = {};
  o.closing_voxels = std::nan("");
  EXPECT_THROW(run(o), InvalidArgument);
}

TEST(SdfBaselineTest, AbsurdGridsAndBadStrandsAreInvalidData) {
  const Strands s = testing::make_helix_strands(10, 16);
  SdfOptions o;
  o.voxel_size = 1e-6;
  EXPECT_THROW(sdf_baseline(s, o), InvalidData);
  EXPECT_THROW(sdf_baseline(Strands{}), InvalidData);
  Strands nan = s;
  nan.points[0].z() = std::nanf("");
  EXPECT_THROW(sdf_baseline(nan), InvalidData);
}

}  // namespace
}  // namespace hairfab
