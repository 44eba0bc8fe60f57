#include "hairfab/spatial/triangle_bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <vector>

#include "hairfab/testing/testing.h"
#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

struct Boxes {
  std::vector<Vec3f> lo, hi;
};

Boxes random_boxes(std::uint64_t seed, std::size_t n, float size) {
  Rng rng(seed);
  Boxes b;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f c, e;
    for (int a = 0; a < 3; ++a) {
      c[a] = float(rng.uniform(0, 10));
      e[a] = float(rng.uniform(0, size));
    }
    b.lo.push_back(c - e);
    b.hi.push_back(c + e);
  }
  return b;
}

bool overlaps(const Vec3f& alo, const Vec3f& ahi, const Vec3f& blo, const Vec3f& bhi) {
  return (alo.array() <= bhi.array()).all() && (blo.array() <= ahi.array()).all();
}

// Every node's box holds its children's (leaves: their items'), the leaves
// partition the items, leaves are at most max_leaf long, and the depth stays
// within kMaxDepth.
void expect_valid_tree(const TriangleBvh& bvh, const Boxes& b, std::uint32_t max_leaf) {
  const auto& nodes = bvh.nodes();
  ASSERT_FALSE(nodes.empty());
  std::vector<int> seen(b.lo.size(), 0);
  int deepest = 0;
  std::function<void(std::uint32_t, int)> visit = [&](std::uint32_t id, int depth) {
    deepest = std::max(deepest, depth);
    const TriangleBvh::Node& n = nodes[id];
    if (n.count > 0) {
      EXPECT_LE(n.count, max_leaf);
      for (std::uint32_t s = n.first; s < n.first + n.count; ++s) {
        const std::uint32_t item = bvh.order()[s];
        ++seen[item];
        EXPECT_TRUE((n.lo.array() <= b.lo[item].array()).all());
        EXPECT_TRUE((b.hi[item].array() <= n.hi.array()).all());
      }
      return;
    }
    for (const std::uint32_t child : {id + 1, n.first}) {
      ASSERT_LT(child, nodes.size());
      EXPECT_TRUE((n.lo.array() <= nodes[child].lo.array()).all());
      EXPECT_TRUE((nodes[child].hi.array() <= n.hi.array()).all());
      visit(child, depth + 1);
    }
  };
  visit(0, 0);
  EXPECT_LE(deepest, TriangleBvh::kMaxDepth);
  for (const int s : seen) EXPECT_EQ(s, 1);
}

TEST(TriangleBvh, OverlapQueriesEqualBruteForce) {
  for (const std::size_t n :
       {std::size_t(1), std::size_t(7), std::size_t(500), std::size_t(5000)}) {
    const Boxes b = random_boxes(n, n, 0.5f);
    for (const int leaf : {1, 4, 8}) {
      const TriangleBvh bvh(b.lo, b.hi, leaf);
      expect_valid_tree(bvh, b, std::uint32_t(leaf));
      const Boxes queries = random_boxes(n + 1, 200, 1.5f);
      for (std::size_t q = 0; q < queries.lo.size(); ++q) {
        std::vector<std::uint32_t> got, want;
        bvh.overlapping(queries.lo[q], queries.hi[q], [&](std::uint32_t i) { got.push_back(i); });
        for (std::uint32_t i = 0; i < n; ++i)
          if (overlaps(b.lo[i], b.hi[i], queries.lo[q], queries.hi[q])) want.push_back(i);
        std::sort(got.begin(), got.end());
        EXPECT_EQ(got, want) << "n " << n << ", leaf " << leaf << ", query " << q;
      }
    }
  }
}

TEST(TriangleBvh, TouchingBoxesOverlap) {
  // Closed boxes: sharing a face, an edge or a corner is an overlap.
  const Boxes b{{Vec3f(0, 0, 0)}, {Vec3f(1, 1, 1)}};
  const TriangleBvh bvh(b.lo, b.hi);
  for (const Vec3f& lo : {Vec3f(1, 0, 0), Vec3f(1, 1, 0), Vec3f(1, 1, 1)}) {
    int hits = 0;
    bvh.overlapping(lo, lo + Vec3f::Ones(), [&](std::uint32_t) { ++hits; });
    EXPECT_EQ(hits, 1);
  }
  int hits = 0;
  bvh.overlapping(Vec3f(std::nextafter(1.f, 2.f), 0, 0), Vec3f(2, 1, 1),
                  [&](std::uint32_t) { ++hits; });
  EXPECT_EQ(hits, 0);
}

TEST(TriangleBvh, CoincidentBoxesKeepTheDepthBounded) {
  // All centroids equal: no SAH plane separates them; median splits do.
  Boxes b;
  for (int i = 0; i < 20000; ++i) {
    b.lo.push_back(Vec3f(0, 0, 0));
    b.hi.push_back(Vec3f(1, 1, 1));
  }
  const TriangleBvh bvh(b.lo, b.hi, 2);
  expect_valid_tree(bvh, b, 2);
  int hits = 0;
  bvh.overlapping(Vec3f(0.5f, 0.5f, 0.5f), Vec3f(0.5f, 0.5f, 0.5f), [&](std::uint32_t) { ++hits; });
  EXPECT_EQ(hits, 20000);
}

TEST(TriangleBvh, OverTrianglesAndEmpty) {
  const TriMesh m = testing::make_icosphere(1.f, 3);
  const TriangleBvh bvh(m.positions, m.faces);
  ASSERT_EQ(bvh.size(), m.num_faces());
  // A point query on a vertex finds exactly the faces around it.
  std::vector<std::uint32_t> got, want;
  bvh.overlapping(m.positions[0], m.positions[0], [&](std::uint32_t f) { got.push_back(f); });
  for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
    const Face& t = m.faces[f];
    const Vec3f lo = m.positions[t[0]].cwiseMin(m.positions[t[1]]).cwiseMin(m.positions[t[2]]);
    const Vec3f hi = m.positions[t[0]].cwiseMax(m.positions[t[1]]).cwiseMax(m.positions[t[2]]);
    if (overlaps(lo, hi, m.positions[0], m.positions[0])) want.push_back(f);
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want);
  EXPECT_GE(got.size(), 5u);  // at least the faces around vertex 0

  const TriangleBvh empty(std::vector<Vec3f>{}, std::vector<Vec3f>{});
  EXPECT_TRUE(empty.nodes().empty());
  int hits = 0;
  empty.overlapping(Vec3f::Zero(), Vec3f::Ones(), [&](std::uint32_t) { ++hits; });
  EXPECT_EQ(hits, 0);
  EXPECT_THROW(TriangleBvh(std::vector<Vec3f>(2), std::vector<Vec3f>(3)), InvalidArgument);
  EXPECT_THROW(TriangleBvh(m.positions, m.faces, 0), InvalidArgument);
  EXPECT_THROW(TriangleBvh(m.positions, m.faces, 65), InvalidArgument);
}

}  // namespace
}  // namespace hairfab
