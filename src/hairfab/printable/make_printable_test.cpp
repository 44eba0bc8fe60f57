#include "hairfab/printable/make_printable.h"

#include <gtest/gtest.h>

#include <cmath>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

Strands small_hairstyle(HairStyle style, std::size_t count = 600) {
  return testing::generated_hairstyle(style, count, /*points=*/32, /*clumps=*/300);
}

PrintableOptions fast_options(PrintableMethod method) {
  PrintableOptions o;
  o.method = method;
  o.remeshing.target_faces = 20'000;
  return o;
}

void expect_printable(const TriMesh& mesh) {
  const PrintabilityReport check = check_printability(mesh);
  EXPECT_TRUE(check.printable()) << (check.problems.empty() ? "" : check.problems[0]);
  const MeshTopology topo(mesh);
  EXPECT_TRUE(topo.boundary_loops().empty());
  EXPECT_GT(mesh.signed_volume(), 0);
}

class EveryMethod : public ::testing::TestWithParam<PrintableMethod> {};

TEST_P(EveryMethod, GivesAPrintableMeshWithADirectionField) {
  const Strands hair = small_hairstyle(HairStyle::kWavy);
  PrintableReport report;
  const TriMesh mesh = make_printable(hair, nullptr, fast_options(GetParam()), &report);
  expect_printable(mesh);
  EXPECT_TRUE(report.check.printable());
  EXPECT_TRUE(report.check.thickness_checked);
  EXPECT_EQ(mesh.unit, hair.unit);
  // Remeshed to about the target face count (or, when remeshing broke the
  // surface, 1/0.8^2 of it: the retry with shorter edges), unless the
  // pipeline said it kept the unremeshed surface.
  const bool kept = !report.notes.empty() && report.notes.back() == "kept the surface before remeshing";
  if (!kept) {
    EXPECT_GE(mesh.num_faces(), 15'000u);
    EXPECT_LE(mesh.num_faces(), 33'000u);
  }
  ASSERT_EQ(mesh.directions.size(), mesh.num_vertices());
  for (const Vec3f& d : mesh.directions) ASSERT_NEAR(d.norm(), 1.f, 1e-4f);
  // The surface stays close to the strands: the mean strand-surface distance
  // is a small fraction of the hairstyle's size (~25 cm).
  ASSERT_TRUE(report.fidelity.has_value());
  EXPECT_LT(report.fidelity->mean_distance, 2.0);  // cm
  EXPECT_GT(report.fidelity->direction_agreement, 0.5);
  EXPECT_FALSE(report.stages.empty());
  EXPECT_GT(report.total_seconds, 0);
  EXPECT_GT(report.mm_per_unit, 0);
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod,
                         ::testing::Values(PrintableMethod::kChen, PrintableMethod::kWrap,
                                           PrintableMethod::kVoxel, PrintableMethod::kSdf),
                         [](const auto& info) { return std::string(method_name(info.param)); });

TEST(MakePrintable, MergeHeadGivesOneSolidWithAHairMask) {
  const ParametricHead head_model;
  const TriMesh head = head_model.mesh(32);
  const Strands hair = small_hairstyle(HairStyle::kWavy);
  PrintableOptions o = fast_options(PrintableMethod::kChen);
  o.merge_head = true;
  PrintableReport report;
  const TriMesh mesh = make_printable(hair, &head, o, &report);
  expect_printable(mesh);
  EXPECT_EQ(report.check.shells, 1u);  // the hair sits on the scalp: one solid
  ASSERT_EQ(mesh.hair_mask.size(), mesh.num_vertices());
  std::size_t hair_vertices = 0;
  for (float m : mesh.hair_mask) hair_vertices += m > 0.5f;
  EXPECT_GT(hair_vertices, 0u);
  EXPECT_LT(hair_vertices, mesh.num_vertices());
}

TEST(MakePrintable, MethodNamesRoundTrip) {
  for (PrintableMethod m : {PrintableMethod::kChen, PrintableMethod::kWrap, PrintableMethod::kVoxel,
                            PrintableMethod::kSdf})
    EXPECT_EQ(parse_method(method_name(m)), m);
  EXPECT_FALSE(parse_method("poisson").has_value());
}

TEST(MakePrintable, BadInputGetsAClearError) {
  const PrintableOptions o = fast_options(PrintableMethod::kWrap);
  EXPECT_THROW(make_printable(Strands{}, nullptr, o), InvalidData);
  Strands nan = small_hairstyle(HairStyle::kShort, 50);
  nan.points[17].y() = std::nanf("");
  EXPECT_THROW(make_printable(nan, nullptr, o), InvalidData);
  Strands degenerate;
  const std::vector<Vec3f> same(5, Vec3f(1, 2, 3));
  degenerate.add_strand(same);
  degenerate.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0)});
  try {
    make_printable(degenerate, nullptr, o);
    ADD_FAILURE() << "degenerate strands were accepted";
  } catch (const InvalidData& e) {
    EXPECT_NE(std::string(e.what()).find("two distinct points"), std::string::npos) << e.what();
  }
  PrintableOptions merge = o;
  merge.merge_head = true;
  EXPECT_THROW(make_printable(small_hairstyle(HairStyle::kShort, 50), nullptr, merge),
               InvalidArgument);
  for (double bad : {-1.0, 0.0, std::nan(""), double(INFINITY)}) {
    PrintableOptions h = o;
    h.print_height_mm = bad;
    EXPECT_THROW(make_printable(small_hairstyle(HairStyle::kShort, 50), nullptr, h),
                 InvalidArgument);
  }
  PrintableOptions thin = o;
  thin.max_thin_fraction = 2;
  EXPECT_THROW(thin.validate(), InvalidArgument);
}

TEST(MakePrintable, SingleStrandIsPrintableOrRefusedClearly) {
  Strands one;
  std::vector<Vec3f> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.5f * std::sin(0.4f * i), 10.f - 0.5f * i, 0.f);
  one.add_strand(pts);
  one.unit = LengthUnit::kCentimeter;
  for (PrintableMethod m : {PrintableMethod::kChen, PrintableMethod::kWrap}) {
    try {
      expect_printable(make_printable(one, nullptr, fast_options(m)));
    } catch (const Error& e) {
      EXPECT_FALSE(std::string(e.what()).empty());  // refused with a message, no crash
    }
  }
  // Wrapping has no minimum strand count: one strand becomes one closed
  // tube (printable apart from its wall thickness at 200 mm).
  PrintableOptions no_thickness = fast_options(PrintableMethod::kWrap);
  no_thickness.check_thickness = false;
  EXPECT_NO_THROW(expect_printable(make_printable(one, nullptr, no_thickness)));
}

}  // namespace
}  // namespace hairfab
