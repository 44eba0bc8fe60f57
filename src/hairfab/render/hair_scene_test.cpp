#include "hairfab/render/hair_scene.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <tuple>
#include <vector>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;
constexpr float kInf = std::numeric_limits<float>::infinity();

Strands make_strands(const std::vector<std::vector<Vec3f>>& polylines) {
  Strands s;
  for (const auto& line : polylines) s.add_strand(line);
  return s;
}

// One straight strand along +x from x = -1 to x = 1 (5 points), on the x axis.
Strands straight_strand(float direction = 1.f) {
  std::vector<Vec3f> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(direction * (-1.f + 0.5f * float(i)), 0.f, 0.f);
  return make_strands({line});
}

HairSceneOptions with_radius(float r, HairCurveType type = HairCurveType::kRoundLinear) {
  HairSceneOptions o;
  o.radius = r;
  o.curve_type = type;
  return o;
}

// A square z = z0 of half size `half`, faces up (+z) by their winding.
TriMesh make_plane(float z0, float half) {
  TriMesh m;
  m.positions = {Vec3f(-half, -half, z0), Vec3f(half, -half, z0), Vec3f(half, half, z0),
                 Vec3f(-half, half, z0)};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// ---- Reference geometry in double -------------------------------------------------------

// First entry distance t >= 0 of the ray o + t d (d unit) into the capsule of
// segment [a, b] and radius r (origin outside it); nullopt for a miss.
// (Cylinder part, then the end spheres.)
std::optional<double> ray_capsule(const Vec3d& o, const Vec3d& d, const Vec3d& a, const Vec3d& b,
                                  double r) {
  std::optional<double> best;
  const auto consider = [&](double t) {
    if (t >= 0.0 && (!best || t < *best)) best = t;
  };
  const Vec3d ba = b - a, oa = o - a;
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
  const double qa = baba - bard * bard;
  const double qb = baba * d.dot(oa) - baoa * bard;
  const double qc = baba * oa.dot(oa) - baoa * baoa - r * r * baba;
  const double disc = qb * qb - qa * qc;
  if (qa > 0.0 && disc >= 0.0) {
    const double t = (-qb - std::sqrt(disc)) / qa;
    const double y = baoa + t * bard;
    if (y > 0.0 && y < baba) consider(t);
  }
  for (const Vec3d& c : {a, b}) {
    const Vec3d oc = o - c;
    const double sb = d.dot(oc), sc = oc.dot(oc) - r * r, sd = sb * sb - sc;
    if (sd >= 0.0) consider(-sb - std::sqrt(sd));
  }
  return best;
}

// Distance from p to the segment [a, b].
double point_segment_distance(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
  const Vec3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

// Distance between the segments [p1, q1] and [p2, q2] (Ericson, Real-Time
// Collision Detection, 5.1.9).
double segment_segment_distance(const Vec3d& p1, const Vec3d& q1, const Vec3d& p2,
                                const Vec3d& q2) {
  const Vec3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2), denom = a * e - b * b;
  double s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

Vec3d to_d(const Vec3f& v) {
  return v.cast<double>();
}

// ---- Options and input checks ---------------------------------------------------------

TEST(HairSceneOptions, ValidateRejectsBadRadius) {
  EXPECT_NO_THROW(HairSceneOptions{}.validate());
  for (float r : {-1.f, std::numeric_limits<float>::quiet_NaN(), kInf}) {
    try {
      with_radius(r).validate();
      FAIL() << "radius " << r << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.option(), "scene.radius");
    }
  }
  HairSceneOptions bad_type;
  bad_type.curve_type = static_cast<HairCurveType>(42);
  EXPECT_THROW(bad_type.validate(), InvalidArgument);
}

TEST(HairScene, BadInputThrows) {
  const Strands good = straight_strand();
  // No thickness and radius 0.
  try {
    HairScene scene(good, nullptr, with_radius(0.f));
    FAIL() << "radius 0 without thickness accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.option(), "scene.radius");
  }
  EXPECT_THROW(HairScene(good, nullptr, with_radius(-0.1f)), InvalidArgument);
  // NaN point.
  Strands nan_strands = good;
  nan_strands.points[2].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(HairScene(nan_strands, nullptr, with_radius(0.1f)), InvalidData);
  // Nothing to trace: no strands; only single points; only zero-length segments.
  EXPECT_THROW(HairScene(Strands{}, nullptr, with_radius(0.1f)), InvalidData);
  EXPECT_THROW(
      HairScene(make_strands({{Vec3f(0, 0, 0)}, {Vec3f(1, 0, 0)}}), nullptr, with_radius(0.1f)),
      InvalidData);
  EXPECT_THROW(
      HairScene(make_strands({{Vec3f(1, 2, 3), Vec3f(1, 2, 3)}}), nullptr, with_radius(0.1f)),
      InvalidData);
  // Bad mesh: index out of range, no faces.
  TriMesh bad_mesh = make_plane(0.f, 1.f);
  bad_mesh.faces[0][2] = 17;
  EXPECT_THROW(HairScene(good, &bad_mesh, with_radius(0.1f)), InvalidData);
  TriMesh no_faces;
  no_faces.positions = {Vec3f(0, 0, 0)};
  EXPECT_THROW(HairScene(good, &no_faces, with_radius(0.1f)), InvalidData);
  // Units that differ.
  Strands in_cm = good;
  in_cm.unit = LengthUnit::kCentimeter;
  TriMesh in_mm = make_plane(0.f, 1.f);
  in_mm.unit = LengthUnit::kMillimeter;
  EXPECT_THROW(HairScene(in_cm, &in_mm, with_radius(0.1f)), InvalidData);
  // A mesh alone is fine.
  EXPECT_NO_THROW(HairScene(Strands{}, &in_mm, HairSceneOptions{}));
}

TEST(HairScene, BadRaysThrow) {
  const HairScene scene(straight_strand(), nullptr, with_radius(0.1f));
  const Vec3f o(0, 0, 1), d(0, 0, -1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(scene.intersect(Vec3f(nan, 0, 0), d), InvalidArgument);
  EXPECT_THROW(scene.intersect(o, Vec3f::Zero()), InvalidArgument);
  EXPECT_THROW(scene.intersect(o, d, -1.f), InvalidArgument);
  EXPECT_THROW(scene.intersect(o, d, 0.f, nan), InvalidArgument);
  EXPECT_THROW(scene.occluded(o, Vec3f(0, kInf, 0)), InvalidArgument);
  // An empty range hits nothing.
  EXPECT_FALSE(scene.intersect(o, d, 2.f, 1.f).has_value());
  EXPECT_FALSE(scene.occluded(o, d, 2.f, 1.f));
}

TEST(HairScene, Counts) {
  // Strand 1 has one point, strand 2 a zero-length segment among 3.
  const Strands s = make_strands({{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(2, 0, 0)},
                                  {Vec3f(5, 5, 5)},
                                  {Vec3f(0, 1, 0), Vec3f(0, 1, 0), Vec3f(1, 1, 0)}});
  const TriMesh plane = make_plane(-1.f, 3.f);
  for (HairCurveType type :
       {HairCurveType::kRoundLinear, HairCurveType::kFlatLinear, HairCurveType::kRoundCatmullRom}) {
    const HairScene scene(s, &plane, with_radius(0.05f, type));
    EXPECT_EQ(scene.num_strands(), 3u);
    EXPECT_EQ(scene.num_segments(), 3u);
    EXPECT_EQ(scene.num_faces(), 2u);
    EXPECT_EQ(scene.curve_type(), type);
    const auto [lo, hi] = scene.bounds();
    EXPECT_LE(lo.x(), -3.f);
    EXPECT_LE(lo.z(), -1.f);
    EXPECT_GE(hi.x(), 3.f);
    EXPECT_GE(hi.z(), 0.05f - 1e-6f);
    EXPECT_LT(hi.z(), 0.5f);  // not absurdly loose
  }
}

// ---- A single straight strand ---------------------------------------------------------

TEST(HairScene, StraightStrandRoundHitDistanceOffsetAndFrame) {
  const float r = 0.1f, z0 = 3.f;
  for (HairCurveType type : {HairCurveType::kRoundLinear, HairCurveType::kRoundCatmullRom}) {
    const HairScene scene(straight_strand(), nullptr, with_radius(r, type));
    for (float offset : {0.5f, -0.5f, 0.f, 0.9f}) {
      SCOPED_TRACE(::testing::Message() << "type " << int(type) << " offset " << offset);
      const float y = offset * r;
      const Vec3f origin(0.3f, y, z0), direction(0, 0, -1);
      const auto hit = scene.intersect(origin, direction);
      ASSERT_TRUE(hit.has_value());
      EXPECT_EQ(hit->kind, HairHitKind::kStrand);
      EXPECT_EQ(hit->strand, 0u);
      EXPECT_EQ(hit->segment, 2u);  // points x = 0 and x = 0.5
      EXPECT_NEAR(hit->u, 0.6f, 1e-3f);
      EXPECT_NEAR(hit->distance, z0 - std::sqrt(r * r - y * y), 1e-4f);
      EXPECT_TRUE(hit->position.isApprox(origin + hit->distance * direction, 1e-6f));
      EXPECT_NEAR(hit->radius, r, 1e-6f);
      EXPECT_NEAR(hit->h, offset, 1e-4f);  // +0.5 for y = +0.5 r (fibre along +x, ray -z)
      EXPECT_TRUE(hit->tangent.isApprox(Vec3f::UnitX(), 1e-5f));
      EXPECT_TRUE(hit->fibre_normal.isApprox(Vec3f::UnitZ(), 1e-5f));
      EXPECT_TRUE(hit->fibre_bitangent.isApprox(Vec3f::UnitY(), 1e-5f));
      // Surface normal: (0, y, z_hit) / r, facing the ray.
      const Vec3f expected_n(0.f, offset, std::sqrt(1.f - offset * offset));
      EXPECT_GT(hit->geometric_normal.dot(expected_n), 0.9999f) << hit->geometric_normal;
      EXPECT_NEAR(hit->geometric_normal.norm(), 1.f, 1e-5f);
      // h = sin(gamma): the normal's component along y.
      EXPECT_NEAR(hit->geometric_normal.dot(hit->fibre_bitangent), hit->h, 1e-3f);
      EXPECT_TRUE(scene.occluded(origin, direction));
      // A direction that is not unit: distance in units of |direction|.
      const auto scaled = scene.intersect(origin, 2.f * direction);
      ASSERT_TRUE(scaled.has_value());
      EXPECT_NEAR(scaled->distance, 0.5f * hit->distance, 1e-4f);
      EXPECT_NEAR(scaled->h, hit->h, 1e-4f);
    }
    // Misses beyond the radius, and when the range stops short.
    for (float y : {1.05f * r, -1.05f * r, 3.f * r}) {
      EXPECT_FALSE(scene.intersect(Vec3f(0.3f, y, z0), Vec3f(0, 0, -1)).has_value());
      EXPECT_FALSE(scene.occluded(Vec3f(0.3f, y, z0), Vec3f(0, 0, -1)));
    }
    EXPECT_FALSE(scene.intersect(Vec3f(0.3f, 0, z0), Vec3f(0, 0, -1), 0.f, 2.5f).has_value());
    EXPECT_FALSE(scene.occluded(Vec3f(0.3f, 0, z0), Vec3f(0, 0, -1), 0.f, 2.5f));
  }
}

TEST(HairScene, RayFromTheOtherSideFlipsFrameAndOffset) {
  // A ray along +z from below at y = +0.5 r: z = -z, y = z x x = -y, so h = -0.5.
  const float r = 0.1f;
  const HairScene scene(straight_strand(), nullptr, with_radius(r));
  const auto hit = scene.intersect(Vec3f(0.3f, 0.5f * r, -3.f), Vec3f(0, 0, 1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->fibre_normal.isApprox(-Vec3f::UnitZ(), 1e-5f));
  EXPECT_TRUE(hit->fibre_bitangent.isApprox(-Vec3f::UnitY(), 1e-5f));
  EXPECT_NEAR(hit->h, -0.5f, 1e-4f);
  EXPECT_LT(hit->geometric_normal.z(), 0.f);
}

TEST(HairScene, TangentRunsRootToTip) {
  const HairScene scene(straight_strand(-1.f), nullptr, with_radius(0.1f));  // along -x
  const auto hit = scene.intersect(Vec3f(0.3f, 0.05f, 3.f), Vec3f(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->tangent.isApprox(-Vec3f::UnitX(), 1e-5f));
  // Frame: y = z x x = (+z) x (-x) = -y, so the same ray offset gives h = -0.5.
  EXPECT_NEAR(hit->h, -0.5f, 1e-4f);
  EXPECT_EQ(hit->segment, 1u);  // points x = 0.5 and x = 0
}

TEST(HairScene, FlatCurveFacesTheRay) {
  const float r = 0.1f, z0 = 3.f;
  const HairScene scene(straight_strand(), nullptr, with_radius(r, HairCurveType::kFlatLinear));
  const auto hit = scene.intersect(Vec3f(0.3f, 0.5f * r, z0), Vec3f(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, z0, 1e-3f);  // the ribbon contains the axis
  EXPECT_NEAR(hit->h, 0.5f, 1e-3f);
  EXPECT_TRUE(hit->geometric_normal.isApprox(Vec3f::UnitZ(), 1e-5f));
  EXPECT_TRUE(hit->tangent.isApprox(Vec3f::UnitX(), 1e-5f));
  EXPECT_FALSE(scene.intersect(Vec3f(0.3f, 1.1f * r, z0), Vec3f(0, 0, -1)).has_value());
}

TEST(HairScene, ThicknessGivesTheRadius) {
  const float r = 0.1f;
  Strands s = straight_strand();
  s.thickness.assign(s.num_points(), 2.f * r);
  const HairScene scene(s, nullptr, with_radius(0.f));  // radius 0: thickness / 2
  const auto hit = scene.intersect(Vec3f(0.3f, 0.5f * r, 3.f), Vec3f(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->radius, r, 1e-6f);
  EXPECT_NEAR(hit->distance, 3.f - std::sqrt(0.75f) * r, 1e-4f);
  EXPECT_FALSE(scene.intersect(Vec3f(0.3f, 1.05f * r, 3.f), Vec3f(0, 0, -1)).has_value());
  // A tapered strand: the radius interpolates the thickness along the segment
  // (0.4 / 2 at x = 0 down to 0.2 / 2 at x = 0.5).
  s.thickness = {0.4f, 0.4f, 0.4f, 0.2f, 0.2f};
  const HairScene tapered(s, nullptr, with_radius(0.f));
  const auto t_hit = tapered.intersect(Vec3f(0.25f, 0.f, 3.f), Vec3f(0, 0, -1));
  ASSERT_TRUE(t_hit.has_value());
  EXPECT_EQ(t_hit->segment, 2u);
  EXPECT_NEAR(t_hit->radius, 0.2f - 0.1f * t_hit->u, 1e-5f);
  EXPECT_NEAR(t_hit->radius, 0.15f, 0.01f);
  EXPECT_NEAR(3.f - t_hit->distance, t_hit->radius, 0.01f);  // the cone's top
}

// The default radius is Bonneel et al.'s 120 um (what `hairfab render`
// uses), whatever the strands' thickness: 0.012 in centimetres.
TEST(HairScene, AutoRadiusIsBonneels) {
  Strands s = straight_strand();
  s.unit = LengthUnit::kCentimeter;
  s.thickness.assign(s.num_points(), 0.5f);
  EXPECT_FLOAT_EQ(bonneel_fibre_radius(s), 0.012f);
  const HairScene scene(s, nullptr, HairSceneOptions{});
  const auto hit = scene.intersect(Vec3f(0.3f, 0.f, 3.f), Vec3f(0, 0, -1));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->radius, 0.012f, 1e-6f);
  EXPECT_FALSE(scene.intersect(Vec3f(0.3f, 0.02f, 3.f), Vec3f(0, 0, -1)).has_value());
}

TEST(HairScene, CatmullRomFollowsACurvedStrand) {
  // A quarter circle of radius 1 about the origin in the xy plane, counter-
  // clockwise, 10 points; the Catmull-Rom tube stays within ~1e-3 of the arc.
  std::vector<Vec3f> arc;
  for (int i = 0; i < 10; ++i) {
    const float a = 0.5f * float(M_PI) * float(i) / 9.f;
    arc.emplace_back(std::cos(a), std::sin(a), 0.f);
  }
  const float r = 0.05f;
  const HairScene scene(make_strands({arc}), nullptr,
                        with_radius(r, HairCurveType::kRoundCatmullRom));
  EXPECT_EQ(scene.num_segments(), 9u);
  for (float angle : {0.2f, 0.5f, 0.77f, 1.3f}) {
    const Vec3f radial(std::cos(angle), std::sin(angle), 0.f);
    const Vec3f tangent(-radial.y(), radial.x(), 0.f);  // root to tip
    for (float offset : {0.f, 0.5f}) {
      SCOPED_TRACE(::testing::Message() << "angle " << angle << " offset " << offset);
      const Vec3f origin = 4.f * radial + Vec3f(0, 0, offset * r);
      const auto hit = scene.intersect(origin, -radial);
      ASSERT_TRUE(hit.has_value());
      EXPECT_NEAR(hit->distance, 3.f - std::sqrt(1.f - offset * offset) * r, 3e-3f);
      EXPECT_GT(hit->tangent.dot(tangent), 0.9999f);
      EXPECT_TRUE(hit->fibre_normal.isApprox(radial, 1e-3f));
      EXPECT_NEAR(hit->h, offset, 2e-2f);  // y = radial x tangent = +z
      EXPECT_EQ(hit->segment, static_cast<std::uint32_t>(angle / (0.5f * float(M_PI) / 9.f)));
    }
  }
}

// ---- Random segments against brute force -----------------------------------------------

struct RandomHair {
  Strands strands;
  float radius = 0.02f;
};

RandomHair random_hair(std::uint32_t seed, int num_strands) {
  RandomHair out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-1.f, 1.f), step(-0.25f, 0.25f);
  std::uniform_int_distribution<int> count(2, 6);
  for (int s = 0; s < num_strands; ++s) {
    std::vector<Vec3f> line{Vec3f(pos(rng), pos(rng), pos(rng))};
    const int n = count(rng);
    for (int i = 1; i < n; ++i)
      line.push_back(line.back() + Vec3f(step(rng), step(rng), step(rng)));
    out.strands.add_strand(line);
  }
  return out;
}

struct Ray {
  Vec3f origin, direction;
};

std::vector<Ray> random_rays(std::uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss;
  std::uniform_real_distribution<float> target(-1.f, 1.f);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    Vec3f o(gauss(rng), gauss(rng), gauss(rng));
    o = 4.f * o.normalized();  // outside every strand (they lie within |x| < 2.5)
    const Vec3f aim(target(rng), target(rng), target(rng));
    rays.push_back({o, (aim - o).normalized()});
  }
  return rays;
}

TEST(HairScene, RoundLinearAgreesWithBruteForceCapsules) {
  const RandomHair hair = random_hair(7, 120);  // ~400 segments
  const float r = hair.radius;
  const HairScene scene(hair.strands, nullptr, with_radius(r));
  ASSERT_GT(scene.num_segments(), 300u);
  const std::vector<Ray> rays = random_rays(11, 4000);
  int compared = 0, hits = 0;
  for (const Ray& ray : rays) {
    const Vec3d o = to_d(ray.origin), d = to_d(ray.direction);
    const Vec3d far = o + 20.0 * d;
    std::optional<double> best;
    std::uint32_t best_segment = 0;
    bool grazing = false;
    for (std::size_t s = 0; s < hair.strands.num_strands(); ++s) {
      for (std::uint32_t i = hair.strands.begin(s); i + 1 < hair.strands.end(s); ++i) {
        const Vec3d a = to_d(hair.strands.points[i]), b = to_d(hair.strands.points[i + 1]);
        if (std::abs(segment_segment_distance(o, far, a, b) - r) < 0.02 * r) grazing = true;
        const auto t = ray_capsule(o, d, a, b, r);
        if (t && (!best || *t < *best)) {
          best = t;
          best_segment = i;
        }
      }
    }
    if (grazing) continue;
    ++compared;
    const auto hit = scene.intersect(ray.origin, ray.direction);
    ASSERT_EQ(hit.has_value(), best.has_value()) << "ray " << compared;
    EXPECT_EQ(scene.occluded(ray.origin, ray.direction), best.has_value());
    if (!best) continue;
    ++hits;
    // Embree's curve intersection is float and less exact than its triangle
    // one: measured errors reach ~3.5e-4 at distances ~5 (1.7% of r).
    EXPECT_NEAR(hit->distance, *best, 1e-3) << "ray " << compared;
    if (std::abs(hit->distance - *best) > 1e-3) continue;
    EXPECT_EQ(hit->kind, HairHitKind::kStrand);
    // The hit lies on the surface of the segment it names (the closest one
    // may be a neighbour at a joint).
    const Vec3d a = to_d(hair.strands.points[hit->segment]);
    const Vec3d b = to_d(hair.strands.points[hit->segment + 1]);
    const Vec3d p = to_d(hit->position);
    EXPECT_NEAR(point_segment_distance(p, a, b), r, 2e-4) << best_segment;
    EXPECT_EQ(hit->strand, static_cast<std::uint32_t>(std::upper_bound(hair.strands.offsets.begin(),
                                                                       hair.strands.offsets.end(),
                                                                       hit->segment) -
                                                      hair.strands.offsets.begin() - 1));
    // Frame and offset: unit, orthogonal, facing the ray; tangent along the
    // segment; |h| = distance between the ray line and the axis line / r
    // where that is within the radius (the cylindrical part).
    const Vec3d axis = (b - a).normalized();
    EXPECT_GT(to_d(hit->tangent).dot(axis), 1.0 - 1e-5);
    EXPECT_NEAR(hit->fibre_normal.dot(hit->tangent), 0.f, 1e-5f);
    EXPECT_GT(hit->fibre_normal.dot(-ray.direction), 0.f);
    EXPECT_LE(hit->geometric_normal.dot(ray.direction), 0.f);
    EXPECT_NEAR(hit->geometric_normal.norm(), 1.f, 1e-5f);
    EXPECT_GE(hit->h, -1.f);
    EXPECT_LE(hit->h, 1.f);
    const Vec3d cross = axis.cross(d);
    if (cross.norm() > 1e-3) {
      const double line_distance = std::abs((o - a).dot(cross.normalized()));
      if (line_distance < 0.99 * r) {
        EXPECT_NEAR(std::abs(hit->h), line_distance / r, 1e-3);
      }
    }
    // Round surface normal: away from the axis through the hit.
    const double t_axis = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const Vec3d radial = (p - (a + t_axis * (b - a))).normalized();
    EXPECT_GT(to_d(hit->geometric_normal).dot(radial), 0.999);
  }
  EXPECT_GT(compared, 3500);
  EXPECT_GT(hits, 300);  // enough hits to mean something
}

// ---- Mesh and strands together ------------------------------------------------------------

TEST(HairScene, CloserOfMeshAndStrandIsReported) {
  const float r = 0.1f;
  // Strand above the plane z = 0 at z = 1 (along x), another below at z = -1.
  const Strands s =
      make_strands({{Vec3f(-2, 0, 1), Vec3f(2, 0, 1)}, {Vec3f(-2, 0.5f, -1), Vec3f(2, 0.5f, -1)}});
  const TriMesh plane = make_plane(0.f, 3.f);
  const HairScene scene(s, &plane, with_radius(r));
  const Vec3f down(0, 0, -1), up(0, 0, 1);

  const auto strand_hit = scene.intersect(Vec3f(0.2f, 0, 5), down);
  ASSERT_TRUE(strand_hit.has_value());
  EXPECT_EQ(strand_hit->kind, HairHitKind::kStrand);
  EXPECT_EQ(strand_hit->strand, 0u);
  EXPECT_NEAR(strand_hit->distance, 5.f - 1.f - r, 1e-4f);

  // Beside the first strand, above the second: the plane hides the second.
  const auto mesh_hit = scene.intersect(Vec3f(0.2f, 0.5f, 5), down);
  ASSERT_TRUE(mesh_hit.has_value());
  EXPECT_EQ(mesh_hit->kind, HairHitKind::kMesh);
  EXPECT_NEAR(mesh_hit->distance, 5.f, 1e-5f);
  EXPECT_TRUE(mesh_hit->front_face);
  EXPECT_TRUE(mesh_hit->geometric_normal.isApprox(Vec3f::UnitZ(), 1e-6f));
  EXPECT_TRUE(mesh_hit->position.isApprox(Vec3f(0.2f, 0.5f, 0.f), 1e-5f));
  EXPECT_LT(mesh_hit->face, 2u);
  // Barycentrics reproduce the position.
  const Face& f = plane.faces[mesh_hit->face];
  const Vec3f from_bary = (1.f - mesh_hit->bary_u - mesh_hit->bary_v) * plane.positions[f[0]] +
                          mesh_hit->bary_u * plane.positions[f[1]] +
                          mesh_hit->bary_v * plane.positions[f[2]];
  EXPECT_TRUE(from_bary.isApprox(mesh_hit->position, 1e-5f));

  // From below: the second strand first, elsewhere the back of the plane.
  const auto below = scene.intersect(Vec3f(0.2f, 0.5f, -5), up);
  ASSERT_TRUE(below.has_value());
  EXPECT_EQ(below->kind, HairHitKind::kStrand);
  EXPECT_EQ(below->strand, 1u);
  EXPECT_NEAR(below->distance, 4.f - r, 1e-4f);
  const auto back = scene.intersect(Vec3f(0.2f, -1.f, -5), up);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->kind, HairHitKind::kMesh);
  EXPECT_FALSE(back->front_face);
  EXPECT_TRUE(back->geometric_normal.isApprox(-Vec3f::UnitZ(), 1e-6f));

  // occluded agrees with intersect, with and without t_max before the hit.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(-1.f, 1.f);
  for (int i = 0; i < 2000; ++i) {
    const Vec3f o(3.f * uni(rng), uni(rng), 5.f * uni(rng));
    const Vec3f d = Vec3f(uni(rng), uni(rng), uni(rng)).normalized();
    const float t_max = 4.f * (uni(rng) + 1.f);
    const auto hit = scene.intersect(o, d, 0.f, t_max);
    EXPECT_EQ(scene.occluded(o, d, 0.f, t_max), hit.has_value()) << i;
    if (hit) {
      EXPECT_LE(hit->distance, t_max);
      EXPECT_FALSE(scene.occluded(o, d, 0.f, 0.999f * hit->distance)) << i;
    }
  }
}

// ---- Thread safety -------------------------------------------------------------------------

TEST(HairScene, ParallelQueriesMatchSerial) {
  const RandomHair hair = random_hair(5, 300);
  const TriMesh box = testing::make_box_mesh(Vec3f(-0.5f, -0.5f, -0.5f), Vec3f(0.5f, 0.5f, 0.5f));
  const HairScene scene(hair.strands, &box, with_radius(hair.radius));
  const std::vector<Ray> rays = random_rays(9, 20000);
  const auto key = [](const std::optional<HairHit>& h) {
    return h ? std::tuple(h->distance, int(h->kind), h->segment, h->face, h->h)
             : std::tuple(-1.f, -1, 0u, 0u, 0.f);
  };
  std::vector<std::optional<HairHit>> serial(rays.size()), parallel(rays.size());
  std::vector<char> serial_occ(rays.size()), parallel_occ(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    serial[i] = scene.intersect(rays[i].origin, rays[i].direction);
    serial_occ[i] = scene.occluded(rays[i].origin, rays[i].direction);
  }
  parallel_for(
      0, rays.size(),
      [&](std::size_t i) {
        parallel[i] = scene.intersect(rays[i].origin, rays[i].direction);
        parallel_occ[i] = scene.occluded(rays[i].origin, rays[i].direction);
      },
      16);
  int hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    EXPECT_EQ(key(serial[i]), key(parallel[i])) << i;
    EXPECT_EQ(serial_occ[i], parallel_occ[i]) << i;
    EXPECT_EQ(bool(serial_occ[i]), serial[i].has_value()) << i;
    hits += serial[i].has_value();
  }
  EXPECT_GT(hits, 1000);
}

// count_strand_hits against a brute-force walk of closest hits: a grid of
// parallel fibres along x (5 x 5 in y, z, spacing 4 radii) and a mesh
// quad behind it at z = -1.
TEST(HairScene, CountStrandHitsMatchesBruteForce) {
  const float r = 0.02f;
  std::vector<std::vector<Vec3f>> lines;
  for (int iy = 0; iy < 5; ++iy)
    for (int iz = 0; iz < 5; ++iz) {
      std::vector<Vec3f> line;
      for (int k = 0; k <= 8; ++k)
        line.emplace_back(-1.f + 0.25f * k, (iy - 2) * 4.f * r, (iz - 2) * 4.f * r);
      lines.push_back(line);
    }
  TriMesh quad;
  quad.positions = {Vec3f(-2, -2, -1), Vec3f(2, -2, -1), Vec3f(2, 2, -1), Vec3f(-2, 2, -1)};
  quad.faces = {{0, 1, 2}, {0, 2, 3}};
  const HairScene scene(make_strands(lines), &quad, with_radius(r));

  // Straight down through a column of 5 fibres: 5 crossings, then the mesh.
  auto down = scene.count_strand_hits(Vec3f(0.1f, 0, 1), Vec3f(0, 0, -1), 0.f, 1.5f);
  EXPECT_EQ(down.count, 5u);
  EXPECT_FALSE(down.blocked_by_mesh);
  EXPECT_TRUE(scene.count_strand_hits(Vec3f(0.1f, 0, 1), Vec3f(0, 0, -1)).blocked_by_mesh);
  // max_count saturates.
  const auto capped = scene.count_strand_hits(Vec3f(0.1f, 0, 1), Vec3f(0, 0, -1), 0.f, 1.5f,
                                              HairScene::kNoSegment, 3);
  EXPECT_EQ(capped.count, 3u);
  EXPECT_TRUE(capped.saturated);

  // Random rays from inside and around the block (not crossing strands
  // twice: straight fibres), t_max short of the mesh or beyond it.
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  int with_hits = 0, blocked = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3f origin(0.5f * u(gen), 0.3f * u(gen), 0.3f * u(gen));
    Vec3f dir(0.3f * u(gen), u(gen), u(gen));
    if (dir.norm() < 1e-3f) continue;
    dir.normalize();
    const float t_max = i % 2 == 0 ? 0.5f : kInf;
    const auto got = scene.count_strand_hits(origin, dir, 0.f, t_max);
    // Brute force: closest hit, step past it ignoring its segment, repeat.
    std::uint32_t count = 0, ignore = HairScene::kNoSegment;
    bool mesh = false;
    float t = 0.f;
    std::vector<std::uint32_t> seen;
    while (auto hit = scene.intersect(origin, dir, t, t_max, ignore)) {
      if (hit->kind == HairHitKind::kMesh) {
        mesh = true;
        break;
      }
      if (std::find(seen.begin(), seen.end(), hit->strand) == seen.end()) {
        seen.push_back(hit->strand);
        ++count;
      }
      t = hit->distance;
      ignore = hit->segment;
    }
    EXPECT_EQ(got.blocked_by_mesh, mesh) << i;
    if (!mesh) {
      EXPECT_EQ(got.count, count) << i;
    }
    with_hits += count > 0;
    blocked += mesh;
  }
  EXPECT_GT(with_hits, 50);
  EXPECT_GT(blocked, 20);
  EXPECT_THROW(scene.count_strand_hits(Vec3f(0, 0, 1), Vec3f::Zero()), InvalidArgument);
}

TEST(HairScene, MovesKeepTheScene) {
  HairScene a(straight_strand(), nullptr, with_radius(0.1f));
  HairScene b(std::move(a));
  EXPECT_TRUE(b.intersect(Vec3f(0, 0, 3), Vec3f(0, 0, -1)).has_value());
  HairScene c(straight_strand(), nullptr, with_radius(0.5f));
  c = std::move(b);
  EXPECT_NEAR(c.intersect(Vec3f(0, 0, 3), Vec3f(0, 0, -1))->distance, 2.9f, 1e-4f);
}

}  // namespace
}  // namespace hairfab
