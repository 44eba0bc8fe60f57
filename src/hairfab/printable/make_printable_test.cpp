#include "hairfab/printable/make_printable.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/testing/hairstyles.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/json.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

Strands small_hairstyle(HairStyle style, std::size_t count = 600) {
  return testing::generated_hairstyle(style, count, /*points=*/32, /*clumps=*/300);
}

PrintableOptions fast_options(PrintableMethod method) {
  PrintableOptions o;
  o.method = method;
  o.remeshing.target_faces = 20'000;
  // The paper-like resolution: at the strong one (diagonal / 200) this
  // sparse 600-strand hairstyle becomes thin tubes that remeshing to 20k
  // faces folds, and both remeshing attempts fail (~70 s, then the
  // unremeshed surface).
  o.sdf.grid.diagonal_divisions = 100;
  return o;
}

// The last event with this code of the run that produced the mesh (after
// a wrap.thin_retry, the events before it belong to the first run).
const ReportEvent* last_run_event(const PrintableReport& r, std::string_view code) {
  const ReportEvent* found = nullptr;
  for (const ReportEvent& e : r.run.events) {
    if (e.code == "wrap.thin_retry") found = nullptr;
    if (e.code == code) found = &e;
  }
  return found;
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
  const ReportEvent* applied = last_run_event(report, "remesh.applied");
  if (last_run_event(report, "remesh.kept_original")) {
    EXPECT_EQ(applied, nullptr);
  } else {
    ASSERT_NE(applied, nullptr);
    EXPECT_EQ(applied->number("faces"), double(mesh.num_faces()));
    EXPECT_GE(mesh.num_faces(), 15'000u);
    EXPECT_LE(mesh.num_faces(), 33'000u);
  }
  ASSERT_EQ(mesh.directions.size(), mesh.num_vertices());
  for (const Vec3f& d : mesh.directions) ASSERT_NEAR(d.norm(), 1.f, 1e-4f);
  // The surface stays close to the strands: the mean strand-surface distance
  // is a small fraction of the hairstyle's size (~25 cm). Chen et al.'s
  // eq. 2 moves every contour point within a metre of the scalp outward by
  // up to beta (1/10 of the scalp's length, ~2 cm here).
  ASSERT_TRUE(report.fidelity.has_value());
  EXPECT_LT(report.fidelity->mean_distance, GetParam() == PrintableMethod::kChen ? 3.0 : 2.0);  // cm
  EXPECT_GT(report.fidelity->covered_fraction, 0.9);
  EXPECT_GT(report.fidelity->direction_agreement, 0.5);
  EXPECT_FALSE(report.run.stages.empty());
  EXPECT_EQ(report.run.counter("output_faces"), std::int64_t(mesh.num_faces()));
  EXPECT_GT(report.total_seconds, 0);
  EXPECT_GT(report.mm_per_unit, 0);
  // The report echoes the options as run, auto values resolved.
  ASSERT_TRUE(report.options.wrap.offset_mm.has_value());
  EXPECT_DOUBLE_EQ(*report.options.wrap.offset_mm, kWrapOffsetPerWall * report.options.min_wall_mm);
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
  EXPECT_EQ(enum_choices<PrintableMethod>(), "chen, wrap, voxel or sdf");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(PrintableOptionsTest, ErrorsNameTheDottedPath) {
  EXPECT_NO_THROW(PrintableOptions{}.validate());
  PrintableOptions o;
  o.chen.poisson.depth = 14;
  EXPECT_EQ(error_of([&] { o.validate(); }), "chen.poisson.depth must be in [5, 12], got 14");
  o = {};
  o.chen.calibration.up = "sideways";
  EXPECT_EQ(error_of([&] { o.validate(); }).rfind("chen.calibration.up: 'sideways'", 0), 0u);
  o = {};
  o.sdf.particle_radius_voxels = 2;  // each in range; together r = R
  EXPECT_EQ(error_of([&] { o.validate(); }), "sdf.particle_radius_voxels must be below the kernel radius (2 voxels), got 2");
  o = {};
  o.chen.poisson.trim_density_quantile = 1;
  EXPECT_EQ(error_of([&] { o.validate(); }), "chen.poisson.trim_density_quantile must be < 1, got 1");
  o = {};
  o.chen.filter_feature_points = 1;
  EXPECT_NE(error_of([&] { o.validate(); }).find("chen.filter_feature_points"), std::string::npos);
  o.chen.filter_clusters = 0;  // K only matters when filtering
  EXPECT_NO_THROW(o.validate());
  o = {};
  o.wrap.offset_mm = 0;
  EXPECT_EQ(error_of([&] { o.validate(); }), "wrap.offset_mm must be > 0, got 0");
  o = {};
  o.remeshing.target_faces = 5;
  EXPECT_EQ(error_of([&] { o.validate(); }), "remeshing.target_faces must be in [100, 10000000], got 5");
  o = {};
  o.max_thin_fraction = 2;
  EXPECT_EQ(error_of([&] { o.validate(); }), "max_thin_fraction must be in [0, 1], got 2");
  o = {};
  o.print_height_mm = std::nan("");
  EXPECT_EQ(error_of([&] { o.validate(); }), "print_height_mm must be a number, got nan");
}

TEST(PrintableOptionsTest, EveryFieldIsDeclaredWithHelpAndSetByPath) {
  const std::vector<FieldDescription> fields = describe_fields<PrintableOptions>();
  std::set<std::string> paths;
  for (const FieldDescription& f : fields) {
    EXPECT_TRUE(paths.insert(f.path).second) << "declared twice: " << f.path;
    EXPECT_FALSE(f.info.help.empty()) << f.path << " has no help";
  }
  for (const char* path : {"method", "chen.poisson.depth", "chen.calibration.up", "wrap.offset_mm", "remeshing.target_faces",
                           "repair.min_shell_area_fraction", "fidelity.max_strand_points", "measure"})
    EXPECT_TRUE(paths.count(path)) << path;
  // Every flag of today's CLI is a declared field's flag (and only one's).
  std::map<std::string, std::string> flags;
  for (const FieldDescription& f : fields) {
    if (!f.info.flag.empty()) {
      EXPECT_TRUE(flags.emplace(f.info.flag, f.path).second) << f.info.flag;
    }
  }
  for (const char* flag : {"method", "height", "min-wall", "max-thin", "no-thickness", "alpha", "offset", "faces",
                           "edge", "no-remesh", "up", "front", "beta", "poisson-depth", "poisson-threads",
                           "remesh-iterations", "merge-head"})
    EXPECT_TRUE(flags.count(flag)) << "--" << flag;
  PrintableOptions o;
  set_field(o, "chen.poisson.depth", "10");
  set_field(o, "method", "wrap");
  set_field(o, "wrap.offset_mm", "1.2");
  EXPECT_EQ(o.chen.poisson.depth, 10);
  EXPECT_EQ(o.method, PrintableMethod::kWrap);
  EXPECT_DOUBLE_EQ(*o.wrap.offset_mm, 1.2);
  set_field(o, "wrap.offset_mm", "auto");
  EXPECT_FALSE(o.wrap.offset_mm.has_value());
  EXPECT_EQ(error_of([&] { set_field(o, "method", "poisson"); }),
            "method expects chen, wrap, voxel or sdf, got 'poisson'");
  // JSON round trip of the whole tree (the report's echo, Python's keywords).
  o.chen.calibration.up = "+z";
  PrintableOptions back;
  options_from_json(back, to_json(o));
  EXPECT_EQ(to_json(back), to_json(o));
}

TEST(PrintableReportTest, JsonKeepsTheCliKeys) {
  PrintableReport r;
  r.method = PrintableMethod::kWrap;
  r.fidelity = FidelityMetrics{};
  r.fidelity->mean_reverse = 1.5;
  r.check.closed = true;
  r.run.add_event("remesh.kept_original");
  const Json j = to_json(r);
  EXPECT_EQ(j["method"], "wrap");
  EXPECT_TRUE(j["chen"].is_null());
  EXPECT_EQ(j["check"]["printable"], false);
  EXPECT_EQ(j["check"]["closed"], true);
  EXPECT_TRUE(j["check"]["problems"].is_array());
  EXPECT_FALSE(j["check"].contains("self_intersecting_faces"));
  EXPECT_TRUE(j["check"]["thin_fraction"].is_null());  // thickness not checked
  EXPECT_EQ(j["fidelity"]["mean_reverse_distance"], 1.5);
  EXPECT_TRUE(j["fidelity"]["direction_agreement"].is_null());  // nothing measured (-1)
  EXPECT_EQ(j["events"][0]["code"], "remesh.kept_original");
  EXPECT_TRUE(j.contains("stages"));
  EXPECT_TRUE(j.contains("total_seconds"));
  EXPECT_EQ(j["options"]["chen"]["poisson"]["depth"], 8);
  EXPECT_TRUE(j["options"]["wrap"]["offset_mm"].is_null());  // auto until resolved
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

// One 10 cm strand at 200 mm: its tube is too thin, so the wrap runs again
// with a 1.5x offset, then 2.25x (the report keeps the earlier runs' stages
// as first_* and second_*), thick enough then.
TEST(MakePrintable, ThinWrapIsRetriedTwiceWithLargerOffsets) {
  Strands one;
  std::vector<Vec3f> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.5f * std::sin(0.4f * i), 10.f - 0.5f * i, 0.f);
  one.add_strand(pts);
  PrintableOptions o = fast_options(PrintableMethod::kWrap);
  o.remeshing.target_faces = 2'000;
  PrintableReport report;
  EXPECT_NO_THROW(expect_printable(make_printable(one, nullptr, o, &report)));
  ASSERT_EQ(report.run.count_events("wrap.thin_retry"), 2u);
  const double first_offset = kWrapOffsetPerWall * o.min_wall_mm;
  EXPECT_DOUBLE_EQ(report.run.find_event("wrap.thin_retry")->number("offset_mm"), 1.5 * first_offset);
  EXPECT_DOUBLE_EQ(*report.options.wrap.offset_mm, 2.25 * first_offset);
  EXPECT_GT(report.run.stage_seconds("first_wrap"), 0);
  EXPECT_GT(report.run.stage_seconds("second_wrap"), 0);
  EXPECT_GT(report.run.stage_seconds("wrap"), 0);
  EXPECT_TRUE(report.check.thick_enough);
  // Without the retry: one run, no first_ stages.
  o.wrap_thin_retry = false;
  EXPECT_THROW(make_printable(one, nullptr, o, &report), NotPrintableError);
  EXPECT_FALSE(report.run.has_event("wrap.thin_retry"));
  EXPECT_EQ(report.run.stage_seconds("first_wrap"), 0);
}

}  // namespace
}  // namespace hairfab
