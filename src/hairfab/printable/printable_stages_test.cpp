// Each stage of make_printable alone (printable_stages.h), on small meshes
// and hairstyles built here.
#include "hairfab/printable/printable_stages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hairfab/testing/hairstyles.h"
#include "hairfab/testing/mesh_checks.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

namespace stage = printable_stages;

PrintableOptions resolved(PrintableOptions o = {}) { return stage::resolve_options(o); }

// Two meshes as one (indices of b shifted).
TriMesh concatenate(const TriMesh& a, const TriMesh& b) {
  TriMesh out = a;
  const auto n = static_cast<std::uint32_t>(a.num_vertices());
  out.positions.insert(out.positions.end(), b.positions.begin(), b.positions.end());
  for (Face f : b.faces) out.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  return out;
}

TriMesh translated(TriMesh m, const Vec3f& t) {
  for (Vec3f& p : m.positions) p += t;
  return m;
}

std::vector<std::string> stage_names(const PrintableReport& r) {
  std::vector<std::string> names;
  for (const StageTime& s : r.run.stages) names.push_back(s.name);
  return names;
}

TEST(PrintableStages, ResolveOptionsFillsTheWrapOffsetFromTheWall) {
  EXPECT_DOUBLE_EQ(*resolved().wrap.offset_mm, 0.56);  // 0.7 x the 0.8 mm default wall
  PrintableOptions o;
  o.min_wall_mm = 1.2;
  EXPECT_DOUBLE_EQ(*resolved(o).wrap.offset_mm, kWrapOffsetPerWall * 1.2);
  o.wrap.offset_mm = 0.3;  // given: kept
  EXPECT_DOUBLE_EQ(*resolved(o).wrap.offset_mm, 0.3);
  o.min_wall_mm = -1;
  EXPECT_THROW(resolved(o), InvalidArgument);
}

TEST(PrintableStages, PrepareInputDropsUnusableStrandsAndSetsTheScale) {
  Strands s;
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(0, -4, 0)});
  s.add_strand(std::vector<Vec3f>(3, Vec3f(1, 1, 1)));  // no extent
  s.add_strand(std::vector<Vec3f>{Vec3f(2, 1, 0)});     // a single point
  s.add_strand(std::vector<Vec3f>{Vec3f(1, 1, 0), Vec3f(1, 0, 0)});
  PrintableReport r;
  const Strands used = stage::prepare_input(s, nullptr, resolved(), r);
  EXPECT_EQ(used.num_strands(), 2u);
  EXPECT_EQ(r.input_strands, 4u);
  EXPECT_EQ(r.used_strands, 2u);
  ASSERT_TRUE(r.run.has_event("input.dropped_strands"));
  EXPECT_EQ(r.run.find_event("input.dropped_strands")->number("count"), 2);
  EXPECT_DOUBLE_EQ(r.mm_per_unit, 200.0 / 5.0);  // used strands span y in [-4, 1]
  // With the head merged, the figure's height includes the head.
  PrintableOptions merge;
  merge.merge_head = true;
  const TriMesh head = testing::make_box_mesh(Vec3f(-1, -9, -1), Vec3f(1, 1, 1));
  stage::prepare_input(s, &head, resolved(merge), r);
  EXPECT_DOUBLE_EQ(r.mm_per_unit, 200.0 / 10.0);
  EXPECT_THROW(stage::prepare_input(s, nullptr, resolved(merge), r), InvalidArgument);
  Strands flat;
  flat.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(1, 0, 0)});
  EXPECT_THROW(stage::prepare_input(flat, nullptr, resolved(), r), InvalidData);  // no height
}

TEST(PrintableStages, ReconstructTimesTheMethodAndCountsFaces) {
  const Strands hair = testing::generated_hairstyle(HairStyle::kWavy, 200, 16, 100);
  PrintableOptions o;
  o.method = PrintableMethod::kVoxel;
  PrintableReport r;
  const Strands used = stage::prepare_input(hair, nullptr, resolved(o), r);
  const TriMesh mesh = stage::reconstruct(used, nullptr, resolved(o), r);
  EXPECT_GT(mesh.num_faces(), 0u);
  EXPECT_EQ(r.reconstructed_faces, mesh.num_faces());
  EXPECT_EQ(stage_names(r), std::vector<std::string>{"voxel"});
  EXPECT_FALSE(r.chen.has_value());
}

TEST(PrintableStages, RewrapLeavesAGoodSurfaceAndWrapsADefectiveOne) {
  const TriMesh sphere = testing::make_icosphere(1.f, 3);
  PrintableOptions o;
  o.remeshing.target_faces = 2'000;
  PrintableReport r;
  const TriMesh kept = stage::rewrap(sphere, sphere, resolved(o), r);
  EXPECT_EQ(kept.faces, sphere.faces);
  EXPECT_TRUE(r.run.events.empty());
  EXPECT_TRUE(r.run.stages.empty());
  EXPECT_FALSE(stage::has_topology_defects(check_printability(sphere)));

  TriMesh open = sphere;
  open.faces.pop_back();  // a hole: what repair leaves when it cannot close a part
  const PrintabilityReport c = check_printability(open);
  EXPECT_TRUE(stage::has_topology_defects(c));
  EXPECT_EQ(stage::first_defect(c), "open");
  const TriMesh wrapped = stage::rewrap(sphere, open, resolved(o), r);
  EXPECT_TRUE(testing::closed_oriented_2_manifold(wrapped));
  EXPECT_TRUE(r.run.has_event("repair.defects_left"));
  const ReportEvent* e = r.run.find_event("rewrap.applied");
  ASSERT_NE(e, nullptr);
  const double edge = edge_length_for_faces(sphere.area(), 2'000);
  EXPECT_DOUBLE_EQ(e->number("alpha"), 2 * edge);
  EXPECT_DOUBLE_EQ(e->number("offset"), edge / 4);
  EXPECT_EQ(std::get<std::string>(*e->field("reason")), "open");
  EXPECT_EQ(stage_names(r), std::vector<std::string>{"rewrap"});
}

TEST(PrintableStages, MergeHeadGivesOneShell) {
  const TriMesh a = testing::make_icosphere(1.f, 2);
  const TriMesh b = translated(testing::make_icosphere(1.f, 2), Vec3f(1.2f, 0.1f, 0.05f));
  PrintableReport r;
  const TriMesh u = stage::merge_head(a, b, r);
  const PrintabilityReport c = check_printability(u);
  EXPECT_TRUE(c.printable()) << stage::join_problems(c);
  EXPECT_EQ(c.shells, 1u);
  EXPECT_EQ(stage_names(r), std::vector<std::string>{"merge_head"});
}

TEST(PrintableStages, KeepLargestShellDropsFloatingPiecesAndCountsThem) {
  // A big sphere and two small ones apart from it (flyaway pieces).
  TriMesh m = testing::make_icosphere(1.f, 3);
  const TriMesh big = m;
  m.append(translated(testing::make_icosphere(0.2f, 2), Vec3f(3, 0, 0)));
  m.append(translated(testing::make_icosphere(0.3f, 2), Vec3f(0, 3, 0)));
  PrintableReport r;
  const TriMesh kept = stage::keep_largest_shell(m, r);
  EXPECT_EQ(kept.positions, big.positions);  // the same faces on the same vertices
  EXPECT_EQ(kept.faces, big.faces);
  EXPECT_EQ(r.run.counter("dropped_shells"), 2);
  const ReportEvent* e = r.run.find_event("shells.dropped");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->number("count"), 2.0);
  EXPECT_EQ(e->number("faces"), double(m.num_faces() - big.num_faces()));
  EXPECT_NEAR(e->number("area_fraction"), (0.04 + 0.09) / (1 + 0.04 + 0.09), 0.01);
  // One shell: unchanged, no event.
  PrintableReport one;
  EXPECT_EQ(stage::keep_largest_shell(big, one).faces, big.faces);
  EXPECT_FALSE(one.run.has_event("shells.dropped"));
  EXPECT_EQ(one.run.counter("dropped_shells"), 0);
  // The final check fails several shells unless single_shell is off.
  PrintableOptions o;
  o.check_thickness = false;
  EXPECT_FALSE(stage::final_check(m, o, 1.0).printable());
  o.single_shell = false;
  EXPECT_TRUE(stage::final_check(m, o, 1.0).printable());
}

TEST(PrintableStages, JoinRetryDoublesTheWrapAlphaAFewTimes) {
  TriMesh m = testing::make_icosphere(1.f, 3);
  EXPECT_DOUBLE_EQ(stage::area_outside_largest_shell(m), 0.0);
  m.append(translated(testing::make_icosphere(0.5f, 3), Vec3f(3, 0, 0)));
  EXPECT_NEAR(stage::area_outside_largest_shell(m), 0.25 / 1.25, 1e-3);
  PrintableOptions o;  // wrap
  PrintableReport r;
  for (int k = 0; k < stage::kMaxJoinRetries; ++k) ASSERT_TRUE(stage::join_retry(o, 0.2, k, r));
  EXPECT_DOUBLE_EQ(o.wrap.alpha_mm, 3.0 * 8);
  EXPECT_DOUBLE_EQ(r.options.wrap.alpha_mm, 24.0);
  EXPECT_EQ(r.run.count_events("wrap.join_retry"), 3u);
  EXPECT_DOUBLE_EQ(r.run.find_event("wrap.join_retry")->number("alpha_mm"), 6.0);
  EXPECT_FALSE(stage::join_retry(o, 0.2, stage::kMaxJoinRetries, r));
  o.method = PrintableMethod::kChen;  // only the wrap joins
  EXPECT_FALSE(stage::join_retry(o, 0.2, 0, r));
}

TEST(PrintableStages, FinalCheckMeasuresThicknessAtPrintSize) {
  const TriMesh sphere = testing::make_icosphere(1.f, 2);  // 2 units high
  PrintableOptions o;
  const PrintabilityReport at_100mm = stage::final_check(sphere, o, 50.0);
  EXPECT_TRUE(at_100mm.thickness_checked);
  EXPECT_DOUBLE_EQ(at_100mm.mm_per_unit, 50.0);
  EXPECT_TRUE(at_100mm.printable());
  // 0.2 mm high: every wall is thinner than 0.8 mm.
  EXPECT_FALSE(stage::final_check(sphere, o, 0.1).thick_enough);
  EXPECT_EQ(stage::first_defect(stage::final_check(sphere, o, 0.1)), "thin_walls");
  o.check_thickness = false;
  EXPECT_FALSE(stage::final_check(sphere, o, 0.1).thickness_checked);
  EXPECT_TRUE(stage::final_check(sphere, o, 0.1).printable());
}

TEST(PrintableStages, RepairRemeshedFixesCrossingShellsAndLeavesGoodOnesAlone) {
  const PrintableOptions o = resolved();
  PrintableReport r;
  const TriMesh sphere = testing::make_icosphere(1.f, 3);
  stage::CheckedMesh good{sphere, stage::final_check(sphere, o, 50.0)};
  const stage::CheckedMesh same = stage::repair_remeshed(good, 1, o, 50.0, r);
  EXPECT_EQ(same.mesh.faces, sphere.faces);
  EXPECT_TRUE(r.run.events.empty());

  // Two closed spheres crossing each other: closed, manifold and oriented,
  // but self-intersecting, as remeshing leaves two folded thin parts.
  const TriMesh crossing = concatenate(sphere, translated(sphere, Vec3f(1.f, 0.2f, 0.1f)));
  stage::CheckedMesh folded{crossing, stage::final_check(crossing, o, 50.0)};
  ASSERT_FALSE(folded.check.no_self_intersections);
  ASSERT_TRUE(folded.check.closed);
  const stage::CheckedMesh fixed = stage::repair_remeshed(folded, 2, o, 50.0, r);
  // The local fix is kept only when it passes; otherwise the full repair ran.
  const ReportEvent* local = r.run.find_event("remesh.folds_removed");
  const ReportEvent* full = r.run.find_event("remesh.repaired");
  ASSERT_NE((local != nullptr) + (full != nullptr), 0);
  EXPECT_NE(local != nullptr, full != nullptr);
  if (local) {
    EXPECT_TRUE(fixed.check.printable());
    EXPECT_EQ(local->number("attempt"), 2);
    EXPECT_EQ(local->number("pairs"), double(folded.check.self_intersecting_pairs));
  } else {
    EXPECT_EQ(full->number("attempt"), 2);
  }
  // The returned check is the final check of the returned mesh.
  const PrintabilityReport again = stage::final_check(fixed.mesh, o, 50.0);
  EXPECT_EQ(again.printable(), fixed.check.printable());
  EXPECT_EQ(again.self_intersecting_pairs, fixed.check.self_intersecting_pairs);
}

TEST(PrintableStages, RemeshReachesTheTargetAndReportsTheAttempt) {
  const TriMesh sphere = testing::make_icosphere(1.f, 4);  // 5120 faces
  PrintableOptions o;
  o.remeshing.target_faces = 1'000;
  PrintableReport r;
  const stage::RemeshResult out = stage::remesh(sphere, resolved(o), 50.0, r);
  ASSERT_TRUE(out.check.has_value());
  EXPECT_TRUE(out.check->printable());
  EXPECT_GT(out.mesh.num_faces(), 800u);
  EXPECT_LT(out.mesh.num_faces(), 1'250u);
  const ReportEvent* e = r.run.find_event("remesh.applied");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->number("attempt"), 1);
  EXPECT_EQ(e->number("faces"), double(out.mesh.num_faces()));
  EXPECT_EQ(r.run.counter("remesh_attempts"), 1);
  EXPECT_EQ(stage_names(r), (std::vector<std::string>{"remesh", "remesh_check"}));

  o.remesh = false;
  PrintableReport off;
  const stage::RemeshResult untouched = stage::remesh(sphere, resolved(o), 50.0, off);
  EXPECT_EQ(untouched.mesh.faces, sphere.faces);
  EXPECT_FALSE(untouched.check.has_value());
  EXPECT_TRUE(off.run.events.empty());
}

TEST(PrintableStages, RemeshKeepsTheSurfaceWhenEveryAttemptFails) {
  // Two tetrahedra sharing an edge: four faces on that edge, which the
  // remesher refuses (it needs a manifold surface).
  TriMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, 0, 1), Vec3f(0, -1, 0),
                 Vec3f(0, 0, -1)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 1, 4}, {0, 5, 1}, {1, 5, 4}, {0, 4, 5}};
  PrintableOptions o;
  o.remeshing.target_faces = 100;
  PrintableReport r;
  const stage::RemeshResult out = stage::remesh(m, resolved(o), 50.0, r);
  // The surface before remeshing, through the full repair (attempt 0),
  // with the check of what is returned.
  ASSERT_TRUE(out.check.has_value());
  EXPECT_EQ(out.check->printable(), stage::final_check(out.mesh, resolved(o), 50.0).printable());
  const ReportEvent* repaired = r.run.find_event("remesh.repaired");
  ASSERT_NE(repaired, nullptr);
  EXPECT_EQ(repaired->number("attempt"), 0);
  // The target, two edge lengths within 3 % of it (faces within 10 % of
  // the request), then 20 % shorter edges.
  ASSERT_EQ(r.run.count_events("remesh.failed"), 4u);
  const double first = r.run.events[0].number("edge");
  const double scales[] = {1.0, 0.97, 1.03, 0.8};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(r.run.events[k].number("attempt"), k + 1);
    EXPECT_NEAR(r.run.events[k].number("edge"), scales[k] * first, 1e-12);
  }
  EXPECT_TRUE(r.run.has_event("remesh.kept_original"));
  EXPECT_EQ(r.run.events[4].code, "remesh.kept_original");
}

TEST(PrintableStages, DirectionFieldFollowsTheStrandsAndMasksTheHead) {
  // Vertical strands around a sphere: the field is vertical everywhere.
  Strands s;
  for (int i = 0; i < 16; ++i) {
    const float a = 2 * float(M_PI) * i / 16;
    std::vector<Vec3f> pts;
    for (int k = 0; k < 10; ++k) pts.emplace_back(1.2f * std::cos(a), 1.f - 0.2f * k, 1.2f * std::sin(a));
    s.add_strand(pts);
  }
  const TriMesh hair = testing::make_icosphere(1.f, 2);
  TriMesh mesh = hair;
  PrintableReport r;
  stage::direction_field(mesh, StrandPointIndex(s), nullptr, PrintableOptions{}, 1.0, r);
  ASSERT_EQ(mesh.directions.size(), mesh.num_vertices());
  for (const Vec3f& d : mesh.directions) EXPECT_NEAR(std::abs(d.y()), 1.f, 1e-4f);
  EXPECT_EQ(mesh.normals.size(), mesh.num_vertices());
  EXPECT_TRUE(mesh.hair_mask.empty());
  EXPECT_EQ(stage_names(r), std::vector<std::string>{"direction_field"});
  // Hair and a head far from it in one mesh: the mask tells them apart.
  TriMesh both = concatenate(hair, translated(hair, Vec3f(5, 0, 0)));
  stage::direction_field(both, StrandPointIndex(s), &hair, PrintableOptions{}, 1.0, r);
  ASSERT_EQ(both.hair_mask.size(), both.num_vertices());
  for (std::size_t v = 0; v < both.num_vertices(); ++v)
    EXPECT_EQ(both.hair_mask[v], v < hair.num_vertices() ? 1.f : 0.f) << v;
}

TEST(PrintableStages, CheckThrowsForWhatIsNotPrintable) {
  const PrintableOptions o = resolved();
  const TriMesh sphere = testing::make_icosphere(1.f, 2);
  PrintableReport r;
  r.mm_per_unit = 50.0;
  stage::check(sphere, std::nullopt, o, r);
  EXPECT_TRUE(r.check.printable());
  EXPECT_TRUE(r.check.thickness_checked);
  EXPECT_EQ(r.run.counter("output_faces"), std::int64_t(sphere.num_faces()));
  EXPECT_EQ(stage_names(r), std::vector<std::string>{"check"});
  // A check the remeshing made is taken as is (not run, not timed again).
  PrintableReport given;
  PrintabilityReport fake;
  fake.closed = false;
  EXPECT_THROW(stage::check(sphere, fake, o, given), NotPrintableError);
  EXPECT_TRUE(given.run.stages.empty());
  TriMesh open = sphere;
  open.faces.pop_back();
  PrintableReport failed;
  failed.mm_per_unit = 50.0;
  try {
    stage::check(open, std::nullopt, o, failed);
    ADD_FAILURE() << "an open mesh passed";
  } catch (const NotPrintableError& e) {
    EXPECT_NE(std::string(e.what()).find("wrap: the result is not printable"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(failed.check.closed);
}

TEST(PrintableStages, MetricsOnlyWhenMeasuring) {
  Strands s;
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 1.5f, 0), Vec3f(0, 2, 0), Vec3f(0, 2.5f, 0)});
  TriMesh sphere = testing::make_icosphere(1.f, 2);
  PrintableOptions o;
  o.measure = false;
  PrintableReport r;
  r.mm_per_unit = 10.0;
  stage::metrics(sphere, s, StrandPointIndex(s), resolved(o), r);
  EXPECT_FALSE(r.fidelity.has_value());
  EXPECT_TRUE(r.run.stages.empty());
  o.measure = true;
  stage::metrics(sphere, s, StrandPointIndex(s), resolved(o), r);
  ASSERT_TRUE(r.fidelity.has_value());
  EXPECT_NEAR(r.fidelity->mean_distance, 1.0, 0.05);  // 0.5, 1, 1.5 above the unit sphere
  EXPECT_DOUBLE_EQ(r.run.metric("mean_distance_mm"), 10.0 * r.fidelity->mean_distance);
  EXPECT_EQ(stage_names(r), std::vector<std::string>{"metrics"});
}

TEST(PrintableStages, ThinRetryOnlyForAWrapThatIsOnlyTooThin) {
  PrintableOptions o;
  o.method = PrintableMethod::kWrap;
  o = resolved(o);
  PrintableReport failed;
  failed.check.closed = true;
  failed.check.no_self_intersections = true;
  failed.check.thickness_checked = true;
  failed.check.thick_enough = false;
  const std::optional<PrintableOptions> thicker = stage::thin_retry_options(o, failed);
  ASSERT_TRUE(thicker.has_value());
  EXPECT_DOUBLE_EQ(*thicker->wrap.offset_mm, 1.5 * *o.wrap.offset_mm);
  PrintableReport crossing = failed;
  crossing.check.no_self_intersections = false;
  EXPECT_FALSE(stage::thin_retry_options(o, crossing));
  PrintableOptions chen = o;
  chen.method = PrintableMethod::kChen;
  EXPECT_FALSE(stage::thin_retry_options(chen, failed));
  PrintableOptions off = o;
  off.wrap_thin_retry = false;
  EXPECT_FALSE(stage::thin_retry_options(off, failed));
}

}  // namespace
}  // namespace hairfab
