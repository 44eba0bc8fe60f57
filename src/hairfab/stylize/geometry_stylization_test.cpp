// Geometry stylization (Echevarria et al. 2014 section 7): eq. 9, the wisp
// profiles of Fig. 11, and the printable displacement along the normals.
#include "hairfab/stylize/geometry_stylization.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <span>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <tuple>

#include "hairfab/geometry/printability.h"
#include "hairfab/geometry/surface_trace.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

using testing::as_span;
using testing::expect_bit_flips_are_safe;
using testing::expect_io_error;
using testing::expect_truncations_are_safe;
using testing::make_icosphere;

constexpr double kPi = 3.14159265358979323846;

// A flat grid of (nx + 1) x (ny + 1) vertices at (i, j, 0), unit spacing,
// normals +z. The hair runs along x: stripes of `width` rows (wisps).
TriMesh make_grid(int nx, int ny) { return testing::make_grid_mesh(nx, ny); }

constexpr int kNx = 30, kWidth = 10;
// Stripe values (V_high per wisp), from y = 0 up. Mostly |V| = 1, so the
// 99th percentile of |V_high| is 1 and v = V_high.
const std::vector<float> kStripes = {1.f, -1.f, 0.25f, -1.f, 1.f, -0.25f, 1.f};
constexpr int kNy = 7 * kWidth - 1;

int row_of(const TriMesh& m, std::size_t v) { return int(std::lround(m.positions[v].y())); }
int stripe_of(int row) { return row / kWidth; }

struct StripeScene {
  TriMesh mesh = make_grid(kNx, kNy);
  MeshTopology topology{mesh};
  std::vector<float> values;
  std::vector<VertexTensor> tensors;
  std::vector<float> pixel_size;
  std::vector<char> active;
  StripeScene() {
    const std::size_t n = mesh.num_vertices();
    for (std::size_t v = 0; v < n; ++v) values.push_back(kStripes[std::size_t(stripe_of(row_of(mesh, v)))]);
    VertexTensor t;
    t.gradient = Vec3f(0, 1, 0);  // across the stripes
    t.tangent = Vec3f(1, 0, 0);
    t.gradient_magnitude = 1.f;
    t.tangent_magnitude = 0.2f;
    tensors.assign(n, t);
    pixel_size.assign(n, 1.f);  // one mesh unit per pixel
    active.assign(n, 1);
  }
  std::vector<float> run(const GeometryStylizeOptions& o, double mm_per_unit = 0.5) const {
    return wisp_displacements(mesh, topology, values, tensors, pixel_size, active, mm_per_unit, o);
  }
};

// Where the walk must find the wisp boundary of the vertex in `row`: the
// relative change grows linearly across the edge between the last row of one
// stripe and the first of the next; it exceeds `thr` a fraction
// thr / (full change) into that edge.
double expected_x(int row, double thr) {
  const int k = stripe_of(row);
  const double v0 = kStripes[std::size_t(k)];
  const double denom = std::max(std::abs(v0), 0.1);
  const double below = std::abs(kStripes[std::size_t(k - 1)] - v0) / denom;
  const double above = std::abs(kStripes[std::size_t(k + 1)] - v0) / denom;
  const double b1 = (row - k * kWidth) + thr / below;
  const double b2 = (k * kWidth + kWidth - 1 - row) + thr / above;
  return b1 / (b1 + b2);
}

// Vertices of the stripes between two others, off the mesh's border columns
// (a path exactly along a border edge stops at once: surface_trace.h stops
// at boundary edges).
bool interior(const TriMesh& m, std::size_t v) {
  const int k = stripe_of(row_of(m, v));
  const long column = std::lround(m.positions[v].x());
  return k > 0 && k + 1 < int(kStripes.size()) && column > 0 && column < kNx;
}

TEST(GeometryStylization, BoxIsFlatInsideAWispAndPhiAtUnitOffset) {
  const StripeScene s;
  GeometryStylizeOptions o;  // box, phi 4 mm, gamma 0.6
  const double mm_per_unit = 0.5, phi = o.phi_mm / mm_per_unit;  // 8 mesh units
  const std::vector<float> d = s.run(o, mm_per_unit);
  std::map<int, float> per_stripe;
  float max_abs = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    const int k = stripe_of(row_of(s.mesh, v));
    if (!per_stripe.count(k)) per_stripe[k] = d[v];
    EXPECT_EQ(d[v], per_stripe[k]) << "vertex " << v << " of stripe " << k;
    max_abs = std::max(max_abs, std::abs(d[v]));
  }
  EXPECT_NEAR(max_abs, phi, 1e-5 * phi);
  EXPECT_NEAR(per_stripe[0], phi, 1e-5);    // v = 1: outward
  EXPECT_NEAR(per_stripe[1], -phi, 1e-5);   // v = -1: inward
  // Phi(0.25) = 0.25^gamma: gamma < 1 lifts small offsets above 0.25 phi.
  EXPECT_NEAR(per_stripe[2], phi * std::pow(0.25, 0.6), 1e-4);
  EXPECT_NEAR(per_stripe[5], -phi * std::pow(0.25, 0.6), 1e-4);
  EXPECT_GT(per_stripe[2], 0.25 * phi * 1.5);
  o.gamma = 1.0;
  const std::vector<float> linear = s.run(o, mm_per_unit);
  for (std::size_t v = 0; v < d.size(); ++v)
    if (stripe_of(row_of(s.mesh, v)) == 2) {
      ASSERT_NEAR(linear[v], 0.25 * phi, 1e-5);
    }
}

TEST(GeometryStylization, NormalisationIsByARobustMaximum) {
  StripeScene s;
  GeometryStylizeOptions o;
  const std::vector<float> d = s.run(o);
  // Scaling V_high does not change d (v is V_high over its 99th percentile).
  for (float& x : s.values) x *= 7.f;
  const std::vector<float> scaled = s.run(o);
  for (std::size_t v = 0; v < d.size(); ++v) ASSERT_NEAR(scaled[v], d[v], 1e-5f * 8) << v;
  // One outlier saturates at |v| = 1 and leaves the others as they were.
  s.values[0] *= 50.f;
  const std::vector<float> outlier = s.run(o);
  EXPECT_NEAR(outlier[0], d[0], 1e-5);
  for (std::size_t v = 1; v < d.size(); ++v) ASSERT_NEAR(outlier[v], d[v], 1e-5f * 8) << v;
}

TEST(GeometryStylization, SineVanishesAtWispBoundariesAndPeaksInTheMiddle) {
  const StripeScene s;
  GeometryStylizeOptions o;
  const std::vector<float> box = s.run(o);
  o.profile = WispProfile::kSine;
  const std::vector<float> sine = s.run(o);
  int edge_rows = 0, mid_rows = 0;
  for (std::size_t v = 0; v < box.size(); ++v) {
    if (!interior(s.mesh, v)) continue;
    const int row = row_of(s.mesh, v), in_stripe = row % kWidth;
    const double w = sine[v] / box[v];
    EXPECT_NEAR(w, std::sin(kPi * expected_x(row, o.discontinuity)), 0.02) << "row " << row;
    if (in_stripe == 0 || in_stripe == kWidth - 1) {
      EXPECT_LT(w, 0.2) << "row " << row;
      ++edge_rows;
    }
    if (in_stripe == 4 || in_stripe == 5) {
      EXPECT_GT(w, 0.97) << "row " << row;
      ++mid_rows;
    }
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
  }
  EXPECT_GT(edge_rows, 0);
  EXPECT_GT(mid_rows, 0);
}

TEST(GeometryStylization, TriangleCurveFileReproducesTheTriangle) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "hairfab_wisp_triangle.txt";
  {
    std::ofstream out(file);
    out << "# a triangle: 0 at the wisp boundaries, 1 in the middle\n0\n1   # peak\n\n0\n";
  }
  GeometryStylizeOptions o;
  o.curve = read_wisp_profile(file);
  std::filesystem::remove(file);
  ASSERT_EQ(o.curve, (std::vector<float>{0.f, 1.f, 0.f}));
  const StripeScene s;
  const std::vector<float> box = s.run(o);
  o.profile = WispProfile::kSine;
  const std::vector<float> sine = s.run(o);
  o.profile = WispProfile::kCurve;
  const std::vector<float> tri = s.run(o);
  for (std::size_t v = 0; v < box.size(); ++v) {
    if (!interior(s.mesh, v)) continue;
    const double x = expected_x(row_of(s.mesh, v), o.discontinuity);
    const double w = tri[v] / box[v];
    EXPECT_NEAR(w, 1 - std::abs(2 * x - 1), 0.03);
    // Same x as the sine: triangle(x) = 2 asin(sin(pi x)) / pi.
    const double from_sine = 2 / kPi * std::asin(std::clamp(double(sine[v] / box[v]), 0.0, 1.0));
    EXPECT_NEAR(w, from_sine, 2e-3);
  }
}

TEST(GeometryStylization, InactiveAndUnknownTensorVertices) {
  StripeScene s;
  GeometryStylizeOptions o;
  o.profile = WispProfile::kSine;
  const std::vector<float> box = [&] {
    GeometryStylizeOptions b;
    return s.run(b);
  }();
  std::size_t inactive = 0, unknown = 0;
  for (std::size_t v = 0; v < s.active.size(); ++v) {
    if (v % 7 == 0) s.active[v] = 0, ++inactive;
    if (v % 11 == 0) s.tensors[v] = VertexTensor{}, ++unknown;
  }
  const std::vector<float> d = s.run(o);
  for (std::size_t v = 0; v < d.size(); ++v) {
    if (!s.active[v]) {
      EXPECT_EQ(d[v], 0.f) << v;
    } else if (!s.tensors[v].known()) {
      EXPECT_EQ(d[v], box[v]) << v;  // eq. 9 alone
    }
  }
  EXPECT_GT(inactive, 0u);
  EXPECT_GT(unknown, 0u);
  // No active vertex: nothing moves.
  s.active.assign(s.active.size(), 0);
  for (float x : s.run(o)) ASSERT_EQ(x, 0.f);
}

TEST(GeometryStylization, WispsOnASphereAreFiniteAndBounded) {
  const TriMesh mesh = make_icosphere(1.f, 3);
  const MeshTopology topology(mesh);
  const std::size_t n = mesh.num_vertices();
  std::vector<float> values(n), pixel(n, 0.05f);
  std::vector<VertexTensor> tensors(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3f p = mesh.positions[v];
    values[v] = std::sin(8 * p.y()) > 0 ? 1.f : -0.5f;  // bands around the y axis
    const Vec3f g = (Vec3f(0, 1, 0) - p.y() * p).normalized();
    if (g.allFinite() && std::abs(p.y()) < 0.99f) tensors[v].gradient = g, tensors[v].tangent = p.cross(g);
  }
  GeometryStylizeOptions o;
  o.profile = WispProfile::kSine;
  const std::vector<float> d =
      wisp_displacements(mesh, topology, values, tensors, pixel, std::vector<char>(n, 1), 100.0, o);
  const double phi = o.phi_mm / 100.0;
  double max_abs = 0;
  for (float x : d) {
    ASSERT_TRUE(std::isfinite(x));
    ASSERT_LE(std::abs(x), phi * (1 + 1e-6));
    max_abs = std::max(max_abs, double(std::abs(x)));
  }
  EXPECT_GT(max_abs, 0.9 * phi);  // some vertex is mid-wisp
}

TEST(GeometryStylization, RefusesBadInputsAndOptions) {
  const StripeScene s;
  GeometryStylizeOptions o;
  EXPECT_THROW(s.run(o, 0.0), InvalidArgument);
  EXPECT_THROW(s.run(o, std::nan("")), InvalidArgument);
  auto with = [&](auto edit) {
    StripeScene t;
    edit(t);
    return t.run(o);
  };
  EXPECT_THROW(with([](StripeScene& t) { t.values[3] = std::nanf(""); }), InvalidArgument);
  EXPECT_THROW(with([](StripeScene& t) { t.values.pop_back(); }), InvalidArgument);
  EXPECT_THROW(with([](StripeScene& t) { t.tensors.pop_back(); }), InvalidArgument);
  EXPECT_THROW(with([](StripeScene& t) { t.pixel_size[2] = INFINITY; }), InvalidArgument);
  EXPECT_THROW(with([](StripeScene& t) { t.active.push_back(1); }), InvalidArgument);
  EXPECT_THROW(with([](StripeScene& t) { t.tensors[4].gradient = Vec3f(NAN, 0, 0); }), InvalidArgument);
  const TriMesh other = make_grid(3, 3);
  EXPECT_THROW(wisp_displacements(other, s.topology, s.values, s.tensors, s.pixel_size, s.active, 1.0, o),
               Error);

  auto bad = [&](auto edit) {
    GeometryStylizeOptions b;
    edit(b);
    EXPECT_THROW(b.validate(), InvalidArgument);
    EXPECT_THROW(s.run(b), InvalidArgument);
  };
  bad([](auto& b) { b.phi_mm = -1; });
  bad([](auto& b) { b.phi_mm = NAN; });
  bad([](auto& b) { b.gamma = 0; });
  bad([](auto& b) { b.discontinuity = 0; });
  bad([](auto& b) { b.max_wisp_half_width_px = 0; });
  bad([](auto& b) { b.value_percentile = 0; });
  bad([](auto& b) { b.max_limit_rounds = -1; });
  bad([](auto& b) { b.profile = WispProfile::kCurve; });  // no samples
  bad([](auto& b) { b.profile = WispProfile::kCurve, b.curve = {0.5f}; });
  bad([](auto& b) { b.profile = WispProfile::kCurve, b.curve = {0.f, 1.5f}; });
  bad([](auto& b) { b.profile = WispProfile::kCurve, b.curve = {0.f, NAN}; });
  EXPECT_NO_THROW(GeometryStylizeOptions{}.validate());

  EXPECT_EQ(wisp_profile_from_name("box"), WispProfile::kBox);
  EXPECT_EQ(wisp_profile_from_name("sine"), WispProfile::kSine);
  EXPECT_EQ(wisp_profile_from_name("curve"), WispProfile::kCurve);
  try {
    wisp_profile_from_name("triangle");
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("box, sine or curve"), std::string::npos) << e.what();
  }
}

// A closed box [lo, hi] with a lattice of n[0] x n[1] x n[2] cells on its
// faces (welded, outward).
TriMesh make_lattice_box(const Vec3f& lo, const Vec3f& hi, std::array<int, 3> n) {
  TriMesh m;
  std::map<std::tuple<int, int, int>, std::uint32_t> ids;
  auto id = [&](std::array<int, 3> c) {
    const auto key = std::make_tuple(c[0], c[1], c[2]);
    if (auto it = ids.find(key); it != ids.end()) return it->second;
    Vec3f p;
    for (int a = 0; a < 3; ++a) p[a] = lo[a] + (hi[a] - lo[a]) * float(c[a]) / float(n[a]);
    m.positions.push_back(p);
    return ids[key] = std::uint32_t(m.positions.size() - 1);
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (int side = 0; side < 2; ++side)
      for (int iu = 0; iu < n[u]; ++iu)
        for (int iw = 0; iw < n[w]; ++iw) {
          auto corner = [&](int du, int dw) {
            std::array<int, 3> c{};
            c[a] = side ? n[a] : 0, c[u] = iu + du, c[w] = iw + dw;
            return id(c);
          };
          const std::uint32_t p00 = corner(0, 0), p10 = corner(1, 0), p11 = corner(1, 1), p01 = corner(0, 1);
          if (side) m.faces.push_back({p00, p10, p11}), m.faces.push_back({p00, p11, p01});
          else m.faces.push_back({p00, p11, p10}), m.faces.push_back({p00, p01, p11});
        }
  }
  return m;
}

void expect_clean(const TriMesh& mesh) {
  const PrintabilityReport r = check_printability(mesh);
  EXPECT_TRUE(r.no_self_intersections) << r.self_intersecting_pairs << " pairs";
  EXPECT_TRUE(r.no_degenerate_faces) << r.degenerate_faces;
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.edge_manifold);
  EXPECT_TRUE(r.vertex_manifold);
  EXPECT_TRUE(r.oriented);
  EXPECT_TRUE(r.positive_volume) << r.volume;
}

TEST(GeometryStylization, ThinShellIsLimitedToStayFreeOfSelfIntersections) {
  // 10 x 10 x 0.2, displaced inward by more than the thickness: the two
  // sides would pass through each other.
  const TriMesh box = make_lattice_box(Vec3f(0, 0, 0), Vec3f(10, 10, 0.2f), {40, 40, 1});
  {
    const PrintabilityReport r = check_printability(box);
    ASSERT_TRUE(r.printable()) << r.problems.size();
  }
  const std::size_t n = box.num_vertices();
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (const bool random : {false, true}) {
    std::vector<float> d(n, -0.3f);
    if (random)
      for (float& x : d) x = u(rng);
    const DisplacementResult r = displace_along_normals(box, d);
    EXPECT_GT(r.limited_vertices, 0u);
    EXPECT_GT(r.gap_limited_vertices, 0u);
    // Most of the relief survives: no wholesale zeroing.
    EXPECT_LT(r.zeroed_vertices, n / 10);
    if (!random) {
      // Each vertex moves in by 0.45 of the free distance along its normal:
      // 0.09 on the flat sides (0.2 thick), more on the rims, whose normals
      // lean outward (oblique rays are longer), and the result needs no
      // further round.
      EXPECT_LT(r.max_displacement, 0.25);
      EXPECT_GT(r.mean_abs_displacement, 0.085);
      EXPECT_EQ(r.rounds, 0);
      EXPECT_EQ(r.gap_limited_vertices, n);
    }
    EXPECT_LE(r.max_displacement, 0.3 + 1e-6);
    EXPECT_GT(r.max_displacement, 0.0);
    ASSERT_EQ(r.displacements.size(), n);
    std::size_t reduced = 0;
    for (std::size_t v = 0; v < n; ++v) {
      // Only ever reduced, never flipped.
      EXPECT_LE(std::abs(r.displacements[v]), std::abs(d[v]));
      EXPECT_GE(r.displacements[v] * d[v], 0.f);
      reduced += r.displacements[v] != d[v];
    }
    EXPECT_EQ(reduced, r.limited_vertices);
    EXPECT_EQ(r.mesh.faces, box.faces);
    expect_clean(r.mesh);
  }
}

TEST(GeometryStylization, SmallDisplacementsOnASphereAreNotLimited) {
  const TriMesh sphere = make_icosphere(1.f, 3);
  std::vector<float> d(sphere.num_vertices());
  for (std::size_t v = 0; v < d.size(); ++v) d[v] = 0.03f * std::sin(9 * sphere.positions[v].x());
  const DisplacementResult r = displace_along_normals(sphere, d);
  EXPECT_EQ(r.limited_vertices, 0u);
  EXPECT_EQ(r.gap_limited_vertices, 0u);
  EXPECT_EQ(r.rounds, 0);
  EXPECT_EQ(r.displacements, d);
  TriMesh normals = sphere;
  normals.compute_vertex_normals();
  double sum = 0, max_abs = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    const Vec3f expected = sphere.positions[v] + d[v] * normals.normals[v];
    ASSERT_LT((r.mesh.positions[v] - expected).norm(), 1e-6f);
    sum += std::abs(d[v]), max_abs = std::max(max_abs, double(std::abs(d[v])));
  }
  EXPECT_NEAR(r.max_displacement, max_abs, 1e-7);
  EXPECT_NEAR(r.mean_abs_displacement, sum / double(d.size()), 1e-7);
  expect_clean(r.mesh);
}

TEST(GeometryStylization, DisplaceRefusesBadInput) {
  const TriMesh sphere = make_icosphere(1.f, 2);
  std::vector<float> d(sphere.num_vertices(), 0.01f);
  d[5] = std::nanf("");
  EXPECT_THROW(displace_along_normals(sphere, d), InvalidArgument);
  d[5] = INFINITY;
  EXPECT_THROW(displace_along_normals(sphere, d), InvalidArgument);
  d.pop_back();
  EXPECT_THROW(displace_along_normals(sphere, d), InvalidArgument);
  d.assign(sphere.num_vertices(), 0.01f);
  GeometryStylizeOptions o;
  o.max_limit_rounds = 100;
  EXPECT_THROW(displace_along_normals(sphere, d, o), InvalidArgument);
  // An input that already self-intersects: two overlapping spheres.
  TriMesh two = sphere;
  TriMesh shifted = sphere;
  for (Vec3f& p : shifted.positions) p.x() += 0.5f;
  two.append(shifted);
  EXPECT_THROW(displace_along_normals(two, std::vector<float>(two.num_vertices(), 0.f)), InvalidData);
}

TEST(GeometryStylization, WispProfileFileErrors) {
  EXPECT_EQ(parse_wisp_profile("0 0.5\t1\r\n# c\n  0.25 # x\n+1e-1", "t"),
            (std::vector<float>{0.f, 0.5f, 1.f, 0.25f, 0.1f}));
  auto io = [](const std::string& text, const std::string& part, std::uint64_t line) {
    try {
      parse_wisp_profile(text, "profile.txt");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("profile.txt"), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
      if (line) {
        EXPECT_EQ(e.where().line, line) << what;
      }
    }
  };
  io("0 1\n0.5 abc\n", "not a number", 2);
  io("0 1\n\n0.5x\n", "not a number", 3);
  io("0\n1.5\n", "not in [0, 1]", 2);
  io("0 -0.1", "not in [0, 1]", 1);
  io("0 nan", "not in [0, 1]", 1);
  io("0 inf", "not in [0, 1]", 1);
  io("# only a comment\n0.5\n", "at least 2", 0);
  io("", "at least 2", 0);
  io(std::string("0 \0 1", 5), "not a number", 1);
  std::string many;
  for (int i = 0; i < 100001; ++i) many += "0.5\n";
  io(many, "more than 100000", 100001);
  const std::string missing = "/nonexistent/hairfab_no_such_profile.txt";
  expect_io_error([&] { read_wisp_profile(missing); }, missing);

  const std::string good = "# triangle\n0 0.25 0.5\n0.75 1 # top\n0.5 0\n";
  auto parse = [](std::span<const char> bytes) {
    const std::vector<float> c = parse_wisp_profile(std::string_view(bytes.data(), bytes.size()), "m");
    for (float x : c) ASSERT_TRUE(x >= 0.f && x <= 1.f);
    ASSERT_GE(c.size(), 2u);
  };
  expect_truncations_are_safe(as_span(good), parse);
  expect_bit_flips_are_safe(as_span(good), parse, 2000, 3);
}

// Timing on a large icosphere (run with --gtest_also_run_disabled_tests).
TEST(GeometryStylization, DISABLED_Timing) {
  for (int level : {6, 7}) {
    const TriMesh mesh = make_icosphere(100.f, level);
    const MeshTopology topology(mesh);
    const std::size_t n = mesh.num_vertices();
    std::vector<float> values(n), pixel(n, float(mean_edge_length(mesh)));
    std::vector<VertexTensor> tensors(n);
    for (std::size_t v = 0; v < n; ++v) {
      const Vec3f p = mesh.positions[v] / 100.f;
      values[v] = std::sin(40 * p.y()) > 0 ? 1.f : -0.6f;
      const Vec3f g = (Vec3f(0, 1, 0) - p.y() * p).normalized();
      if (std::abs(p.y()) < 0.99f) tensors[v].gradient = g, tensors[v].tangent = p.cross(g);
    }
    for (WispProfile profile : {WispProfile::kBox, WispProfile::kSine}) {
      GeometryStylizeOptions o;
      o.profile = profile;
      auto t0 = std::chrono::steady_clock::now();
      const std::vector<float> d =
          wisp_displacements(mesh, topology, values, tensors, pixel, std::vector<char>(n, 1), 1.0, o);
      auto t1 = std::chrono::steady_clock::now();
      const DisplacementResult r = displace_along_normals(mesh, d, o);
      auto t2 = std::chrono::steady_clock::now();
      std::printf("level %d: %zu vertices, %s: wisp_displacements %.3f s, displace_along_normals %.3f s "
                  "(rounds %d, limited %zu, gap-limited %zu, max |d| %.3f)\n",
                  level, n, std::string(enum_name(profile)).c_str(), std::chrono::duration<double>(t1 - t0).count(),
                  std::chrono::duration<double>(t2 - t1).count(), r.rounds, r.limited_vertices, r.gap_limited_vertices, r.max_displacement);
    }
  }
}

}  // namespace
}  // namespace hairfab
