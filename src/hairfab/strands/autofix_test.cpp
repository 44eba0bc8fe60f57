#include "hairfab/strands/autofix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/testing/testing.h"

namespace hairfab {
namespace {

// Reverses strand s in place (points and per-point attributes).
void reverse_strand(Strands& st, std::size_t s) {
  const auto b = st.begin(s), e = st.end(s);
  std::reverse(st.points.begin() + b, st.points.begin() + e);
  if (!st.thickness.empty()) std::reverse(st.thickness.begin() + b, st.thickness.begin() + e);
  if (!st.colors.empty()) std::reverse(st.colors.begin() + b, st.colors.begin() + e);
}

TEST(AutofixTest, ReversedStrandsComeBackRootFirstWithoutAMesh) {
  const Strands good = testing::make_helix_strands(200, 20, 1);
  Strands bad = good;
  std::mt19937_64 rng(3);
  std::size_t flipped = 0;
  for (std::size_t s = 0; s < bad.num_strands(); ++s)
    if (rng() % 4 == 0) reverse_strand(bad, s), ++flipped;
  ASSERT_GT(flipped, 20u);
  AutofixReport rep;
  const Strands fixed = autofix(bad, {}, &rep);
  EXPECT_EQ(rep.reversed_strands, flipped);
  EXPECT_EQ(fixed, good);
  // A consistent file, either way round, is not touched... when root-first:
  EXPECT_EQ(autofix(good, {}, &rep), good);
  EXPECT_FALSE(rep.changed());
}

TEST(AutofixTest, MeshDecidesRootsForAnyMix) {
  // Strands growing straight out of the faces of a box head.
  const TriMesh head = testing::make_box_mesh(Vec3f(-1, -1, -1), Vec3f(1, 1, 1));
  MeshDistance md(head);
  Strands good;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(-0.9f, 0.9f);
  for (int s = 0; s < 60; ++s) {
    const int axis = s % 3;
    const float sign = (s / 3) % 2 ? 1.f : -1.f;
    Vec3f root(u(rng), u(rng), u(rng));
    root[axis] = sign;
    Vec3f dir = Vec3f::Zero();
    dir[axis] = sign;
    std::vector<Vec3f> pts;
    for (int k = 0; k < 10; ++k) pts.push_back(root + 0.3f * k * dir + Vec3f(0, 0.01f * k * k, 0));
    good.add_strand(pts);
  }
  Strands bad = good;
  for (std::size_t s = 0; s < bad.num_strands(); s += 2) reverse_strand(bad, s);  // half of them
  AutofixOptions opt;
  opt.scalp = &md;
  AutofixReport rep;
  EXPECT_EQ(autofix(bad, opt, &rep), good);
  EXPECT_EQ(rep.reversed_strands, 30u);
  opt.root_order = RootOrder::kKeep;
  EXPECT_EQ(autofix(bad, opt), bad);
}

TEST(AutofixTest, DropsNonFiniteAndDuplicatePointsAndShortStrands) {
  Strands s;
  const float nan = std::nanf(""), inf = INFINITY;
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 0, 0), Vec3f(nan, 0, 0), Vec3f(1, 0, 0), Vec3f(1, 0, 0),
                                  Vec3f(2, 0, 0)});
  s.add_strand(std::vector<Vec3f>{Vec3f(5, 5, 5), Vec3f(5, 5, 5)});      // collapses to one point
  s.add_strand(std::vector<Vec3f>{Vec3f(inf, 0, 0), Vec3f(0, nan, 0)});  // nothing left
  s.add_strand(std::vector<Vec3f>{Vec3f(0, 1, 0), Vec3f(0, 1.0005f, 0), Vec3f(0, 2, 0)});
  s.thickness = {0.1f, 0.2f, -0.3f, 0.4f, nan, 1, 1, 1, 1, 1, 1, 1};
  s.colors.assign(s.num_points(), Vec3f(0.5f, 2.f, -1.f));
  s.transparency = {1, 2};  // wrong size: dropped
  EXPECT_THROW(s.validate(), InvalidData);
  AutofixOptions opt;
  opt.root_order = RootOrder::kKeep;
  opt.epsilon = 0.001f;
  AutofixReport rep;
  const Strands out = autofix(s, opt, &rep);
  EXPECT_NO_THROW(out.validate({.allow_single_point = false}));
  EXPECT_EQ(rep.num_strands_in, 4u);
  EXPECT_EQ(rep.num_strands_out, 2u);
  EXPECT_EQ(rep.non_finite_points, 3u);
  EXPECT_EQ(rep.duplicate_points, 3u);  // (1,0,0) twice, (5,5,5) twice, (0,1.0005,0) within epsilon
  EXPECT_EQ(rep.short_strands_dropped, 1u);
  EXPECT_EQ(rep.empty_strands_dropped, 1u);
  EXPECT_EQ(rep.attribute_arrays_dropped, 1u);
  EXPECT_GT(rep.attribute_values_fixed, 0u);
  ASSERT_EQ(out.strand_size(0), 3u);
  EXPECT_EQ(out.strand(0)[2], Vec3f(2, 0, 0));
  EXPECT_EQ(out.thickness[0], 0.1f);
  EXPECT_EQ(out.thickness[1], 0.f);  // -0.3 clamped
  EXPECT_EQ(out.thickness[2], 0.f);  // NaN zeroed
  EXPECT_EQ(out.colors[0], Vec3f(0.5f, 1.f, 0.f));
  EXPECT_TRUE(out.transparency.empty());
  for (const Vec3f& p : out.points) EXPECT_TRUE(p.allFinite());

  opt.drop_short_strands = false;
  EXPECT_EQ(autofix(s, opt).num_strands(), 3u);
}

TEST(AutofixTest, BrokenOffsetsAndBadOptionsThrow) {
  Strands s = testing::make_helix_strands(3, 4);
  EXPECT_THROW(autofix(s, {.epsilon = -1}), InvalidArgument);
  EXPECT_THROW(autofix(s, {.epsilon = NAN}), InvalidArgument);
  s.offsets[1] = 100;
  EXPECT_THROW(autofix(s), InvalidData);
  s.offsets = {};
  EXPECT_THROW(autofix(s), InvalidData);
  EXPECT_EQ(autofix(Strands{}).num_strands(), 0u);
}

}  // namespace
}  // namespace hairfab

namespace hairfab {
namespace {

// Reverses about pct% of the strands (seeded); returns how many.
std::size_t reverse_some(Strands& s, int pct, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.num_strands(); ++i)
    if (int(rng() % 100) < pct) reverse_strand(s, i), ++n;
  return n;
}

std::size_t wrong_roots(const Strands& fixed, const Strands& good) {
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < good.num_strands(); ++i)
    wrong += !(fixed.strand(i)[0] == good.strand(i)[0]);
  return wrong;
}

TEST(AutofixTest, RealHairstylesAreLeftAloneAndRepaired) {
  const char* names[] = {"harolongo.data", "sintel.tfx", "ratboy_mohawk.tfx"};
  for (const char* name : names) HAIRFAB_REQUIRE_SHARED_DATA(name);
  for (const char* name : names) {
    const Strands good = io::read_strands(testing::shared_data(name));
    AutofixReport rep;
    EXPECT_EQ(autofix(good, {}, &rep), good) << name;
    EXPECT_EQ(rep.reversed_strands, 0u) << name;
    Strands bad = good;
    const std::size_t n = reverse_some(bad, 5, 7);
    EXPECT_LE(wrong_roots(autofix(bad), good), n / 10) << name;  // >= 90% restored
    Strands all = good;
    for (std::size_t i = 0; i < all.num_strands(); ++i) reverse_strand(all, i);
    EXPECT_EQ(autofix(all), good) << name;
  }
}

TEST(AutofixTest, RealHeadMeshRepairsHeavyMixes) {
  HAIRFAB_REQUIRE_SHARED_DATA("sintel.tfx");
  HAIRFAB_REQUIRE_SHARED_DATA("sintel_head.obj");
  const Strands good = io::read_strands(testing::shared_data("sintel.tfx"));
  const MeshDistance head(io::read_mesh(testing::shared_data("sintel_head.obj")));
  AutofixOptions opt;
  opt.scalp = &head;
  EXPECT_EQ(autofix(good, opt), good);
  Strands bad = good;
  const std::size_t n = reverse_some(bad, 30, 7);
  EXPECT_LE(wrong_roots(autofix(bad, opt), good), n / 50);  // >= 98% restored
}

}  // namespace
}  // namespace hairfab
