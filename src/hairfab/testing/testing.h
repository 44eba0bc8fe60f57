// Test helpers shared by every module's tests: procedural fixtures built in
// code (COLMAP's SynthesizeDataset habit), the real-data folder, temporary
// folders and parser mutation drivers.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/error.h"

#ifndef HAIRFAB_SHARED_DATA
#define HAIRFAB_SHARED_DATA "../shared/data/hair"
#endif

namespace hairfab::testing {

// Path of a file in ../shared/data/hair (may not exist).
inline std::filesystem::path shared_data(const std::string& name) {
  return std::filesystem::path(HAIRFAB_SHARED_DATA) / name;
}

// Skips the current test when a real data file is absent.
#define HAIRFAB_REQUIRE_SHARED_DATA(name)                                     \
  do {                                                                        \
    if (!std::filesystem::exists(::hairfab::testing::shared_data(name)))      \
      GTEST_SKIP() << "real data file " << (name) << " not found in "         \
                   << HAIRFAB_SHARED_DATA;                                    \
  } while (0)

// A fresh, empty folder removed when the object dies.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("hairfab_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// num_strands helical strands of points_per_strand points each (varying
// when vary_counts), rooted on a unit sphere, with thickness and colors
// filled. Deterministic for a seed.
inline Strands make_helix_strands(std::size_t num_strands, std::size_t points_per_strand,
                                  std::uint64_t seed = 1, bool vary_counts = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Strands s;
  s.unit = LengthUnit::kCentimeter;
  for (std::size_t i = 0; i < num_strands; ++i) {
    std::size_t n = points_per_strand;
    if (vary_counts) n = 2 + static_cast<std::size_t>(u(rng) * points_per_strand);
    float theta = 2.f * float(M_PI) * u(rng), phi = 0.5f * float(M_PI) * u(rng);
    Vec3f root(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta));
    std::vector<Vec3f> pts;
    for (std::size_t k = 0; k < n; ++k) {
      float t = static_cast<float>(k) / static_cast<float>(std::max<std::size_t>(n - 1, 1));
      pts.push_back(root * (1.f + 0.2f * t) +
                    Vec3f(0.05f * std::cos(12.f * t), -2.f * t, 0.05f * std::sin(12.f * t)));
      s.thickness.push_back(0.01f * (1.f - 0.5f * t));
      s.colors.push_back(Vec3f(u(rng), u(rng), u(rng)));
    }
    s.add_strand(pts);
  }
  return s;
}

// Axis-aligned closed box mesh [lo, hi]^3 with outward faces (12 triangles).
inline TriMesh make_box_mesh(const Vec3f& lo, const Vec3f& hi) {
  TriMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                             i & 4 ? hi.z() : lo.z());
  m.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Splits every face of a mesh whose vertices lie on the unit sphere into
// four, `levels` times, pushing the new edge midpoints onto the sphere
// (8 or 20 x 4^levels faces from an octahedron or icosahedron). Keeps the
// faces' orientation.
inline void subdivide_on_unit_sphere(TriMesh& m, int levels) {
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const auto id = static_cast<std::uint32_t>(m.positions.size());
      m.positions.push_back((m.positions[a] + m.positions[b]).normalized());
      mid.emplace(key, id);
      return id;
    };
    std::vector<Face> next;
    next.reserve(4 * m.faces.size());
    for (const Face& f : m.faces) {
      const std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]),
                          ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({ab, f[1], bc});
      next.push_back({ca, bc, f[2]});
      next.push_back({ab, bc, ca});
    }
    m.faces = std::move(next);
  }
}

// Icosphere of the given radius: an icosahedron subdivided `levels` times,
// vertices pushed onto the sphere. Closed, outward-oriented.
inline TriMesh make_icosphere(float radius, int levels) {
  TriMesh m;
  const float t = (1.f + std::sqrt(5.f)) / 2.f;
  for (const Vec3f& v : {Vec3f(-1, t, 0), Vec3f(1, t, 0), Vec3f(-1, -t, 0), Vec3f(1, -t, 0),
                         Vec3f(0, -1, t), Vec3f(0, 1, t), Vec3f(0, -1, -t), Vec3f(0, 1, -t),
                         Vec3f(t, 0, -1), Vec3f(t, 0, 1), Vec3f(-t, 0, -1), Vec3f(-t, 0, 1)})
    m.positions.push_back(v.normalized());
  m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  subdivide_on_unit_sphere(m, levels);
  for (auto& p : m.positions) p *= radius;
  return m;
}

// How make_grid_mesh splits each cell into two triangles. With the cell's
// corners a = (i, j), b = (i + 1, j), c = (i, j + 1), d = (i + 1, j + 1):
enum class GridDiagonals {
  kMain,                // every cell along a-d: {a, b, d}, {a, d, c}
  kAnti,                // every cell along b-c: {a, b, c}, {b, d, c}
  kAlternateMainFirst,  // a-d where i + j is even, b-c where odd
  kAlternateAntiFirst,  // b-c where i + j is even, a-d where odd
};

// A flat grid of nx x ny cells, (nx + 1) x (ny + 1) vertices, in z = 0:
// vertex (i, j) has index j * (nx + 1) + i and sits at (spacing i,
// spacing j, 0), moved by up to `jitter` (absolute, uniform, every vertex,
// boundary included) on x and y. The jitter is std::mt19937(seed) with
// uniform_real_distribution(-jitter, jitter), drawn vertex by vertex in
// index order, y before x (what the tests' former emplace_back(x + u(rng),
// y + u(rng), 0) gave under GCC); none is drawn when jitter is 0. Faces are
// counter-clockwise seen from +z; normals are +z.
inline TriMesh make_grid_mesh(int nx, int ny, float spacing = 1.f, float jitter = 0.f, unsigned seed = 7,
                              GridDiagonals diagonals = GridDiagonals::kMain) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-jitter, jitter);
  TriMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      float dy = 0.f, dx = 0.f;
      if (jitter != 0.f) {
        dy = u(rng);
        dx = u(rng);
      }
      m.positions.emplace_back(float(i) * spacing + dx, float(j) * spacing + dy, 0.f);
    }
  const auto id = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i, j + 1), d = id(i + 1, j + 1);
      bool along_ad = diagonals == GridDiagonals::kMain;
      if (diagonals == GridDiagonals::kAlternateMainFirst) along_ad = (i + j) % 2 == 0;
      if (diagonals == GridDiagonals::kAlternateAntiFirst) along_ad = (i + j) % 2 != 0;
      if (along_ad) {
        m.faces.push_back({a, b, d});
        m.faces.push_back({a, d, c});
      } else {
        m.faces.push_back({a, b, c});
        m.faces.push_back({b, d, c});
      }
    }
  m.normals.assign(m.positions.size(), Vec3f(0, 0, 1));
  return m;
}

// The mesh with every vertex p moved to rotation * p + offset; normals,
// when it has them, recomputed (compute_vertex_normals).
inline TriMesh transformed(TriMesh m, const Eigen::Matrix3f& rotation, const Vec3f& offset) {
  for (Vec3f& p : m.positions) p = rotation * p + offset;
  if (!m.normals.empty()) m.compute_vertex_normals();
  return m;
}

// An n x n vertex grid in z = 0 of side `size`, centred on the origin
// (make_grid_mesh's main diagonals), faces counter-clockwise from +z.
inline TriMesh make_centred_grid_mesh(int n, float size) {
  return transformed(make_grid_mesh(n - 1, n - 1, size / float(n - 1)), Eigen::Matrix3f::Identity(),
                     Vec3f(-size / 2, -size / 2, 0.f));
}

// Open cylinder of `radius` about z from z_lo to z_hi: bands + 1 rings of
// `around` vertices, vertex (s, r) (index r * around + s) at angle
// 2 pi s / around and z = z_lo + (z_hi - z_lo) r / bands; two triangles per
// quad, {(s, r), (s + 1, r), (s + 1, r + 1)} and {(s, r), (s + 1, r + 1),
// (s, r + 1)}, facing outward. Normals computed.
inline TriMesh make_cylinder_mesh(float radius, float z_lo, float z_hi, int around, int bands) {
  TriMesh m;
  for (int r = 0; r <= bands; ++r)
    for (int s = 0; s < around; ++s) {
      const float a = 2.f * float(M_PI) * float(s) / float(around);
      m.positions.emplace_back(radius * std::cos(a), radius * std::sin(a),
                               z_lo + (z_hi - z_lo) * (float(r) / float(bands)));
    }
  const auto id = [&](int s, int r) { return std::uint32_t(r * around + s % around); };
  for (int r = 0; r < bands; ++r)
    for (int s = 0; s < around; ++s) {
      m.faces.push_back({id(s, r), id(s + 1, r), id(s + 1, r + 1)});
      m.faces.push_back({id(s, r), id(s + 1, r + 1), id(s, r + 1)});
    }
  m.compute_vertex_normals();
  return m;
}

// Runs parse on every prefix of bytes (truncation at every position). Each
// call must either succeed or throw hairfab::Error; anything else (another
// exception type, a crash under ASan) fails the test.
inline void expect_truncations_are_safe(
    std::span<const char> bytes, const std::function<void(std::span<const char>)>& parse,
    std::size_t step = 1) {
  for (std::size_t n = 0; n < bytes.size(); n += step) {
    try {
      parse(bytes.first(n));
    } catch (const hairfab::Error&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "truncation at " << n << " threw a non-hairfab exception: " << e.what();
      return;
    }
  }
}

// Flips `flips_per_trial` random bits, `trials` times; same contract.
inline void expect_bit_flips_are_safe(std::span<const char> bytes,
                                      const std::function<void(std::span<const char>)>& parse,
                                      int trials = 500, int flips_per_trial = 4,
                                      std::uint64_t seed = 7) {
  std::mt19937_64 rng(seed);
  std::vector<char> copy(bytes.begin(), bytes.end());
  if (copy.empty()) return;
  for (int t = 0; t < trials; ++t) {
    std::vector<char> m = copy;
    for (int f = 0; f < flips_per_trial; ++f) {
      std::size_t byte = rng() % m.size();
      m[byte] = static_cast<char>(m[byte] ^ (1 << (rng() % 8)));
    }
    try {
      parse(m);
    } catch (const hairfab::Error&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "bit-flip trial " << t << " threw a non-hairfab exception: " << e.what();
      return;
    }
  }
}

// Byte-level helpers for hand-made binary fixtures.
inline std::span<const char> as_span(const std::string& s) { return {s.data(), s.size()}; }
template <typename T>
void put(std::string& bytes, std::size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof(T));
}

// Runs parse on bytes, which must throw an IoError whose message names
// `source`, a byte offset and contains `needle`; returns it.
inline IoError expect_binary_io_error(const std::function<void(std::span<const char>)>& parse,
                                      const std::string& bytes, const std::string& source,
                                      const std::string& needle) {
  try {
    parse(as_span(bytes));
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(source), std::string::npos) << what;
    EXPECT_NE(what.find("byte"), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_TRUE(e.where().byte_offset.has_value());
    return e;
  }
  ADD_FAILURE() << "no IoError for a case expecting '" << needle << "'";
  return IoError(source, "none");
}

// Runs f, which must throw an IoError whose message contains `part`.
template <typename F>
void expect_io_error(F&& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error, expected: " << part;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

// Point-for-point comparison of strand geometry within tol (absolute).
inline ::testing::AssertionResult strands_match(const Strands& a, const Strands& b, float tol) {
  if (a.num_strands() != b.num_strands())
    return ::testing::AssertionFailure()
           << "strand counts differ: " << a.num_strands() << " vs " << b.num_strands();
  for (std::size_t s = 0; s < a.num_strands(); ++s) {
    if (a.strand_size(s) != b.strand_size(s))
      return ::testing::AssertionFailure() << "strand " << s << " has " << a.strand_size(s)
                                           << " vs " << b.strand_size(s) << " points";
    for (std::size_t k = 0; k < a.strand_size(s); ++k) {
      float d = (a.strand(s)[k] - b.strand(s)[k]).cwiseAbs().maxCoeff();
      if (!(d <= tol))
        return ::testing::AssertionFailure() << "strand " << s << " point " << k << " differs by "
                                             << d << " (tol " << tol << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace hairfab::testing
