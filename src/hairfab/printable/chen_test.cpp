#include "hairfab/printable/chen.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

Strands hairstyle(std::size_t count = 1000) {
  HairstyleOptions o;
  o.style = HairStyle::kStraight;
  o.count = count;
  o.points_per_strand = 32;
  o.num_clumps = 100;
  return generate_hairstyle(o, head());
}

ChenOptions fast_options() {
  ChenOptions o;
  o.filter_clusters = 100;  // ~10 strands per cluster, as C = 400 for 10k strands
  o.contour.target_points = 20000;
  o.poisson.depth = 7;
  return o;
}

// Fraction of the strand points that are inside the mesh or within tol of it.
double fraction_covered(const Strands& s, const TriMesh& mesh, float tol) {
  const MeshDistance d(mesh);
  std::size_t covered = 0;
  for (const Vec3f& p : s.points)
    if (d.signed_distance(p) <= tol) ++covered;
  return double(covered) / double(s.num_points());
}

TEST(ChenTest, GeneratedHairstyleGivesClosedSurfaceAroundTheStrands) {
  const Strands s = hairstyle();
  const TriMesh head_mesh = head().mesh(24);
  ChenStats stats;
  Report run;
  const TriMesh m = reconstruct_chen(s, &head_mesh, fast_options(), &stats, &run);
  EXPECT_EQ(m.unit, s.unit);
  const MeshTopology topo(m);
  EXPECT_EQ(topo.num_boundary_edges(), 0u);
  EXPECT_GT(m.signed_volume(), 0.0);
  // Most strand points inside or near the surface (1 cm on a ~40 cm model).
  EXPECT_GT(fraction_covered(s, m, 1.f), 0.9);

  EXPECT_EQ(stats.input_strands, s.num_strands());
  EXPECT_LE(stats.filtered_strands, s.num_strands());
  EXPECT_GT(stats.filtered_strands, s.num_strands() / 2);
  EXPECT_GT(stats.contour_points, 100u);
  EXPECT_EQ(stats.calibration.up, "+y");
  EXPECT_EQ(stats.calibration.front, "+z");
  std::vector<std::string> names;
  for (const StageTime& stage : run.stages) {
    names.push_back(stage.name);
    EXPECT_GE(stage.seconds, 0.0);
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"filter", "calibrate", "contour", "scalp_offset", "poisson"}));
}

TEST(ChenTest, OutputIsInTheInputFrame) {
  // The same hairstyle stored z-up, face along -y: the surface comes back
  // in that frame, equal to the canonical one rotated.
  const Strands s = hairstyle(600);
  Eigen::Matrix3f to_file;
  to_file << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // y -> z, z -> -y
  const Strands file = rotate_strands(s, to_file);
  ChenOptions o = fast_options();
  o.poisson.depth = 6;
  ChenStats stats;
  const TriMesh m = reconstruct_chen(file, nullptr, o, &stats);
  EXPECT_EQ(stats.calibration.up, "+z");
  EXPECT_EQ(stats.calibration.front, "-y");
  const auto [lo, hi] = m.bounds();
  Vec3f slo = Vec3f::Constant(std::numeric_limits<float>::max()), shi = -slo;
  for (const Vec3f& p : file.points) {
    slo = slo.cwiseMin(p);
    shi = shi.cwiseMax(p);
  }
  // Bounding boxes agree to a few cm (the surface hugs the strands).
  EXPECT_LT((lo - slo).cwiseAbs().maxCoeff(), 3.f);
  EXPECT_LT((hi - shi).cwiseAbs().maxCoeff(), 3.f);
  EXPECT_GT(fraction_covered(file, m, 1.f), 0.85);
}

TEST(ChenTest, RejectsUnusableStrands) {
  const ChenOptions o = fast_options();
  auto expect_invalid = [&](const Strands& s, const std::string& needle) {
    try {
      reconstruct_chen(s, nullptr, o);
      ADD_FAILURE() << "no error, expected: " << needle;
    } catch (const InvalidData& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_invalid(Strands{}, "no strands");
  Strands nan = hairstyle(50);
  nan.points[20].y() = std::numeric_limits<float>::quiet_NaN();
  expect_invalid(nan, "not finite");
  Strands one;
  const std::vector<Vec3f> line = {Vec3f(0, 0, 0), Vec3f(0, -1, 0), Vec3f(0.1f, -2, 0)};
  one.add_strand(line);
  expect_invalid(one, "at least 4 strands");
  Strands zero;
  for (int i = 0; i < 10; ++i) {
    const std::vector<Vec3f> same(5, Vec3f(float(i), 0, 0));
    zero.add_strand(same);
  }
  expect_invalid(zero, "at least 4 strands");

  ChenOptions bad = o;
  bad.filter_sigma = -1;
  EXPECT_THROW(reconstruct_chen(hairstyle(50), nullptr, bad), InvalidArgument);
  bad = o;
  bad.poisson.depth = 20;
  EXPECT_THROW(reconstruct_chen(hairstyle(50), nullptr, bad), InvalidArgument);
}

// A real hairstyle (skipped without the data), at a reduced point budget
// and depth: closed, around the strands.
TEST(ChenTest, RealHairstyle) {
  HAIRFAB_REQUIRE_SHARED_DATA("sintel.tfx");
  const Strands s = io::read_strands(testing::shared_data("sintel.tfx"));
  ChenOptions o;
  o.filter_clusters = 0;  // filtering has its own tests; keep this one fast
  o.contour.target_points = 15000;
  o.poisson.depth = 7;
  ChenStats stats;
  const TriMesh m = reconstruct_chen(s, nullptr, o, &stats);
  EXPECT_EQ(stats.calibration.up, "+y");
  EXPECT_EQ(stats.calibration.front, "+z");
  EXPECT_EQ(MeshTopology(m).num_boundary_edges(), 0u);
  EXPECT_GT(m.signed_volume(), 0.0);
  const auto [lo, hi] = m.bounds();
  EXPECT_GT(fraction_covered(s, m, 0.03f * (hi - lo).norm()), 0.85);
}

}  // namespace
}  // namespace hairfab
