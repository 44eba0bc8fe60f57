#include "hairfab/strands/hairstyle_generator.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

const ParametricHead& head() {
  static const ParametricHead h;
  return h;
}

HairstyleOptions small(HairStyle style, std::size_t count = 400, std::size_t points = 32) {
  HairstyleOptions o;
  o.style = style;
  o.count = count;
  o.points_per_strand = points;
  o.num_clumps = 40;
  return o;
}

double polyline_length(std::span<const Vec3f> pts) {
  double l = 0;
  for (std::size_t k = 1; k < pts.size(); ++k) l += (pts[k] - pts[k - 1]).norm();
  return l;
}

// Mean over interior points of turning angle / mean adjacent segment length.
double mean_curvature(const Strands& s) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.num_strands(); ++i) {
    const auto p = s.strand(i);
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      const Vec3f a = p[k] - p[k - 1], b = p[k + 1] - p[k];
      if (a.norm() < 1e-6f || b.norm() < 1e-6f) continue;
      const double c = std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0);
      sum += std::acos(c) / (0.5 * (a.norm() + b.norm()));
      ++n;
    }
  }
  return n ? sum / n : 0;
}

TEST(HairStyleNames, RoundTrip) {
  EXPECT_EQ(all_hair_styles().size(), 5u);
  for (HairStyle s : all_hair_styles()) EXPECT_EQ(parse_hair_style(hair_style_name(s)), s);
  EXPECT_EQ(parse_hair_style("curly"), HairStyle::kCurly);
  EXPECT_FALSE(parse_hair_style("Curly").has_value());
  EXPECT_FALSE(parse_hair_style("").has_value());
  EXPECT_FALSE(parse_hair_style("afro").has_value());
}

TEST(HairstyleOptions, StyleFieldsOverrideThePreset) {
  HairstyleOptions o;
  o.style = HairStyle::kCurly;
  EXPECT_EQ(o.style_parameters().curl_radius, style_preset(HairStyle::kCurly).curl_radius);
  o.length = 33.f;
  o.curl_radius = 0.f;
  EXPECT_EQ(o.style_parameters().length, 33.f);
  EXPECT_EQ(o.style_parameters().curl_radius, 0.f);
  EXPECT_EQ(o.style_parameters().gravity, style_preset(HairStyle::kCurly).gravity);
  EXPECT_GT(style_preset(HairStyle::kLong).length, style_preset(HairStyle::kStraight).length);
  EXPECT_LT(style_preset(HairStyle::kShort).length, style_preset(HairStyle::kStraight).length);
}

TEST(HairstyleGenerator, CountsPointsAndAttributes) {
  HairstyleOptions o = small(HairStyle::kWavy, 300, 17);
  const Strands s = generate_hairstyle(o, head());
  ASSERT_EQ(s.num_strands(), 300u);
  ASSERT_EQ(s.num_points(), 300u * 17);
  for (std::size_t i = 0; i < s.num_strands(); ++i) ASSERT_EQ(s.strand_size(i), 17u);
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.unit, LengthUnit::kCentimeter);
  ASSERT_EQ(s.thickness.size(), s.num_points());
  for (float t : s.thickness) ASSERT_EQ(t, o.thickness);
  ASSERT_EQ(s.colors.size(), s.num_points());
  for (const Vec3f& c : s.colors) {
    ASSERT_GE(c.minCoeff(), 0.f);
    ASSERT_LE(c.maxCoeff(), 1.f);
    ASSERT_LT((c - *o.color).norm(), 0.2f * o.color->norm() + 1e-6f);
  }
  ASSERT_EQ(s.root_uv.size(), s.num_strands());
  for (std::size_t i = 0; i < s.num_strands(); ++i) {
    ASSERT_GE(s.root_uv[i].minCoeff(), 0.f);
    ASSERT_LE(s.root_uv[i].maxCoeff(), 1.f);
    ASSERT_TRUE(s.root_uv[i].isApprox(head().uv(s.strand(i)[0])));
  }
  o.color.reset();
  o.points_per_strand = 2;
  const Strands t = generate_hairstyle(o, head());
  EXPECT_TRUE(t.colors.empty());
  EXPECT_EQ(t.num_points(), 600u);
}

TEST(HairstyleGenerator, DeterministicForASeedWhateverTheThreadCount) {
  HairstyleOptions o = small(HairStyle::kCurly, 600, 24);
  const Strands a = generate_hairstyle(o, head());
  Strands single;
  {
    tbb::task_arena one(1);
    one.execute([&] { single = generate_hairstyle(o, head()); });
  }
  EXPECT_TRUE(a == single);
  EXPECT_TRUE(a == generate_hairstyle(o, head()));
  o.seed = 2;
  const Strands b = generate_hairstyle(o, head());
  ASSERT_EQ(a.num_points(), b.num_points());
  std::size_t differ = 0;
  for (std::size_t p = 0; p < a.num_points(); ++p) differ += a.points[p] != b.points[p];
  EXPECT_GT(differ, a.num_points() * 9 / 10);
}

TEST(HairstyleGenerator, NoStyleEntersTheParametricHead) {
  for (HairStyle style : all_hair_styles()) {
    for (float gravity : {0.f, 1.f}) {
      HairstyleOptions o = small(style, 400, 48);
      o.gravity = gravity;
      const Strands s = generate_hairstyle(o, head());
      for (std::size_t p = 0; p < s.num_points(); ++p)
        ASSERT_GE(head().signed_distance(s.points[p]), 0.f)
            << hair_style_name(style) << " gravity " << gravity << " point " << p;
    }
  }
}

TEST(HairstyleGenerator, NoStyleEntersAMeshHead) {
  const TriMesh mesh = head().mesh(24);
  const MeshHead mesh_head(mesh);
  const MeshDistance distance(mesh);
  for (HairStyle style : all_hair_styles()) {
    const Strands s = generate_hairstyle(small(style, 200, 32), mesh_head);
    ASSERT_EQ(s.num_strands(), 200u);
    for (std::size_t p = 0; p < s.num_points(); ++p)
      ASSERT_GE(distance.signed_distance(s.points[p]), 0.f)
          << hair_style_name(style) << " point " << p;
    std::size_t outside_scalp = 0;
    for (std::size_t i = 0; i < s.num_strands(); ++i) {
      const Vec3f root = s.strand(i)[0];
      ASSERT_LT(std::abs(distance.signed_distance(root)), 1e-2f);
      outside_scalp += !mesh_head.in_scalp(root);
    }
    EXPECT_EQ(outside_scalp, 0u);
  }
  // The TriMesh overload builds the same MeshHead.
  const HairstyleOptions o = small(HairStyle::kShort, 100, 8);
  EXPECT_TRUE(generate_hairstyle(o, mesh) == generate_hairstyle(o, mesh_head));
}

TEST(HairstyleGenerator, RootsLieOnTheScalp) {
  const Strands s = generate_hairstyle(small(HairStyle::kStraight, 1000, 8), head());
  for (std::size_t i = 0; i < s.num_strands(); ++i) {
    const Vec3f root = s.strand(i)[0];
    ASSERT_GE(head().signed_distance(root), 0.f);
    ASSERT_LT(head().signed_distance(root), 1e-2f);
    ASSERT_TRUE(head().in_scalp(root)) << "strand " << i;
  }
}

TEST(HairstyleGenerator, StraightLengthsMatchTheRequest) {
  HairstyleOptions o = small(HairStyle::kStraight, 500, 64);
  o.length = 25.f;
  o.length_variation = 0.2f;
  const Strands s = generate_hairstyle(o, head());
  double mean = 0;
  for (std::size_t i = 0; i < s.num_strands(); ++i) {
    const double l = polyline_length(s.strand(i));
    ASSERT_GE(l, 25.0 * 0.8 * 0.97) << "strand " << i;
    ASSERT_LE(l, 25.0 * 1.2 * 1.05) << "strand " << i;
    mean += l / s.num_strands();
  }
  EXPECT_NEAR(mean, 25.0, 1.0);
  // Without variation, frizz or clumping every centreline is the length.
  o.length_variation = 0;
  o.frizz = 0;
  o.clumping = 0;
  const Strands t = generate_hairstyle(o, head());
  for (std::size_t i = 0; i < t.num_strands(); ++i)
    ASSERT_NEAR(polyline_length(t.strand(i)), 25.0, 0.25) << "strand " << i;
}

TEST(HairstyleGenerator, CurlyStrandsAreMoreCurvedThanStraightOnes) {
  const double straight =
      mean_curvature(generate_hairstyle(small(HairStyle::kStraight, 300, 64), head()));
  const double wavy = mean_curvature(generate_hairstyle(small(HairStyle::kWavy, 300, 64), head()));
  const double curly =
      mean_curvature(generate_hairstyle(small(HairStyle::kCurly, 300, 64), head()));
  EXPECT_GT(curly, 2 * straight);
  EXPECT_GT(wavy, straight);
  // A helix of radius r and pitch p has curvature r / (r^2 + (p / 2 pi)^2).
  const StyleParameters c = style_preset(HairStyle::kCurly);
  const double b = 10.0 / c.curl_frequency / (2 * M_PI);
  EXPECT_GT(curly, 0.3 * c.curl_radius / (c.curl_radius * c.curl_radius + b * b));
}

TEST(HairstyleGenerator, GravityPullsTipsDown) {
  auto mean_drop = [](float gravity) {
    HairstyleOptions o = small(HairStyle::kStraight, 400, 32);
    o.gravity = gravity;
    const Strands s = generate_hairstyle(o, head());
    double drop = 0;
    for (std::size_t i = 0; i < s.num_strands(); ++i)
      drop += (s.strand(i).back().y() - s.strand(i).front().y()) / s.num_strands();
    return drop;
  };
  const double full = mean_drop(1.f), none = mean_drop(0.f);
  EXPECT_LT(full, -5.0);  // tips well below roots on average
  EXPECT_LT(full, none - 5.0);
}

TEST(HairstyleGenerator, ClumpingDrawsTipsTogether) {
  auto tip_spread = [](float clumping) {
    HairstyleOptions o = small(HairStyle::kStraight, 400, 32);
    o.clumping = clumping;
    o.frizz = 0;
    const Strands s = generate_hairstyle(o, head());
    // Mean distance from each tip to its nearest other tip.
    double sum = 0;
    for (std::size_t i = 0; i < s.num_strands(); ++i) {
      float best = 1e30f;
      for (std::size_t j = 0; j < s.num_strands(); ++j)
        if (j != i) best = std::min(best, (s.strand(i).back() - s.strand(j).back()).norm());
      sum += best;
    }
    return sum / s.num_strands();
  };
  EXPECT_LT(tip_spread(0.9f), 0.6 * tip_spread(0.f));
}

TEST(HairstyleGenerator, RejectsBadOptions) {
  auto expect_bad = [](const HairstyleOptions& o, const std::string& field) {
    try {
      generate_hairstyle(o, head());
      ADD_FAILURE() << field << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "hairstyle." + field) << e.what();
    }
  };
  const HairstyleOptions good = small(HairStyle::kStraight, 10, 4);
  HairstyleOptions o = good;
  o.count = 0;
  expect_bad(o, "count");
  o.count = 2'000'001;
  expect_bad(o, "count");
  o = good;
  o.points_per_strand = 1;
  expect_bad(o, "points_per_strand");
  o.points_per_strand = 10'001;
  expect_bad(o, "points_per_strand");
  o = good;
  o.count = 2'000'000;
  o.points_per_strand = 10'000;  // 2e10 points
  expect_bad(o, "count");
  o = good;
  o.length = 0.f;
  expect_bad(o, "length");
  o.length = std::nanf("");
  expect_bad(o, "length");
  o.length = INFINITY;
  expect_bad(o, "length");
  o = good;
  o.gravity = 1.5f;
  expect_bad(o, "gravity");
  o = good;
  o.clumping = -0.1f;
  expect_bad(o, "clumping");
  o = good;
  o.curl_radius = -1.f;
  expect_bad(o, "curl_radius");
  o = good;
  o.curl_frequency = std::nanf("");
  expect_bad(o, "curl_frequency");
  o = good;
  o.wave_length = 0.f;
  expect_bad(o, "wave_length");
  o = good;
  o.frizz = 10.f;
  expect_bad(o, "frizz");
  o = good;
  o.length_variation = 1.f;
  expect_bad(o, "length_variation");
  o = good;
  o.num_clumps = 0;
  expect_bad(o, "num_clumps");
  o = good;
  o.thickness = 0.f;
  expect_bad(o, "thickness");
  o = good;
  o.head_margin = -1.f;
  expect_bad(o, "head_margin");
  o = good;
  o.color = Vec3f(0.5f, 2.f, 0.f);
  expect_bad(o, "color");
}

// The heads of the jump and length tests: analytic, its mesh, and a box (a
// mesh head with sharp edges, where the nearest surface point of an inside
// point is most discontinuous).
struct NamedHead {
  std::string name;
  const HeadModel* head;
};

const std::vector<NamedHead>& jump_test_heads() {
  static const MeshHead mesh_head(head().mesh(24));
  static const MeshHead box_head(
      testing::make_box_mesh(Vec3f(-8.f, -10.f, -9.f), Vec3f(8.f, 10.f, 9.f)));
  static const std::vector<NamedHead> heads = {
      {"parametric", &head()}, {"mesh", &mesh_head}, {"box", &box_head}};
  return heads;
}

// The default options of a style with enough strands (and the default 300
// clumps) that strands whose clump guide went another way occur.
HairstyleOptions jump_test_options(HairStyle style) {
  HairstyleOptions o;
  o.style = style;
  o.count = 1000;
  o.points_per_strand = 48;
  return o;
}

// The hair of jump_test_options(style) on jump_test_heads()[h], grown once.
const Strands& jump_test_hair(std::size_t h, HairStyle style) {
  static std::map<std::pair<std::size_t, HairStyle>, Strands> cache;
  auto it = cache.find({h, style});
  if (it == cache.end())
    it = cache
             .emplace(std::pair(h, style),
                      generate_hairstyle(jump_test_options(style), *jump_test_heads()[h].head))
             .first;
  return it->second;
}

// Within a strand, styled segments differ by the arc factor of the style
// (at most sqrt(1 + (2 pi a / lambda)^2) ~ 1.42 between the steepest and the
// flattest part of the wavy preset's sine), the first one rises from the
// scalp to head_margin as well (1.5x the others for the short preset),
// frizz changes each by up to 2 sqrt(3) frizz, and sliding over the head
// shortens some; 3x the median bounds all of these. Projecting points deep
// inside the head to its nearest surface point made single segments of up to
// 40x the median (17 cm in 0.44 cm ones).
TEST(HairstyleGenerator, NoSegmentJumpsOnAnyHead) {
  for (std::size_t h = 0; h < jump_test_heads().size(); ++h) {
    for (HairStyle style : all_hair_styles()) {
      const Strands& s = jump_test_hair(h, style);
      for (std::size_t i = 0; i < s.num_strands(); ++i) {
        const auto p = s.strand(i);
        std::vector<float> segments;
        for (std::size_t k = 1; k < p.size(); ++k) segments.push_back((p[k] - p[k - 1]).norm());
        const float longest = *std::max_element(segments.begin(), segments.end());
        std::nth_element(segments.begin(), segments.begin() + segments.size() / 2, segments.end());
        ASSERT_LE(longest, 3.f * segments[segments.size() / 2])
            << jump_test_heads()[h].name << " " << hair_style_name(style) << " strand " << i;
      }
    }
  }
}

// The box head is not covered by the penetration tests above.
TEST(HairstyleGenerator, NoStyleEntersABoxHead) {
  const std::size_t box = 2;
  const HeadModel& h = *jump_test_heads()[box].head;
  for (HairStyle style : all_hair_styles()) {
    const Strands& s = jump_test_hair(box, style);
    for (std::size_t p = 0; p < s.num_points(); ++p)
      ASSERT_GE(h.signed_distance(s.points[p]), 0.f) << hair_style_name(style) << " point " << p;
  }
}

// A strand's centreline is at most length * (1 + length_variation) long, and
// the style moves each point by an offset in the plane normal to it: a helix
// of radius r and f turns per 10 cm has arc factor sqrt(1 + (2 pi r f / 10)^2),
// and a sine of amplitude a and period lambda at most sqrt(1 + (2 pi a /
// lambda)^2), where r and a are up to 1.2x the style's (per-strand size
// variation). 5% slack covers the offset's tangential part on the bent
// centreline, frizz, and clumping (a blend of two such strands, the strand's
// and its guide's, plus the change of the blend weight); head_margin is what
// the first segment rises from the scalp. Projected jumps made curly strands
// 3.4x too long (77 cm for a 23 cm request).
TEST(HairstyleGenerator, StrandLengthsStayWithinTheStyledArcLength) {
  for (std::size_t h = 0; h < jump_test_heads().size(); ++h) {
    for (HairStyle style : all_hair_styles()) {
      const HairstyleOptions o = jump_test_options(style);
      const StyleParameters sp = o.style_parameters();
      const double slope =
          2 * M_PI * 1.2 *
          (sp.wave_amplitude / sp.wave_length + sp.curl_radius * sp.curl_frequency / 10);
      const double bound =
          sp.length * (1 + o.length_variation) * std::sqrt(1 + slope * slope) * 1.05 +
          o.head_margin;
      const Strands& s = jump_test_hair(h, style);
      for (std::size_t i = 0; i < s.num_strands(); ++i)
        ASSERT_LE(polyline_length(s.strand(i)), bound)
            << jump_test_heads()[h].name << " " << hair_style_name(style) << " strand " << i;
    }
  }
}

TEST(HairstyleGenerator, ZeroMarginAndCoarseStrandsStayOutside) {
  HairstyleOptions o = small(HairStyle::kCurly, 200, 3);
  o.head_margin = 0.f;
  o.length = 60.f;
  const Strands s = generate_hairstyle(o, head());
  for (const Vec3f& p : s.points) ASSERT_GE(head().signed_distance(p), 0.f);
}

}  // namespace
}  // namespace hairfab
