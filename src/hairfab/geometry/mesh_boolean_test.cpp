#include "hairfab/geometry/mesh_boolean.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/mesh_repair.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using testing::make_box_mesh;

// Volume of the union of two axis-aligned boxes.
double box_union_volume(const Vec3f& lo1, const Vec3f& hi1, const Vec3f& lo2, const Vec3f& hi2) {
  auto vol = [](const Vec3f& lo, const Vec3f& hi) {
    const Vec3f d = (hi - lo).cwiseMax(Vec3f::Zero());
    return double(d.x()) * d.y() * d.z();
  };
  return vol(lo1, hi1) + vol(lo2, hi2) - vol(lo1.cwiseMax(lo2), hi1.cwiseMin(hi2));
}

void expect_error_mentions(const TriMesh& a, const TriMesh& b, const std::string& part) {
  try {
    mesh_union(a, b);
    ADD_FAILURE() << "no error, expected one mentioning: " << part;
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(MeshUnion, OverlappingBoxes) {
  const Vec3f lo1(0, 0, 0), hi1(2, 2, 2), lo2(1, 0.5f, 0.25f), hi2(3, 1.5f, 2.5f);
  const TriMesh out = mesh_union(make_box_mesh(lo1, hi1), make_box_mesh(lo2, hi2));
  const PrintabilityReport r = check_printability(out);
  EXPECT_TRUE(r.printable()) << (r.problems.empty() ? "" : r.problems.front());
  EXPECT_EQ(r.shells, 1u);
  const double expected = box_union_volume(lo1, hi1, lo2, hi2);
  EXPECT_NEAR(out.signed_volume(), expected, 1e-3 * expected);
}

TEST(MeshUnion, CoplanarFacesAreHandledExactly) {
  // Same y extent: the top and bottom faces of the boxes are coplanar.
  const Vec3f lo1(0, 0, 0), hi1(2, 2, 2), lo2(1, 0, 0.5f), hi2(3, 2, 1.5f);
  const TriMesh out = mesh_union(make_box_mesh(lo1, hi1), make_box_mesh(lo2, hi2));
  const PrintabilityReport r = check_printability(out);
  EXPECT_TRUE(r.printable()) << (r.problems.empty() ? "" : r.problems.front());
  EXPECT_EQ(r.shells, 1u);
  const double expected = box_union_volume(lo1, hi1, lo2, hi2);
  EXPECT_NEAR(out.signed_volume(), expected, 1e-3 * expected);
}

TEST(MeshUnion, ContainedBoxVanishes) {
  const TriMesh out = mesh_union(make_box_mesh(Vec3f(0, 0, 0), Vec3f(4, 4, 4)),
                                 make_box_mesh(Vec3f(1, 1, 1), Vec3f(2, 2, 2)));
  EXPECT_EQ(check_printability(out).shells, 1u);
  EXPECT_NEAR(out.signed_volume(), 64.0, 1e-3 * 64.0);
}

TEST(MeshUnion, DisjointBoxesGiveTwoShells) {
  const TriMesh out = mesh_union(make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)),
                                 make_box_mesh(Vec3f(3, 0, 0), Vec3f(4, 2, 1)));
  const PrintabilityReport r = check_printability(out);
  EXPECT_TRUE(r.printable());
  EXPECT_EQ(r.shells, 2u);
  EXPECT_NEAR(out.signed_volume(), 3.0, 1e-5);
}

TEST(MeshUnion, ConvertsUnitsOfTheSecondMesh) {
  TriMesh a = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));  // cm
  a.unit = LengthUnit::kCentimeter;
  TriMesh b = make_box_mesh(Vec3f(5, 0, 0), Vec3f(15, 10, 10));  // mm: [0.5, 1.5] x [0, 1]^2 cm
  b.unit = LengthUnit::kMillimeter;
  const TriMesh out = mesh_union(a, b);
  EXPECT_EQ(out.unit, LengthUnit::kCentimeter);
  EXPECT_NEAR(out.signed_volume(), 1.5, 1e-4);
}

TEST(MeshUnion, RejectsInputsThatAreNotClosedSolids) {
  const TriMesh box = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  TriMesh open = box;
  open.faces.pop_back();
  expect_error_mentions(open, box, "first mesh is not a closed solid");
  expect_error_mentions(box, open, "second mesh is not a closed solid");
  expect_error_mentions(box, open, "open");

  TriMesh inverted = box;
  for (Face& f : inverted.faces) std::swap(f[1], f[2]);
  expect_error_mentions(inverted, box, "inward");

  TriMesh crossing = box;
  crossing.append(make_box_mesh(Vec3f(0.5f, 0.5f, 0.5f), Vec3f(1.5f, 1.5f, 1.5f)));
  expect_error_mentions(box, crossing, "intersects itself");

  TriMesh flipped = box;
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);
  expect_error_mentions(flipped, box, "oriented");

  expect_error_mentions(TriMesh{}, box, "no faces");
  TriMesh nan = box;
  nan.positions[0].y() = std::nanf("");
  expect_error_mentions(box, nan, "second mesh");
}

TEST(MeshUnion, TouchingAlongAnEdgeIsReported) {
  // Boxes sharing only an edge: the union is not 2-manifold.
  EXPECT_THROW(mesh_union(make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1)),
                          make_box_mesh(Vec3f(1, 1, 0), Vec3f(2, 2, 1))),
               InvalidData);
}

// Random soups against a box: InvalidData (they are not solids) or, when
// repair_mesh made one a solid, a closed union; never a crash.
TEST(MeshUnion, RandomInputsNeverCrash) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> real(-1.f, 2.f);
  const TriMesh box = make_box_mesh(Vec3f(0, 0, 0), Vec3f(1, 1, 1));
  for (int trial = 0; trial < 100; ++trial) {
    TriMesh m;
    const int nv = 4 + int(rng() % 16), nf = 1 + int(rng() % 30);
    for (int i = 0; i < nv; ++i) m.positions.emplace_back(real(rng), real(rng), real(rng));
    for (int f = 0; f < nf; ++f)
      m.faces.push_back(
          {std::uint32_t(rng() % nv), std::uint32_t(rng() % nv), std::uint32_t(rng() % nv)});
    if (trial % 2) m = repair_mesh(m);
    if (trial % 5 == 0) m.append(make_box_mesh(Vec3f(0.5f, 0.5f, 0.5f), Vec3f(1.7f, 1.2f, 1.4f)));
    try {
      const TriMesh out = mesh_union(box, m);
      EXPECT_TRUE(MeshTopology(out).is_closed_2_manifold()) << "trial " << trial;
      EXPECT_GE(out.signed_volume(), 1.0 - 1e-4) << "trial " << trial;
    } catch (const InvalidData&) {
    }
  }
}

}  // namespace
}  // namespace hairfab
