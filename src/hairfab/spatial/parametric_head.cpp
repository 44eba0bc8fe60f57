// ParametricHead: analytic head from smooth-unioned primitives.
//
// Distance functions: Quilez, "Distance functions" (iquilezles.org): the
// ellipsoid bound k0 (k0 - 1) / k1, the rounded cylinder, and the polynomial
// smooth minimum smin(a, b, k) = min(a, b) - h^2 k / 4, h = max(k - |a-b|, 0)/k.
// The ellipsoid term is not an exact distance (it is exact on the surface and
// of the right sign everywhere), which is why is_exact_distance() is false.
#include "hairfab/spatial/parametric_head.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "hairfab/util/check.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using V3 = Eigen::Vector3d;

// Shape at scale 1, cm (see the header).
const V3 kCraniumCentre(0.0, 1.5, -0.8);
const V3 kCraniumRadii(7.6, 9.0, 9.6);
const V3 kJawCentre(0.0, -3.6, 2.4);
const V3 kJawRadii(5.8, 6.9, 6.2);
constexpr double kNeckX = 0.0, kNeckZ = -1.6, kNeckRadius = 5.4;
constexpr double kNeckBottom = -16.0, kNeckTop = 0.0, kNeckRounding = 1.5;
constexpr double kBlendJaw = 3.0, kBlendNeck = 2.5;
const V3 kProjectionCentre(0.0, -1.0, -1.0);
constexpr double kPi = 3.14159265358979323846;
// Rejection tries per root before falling back to a scalp vertex.
constexpr int kMaxRootAttempts = 64;

double ellipsoid_sdf(const V3& p, const V3& centre, const V3& radii) {
  const V3 a = (p - centre).cwiseQuotient(radii);
  const V3 b = a.cwiseQuotient(radii);
  const double k0 = a.norm(), k1 = b.norm();
  if (k1 < 1e-300) return -radii.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

// Vertical cylinder about (x, z) from y_lo to y_hi, edges rounded by `rounding`.
double rounded_cylinder_sdf(const V3& p, double x, double z, double radius, double y_lo,
                            double y_hi, double rounding) {
  const double half = 0.5 * (y_hi - y_lo), mid = 0.5 * (y_hi + y_lo);
  const double rx = p.x() - x, rz = p.z() - z;
  const double dx = std::sqrt(rx * rx + rz * rz) - (radius - rounding);
  const double dy = std::abs(p.y() - mid) - (half - rounding);
  const double ox = std::max(dx, 0.0), oy = std::max(dy, 0.0);
  return std::min(std::max(dx, dy), 0.0) + std::sqrt(ox * ox + oy * oy) - rounding;
}

double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// The same functions with their (unnormalised) gradients.
struct Field {
  double d;
  V3 g;
};

Field ellipsoid_field(const V3& p, const V3& centre, const V3& radii) {
  const V3 a = (p - centre).cwiseQuotient(radii);
  const V3 b = a.cwiseQuotient(radii);
  const double k0 = a.norm(), k1 = b.norm();
  if (k1 < 1e-300 || k0 < 1e-300) return {-radii.minCoeff(), V3::UnitY()};
  const V3 grad_k0 = b / k0, grad_k1 = b.cwiseQuotient(radii).cwiseQuotient(radii) / k1;
  return {k0 * (k0 - 1.0) / k1,
          ((2 * k0 - 1) * k1 * grad_k0 - k0 * (k0 - 1) * grad_k1) / (k1 * k1)};
}

Field rounded_cylinder_field(const V3& p, double x, double z, double radius, double y_lo,
                             double y_hi, double rounding) {
  const double half = 0.5 * (y_hi - y_lo), mid = 0.5 * (y_hi + y_lo);
  const double rx = p.x() - x, rz = p.z() - z, rho = std::sqrt(rx * rx + rz * rz);
  const V3 radial = rho > 1e-300 ? V3(rx / rho, 0, rz / rho) : V3::UnitX();
  const V3 axial(0, p.y() >= mid ? 1.0 : -1.0, 0);
  const double dx = rho - (radius - rounding), dy = std::abs(p.y() - mid) - (half - rounding);
  if (dx > 0 || dy > 0) {
    const double ox = std::max(dx, 0.0), oy = std::max(dy, 0.0);
    const double len = std::sqrt(ox * ox + oy * oy);
    return {len - rounding, (ox * radial + oy * axial) / len};
  }
  return {std::max(dx, dy) - rounding, dx > dy ? radial : axial};
}

Field smooth_min_field(const Field& a, const Field& b, double k) {
  const bool a_first = a.d <= b.d;
  const Field& lo = a_first ? a : b;
  const Field& hi = a_first ? b : a;
  const double h = std::max(k - (hi.d - lo.d), 0.0) / k;
  // d/dlo (lo - h^2 k / 4) = 1 - h/2, d/dhi = h/2.
  return {lo.d - h * h * k * 0.25, (1 - 0.5 * h) * lo.g + 0.5 * h * hi.g};
}

// Geodesic icosphere: unit directions and outward faces, each icosahedron
// edge split into n segments. Edge vertices are shared by construction (one
// id per (edge, step)), so the result is exactly closed.
void icosphere(int n, std::vector<V3>& dirs, std::vector<Face>& faces) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const V3 base[12] = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  static const int kFaces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  dirs.clear();
  faces.clear();
  for (const V3& b : base) dirs.push_back(b.normalized());
  std::map<std::pair<int, int>, std::uint32_t> edge_base;  // (lo, hi) -> id of step 1 from lo
  auto edge_point = [&](int u, int v, int step) -> std::uint32_t {
    const int lo = std::min(u, v), hi = std::max(u, v);
    const int s = u == lo ? step : n - step;  // steps from lo
    auto [it, inserted] = edge_base.try_emplace({lo, hi}, static_cast<std::uint32_t>(dirs.size()));
    if (inserted)
      for (int k = 1; k < n; ++k)
        dirs.push_back((base[lo] + (base[hi] - base[lo]) * (double(k) / n)).normalized());
    return it->second + static_cast<std::uint32_t>(s - 1);
  };
  std::vector<std::uint32_t> grid;
  for (const auto& f : kFaces) {
    const int a = f[0], b = f[1], c = f[2];
    // grid point (i, j) = a + i/n (b - a) + j/n (c - a), i + j <= n
    grid.assign(static_cast<std::size_t>((n + 1) * (n + 1)), 0);
    auto at = [&](int i, int j) -> std::uint32_t& { return grid[i * (n + 1) + j]; };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        std::uint32_t id;
        if (i == 0 && j == 0)
          id = a;
        else if (i == n)
          id = b;
        else if (j == n)
          id = c;
        else if (j == 0)
          id = edge_point(a, b, i);
        else if (i == 0)
          id = edge_point(a, c, j);
        else if (i + j == n)
          id = edge_point(b, c, j);
        else {
          id = static_cast<std::uint32_t>(dirs.size());
          dirs.push_back((base[a] + (base[b] - base[a]) * (double(i) / n) +
                          (base[c] - base[a]) * (double(j) / n))
                             .normalized());
        }
        at(i, j) = id;
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        faces.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j < n - 1) faces.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
}

}  // namespace

Vec3f push_outside(const HeadModel& head, const Vec3f& p) {
  if (head.signed_distance(p) >= 0) return p;
  const Vec3f n = head.gradient(p);
  float step = 1e-4f * std::max(1.f, p.cwiseAbs().maxCoeff());
  for (int k = 0; k < 16; ++k, step *= 2) {
    const Vec3f q = p + step * n;
    if (head.signed_distance(q) >= 0) return q;
  }
  return p;
}

Vec2f scalp_uv(const Vec3f& direction) {
  const double y = std::clamp(static_cast<double>(direction.y()), -1.0, 1.0);
  const double rho = std::acos(y) / kPi;  // 0 at the crown, 1 at the bottom pole
  const double h =
      std::hypot(static_cast<double>(direction.x()), static_cast<double>(direction.z()));
  if (h < 1e-12) return Vec2f(0.5f, y > 0 ? 0.5f : 1.f);
  return Vec2f(static_cast<float>(0.5 + 0.5 * rho * direction.x() / h),
               static_cast<float>(0.5 + 0.5 * rho * direction.z() / h));
}

// --- TriangleAreaSampler ------------------------------------------------------

TriangleAreaSampler::TriangleAreaSampler(std::span<const Vec3f> positions,
                                         std::span<const Face> faces,
                                         std::span<const std::uint32_t> selected) {
  // Order the faces along a Morton (Z-order) curve of their centroids, so
  // that consecutive strata of the area CDF are neighbours on the surface
  // and the 1D stratification spreads samples evenly in 2D.
  std::vector<std::array<Vec3f, 3>> corners;
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (std::uint32_t f : selected) {
    HAIRFAB_CHECK(f < faces.size());
    std::array<Vec3f, 3> c;
    for (int k = 0; k < 3; ++k) {
      HAIRFAB_CHECK(faces[f][k] < positions.size());
      c[k] = positions[faces[f][k]];
    }
    const Vec3f centroid = (c[0] + c[1] + c[2]) / 3.f;
    lo = lo.cwiseMin(centroid);
    hi = hi.cwiseMax(centroid);
    corners.push_back(c);
  }
  const Vec3f extent = (hi - lo).cwiseMax(Vec3f::Constant(1e-30f));
  auto spread = [](std::uint64_t x) {  // 10 bits -> every third bit
    std::uint64_t r = 0;
    for (int b = 0; b < 10; ++b) r |= ((x >> b) & 1u) << (3 * b);
    return r;
  };
  std::vector<std::pair<std::uint64_t, std::size_t>> order;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Vec3f q =
        (((corners[k][0] + corners[k][1] + corners[k][2]) / 3.f - lo).cwiseQuotient(extent) *
         1023.f)
            .cwiseMax(0.f)
            .cwiseMin(1023.f);
    const std::uint64_t code = spread(static_cast<std::uint64_t>(q.x())) |
                               spread(static_cast<std::uint64_t>(q.y())) << 1 |
                               spread(static_cast<std::uint64_t>(q.z())) << 2;
    order.emplace_back(code, k);
  }
  std::sort(order.begin(), order.end());  // ties broken by position in `selected`
  double total = 0;
  for (const auto& [code, k] : order) {
    const auto& c = corners[k];
    const double area =
        0.5 * (c[1] - c[0]).cast<double>().cross((c[2] - c[0]).cast<double>()).norm();
    if (!(area > 0) || !std::isfinite(area)) continue;
    total += area;
    corners_.push_back(c);
    selected_.push_back(selected[k]);
    cdf_.push_back(total);
  }
}

TriangleAreaSampler::Sample TriangleAreaSampler::at(double position, Rng& rng) const {
  HAIRFAB_CHECK(!empty());
  const double target = std::clamp(position, 0.0, 1.0) * total_area();
  std::size_t k =
      static_cast<std::size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), target) - cdf_.begin());
  k = std::min(k, cdf_.size() - 1);
  // Uniform point in the triangle (square-root parameterization, Osada et
  // al., "Shape distributions", 2002).
  const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
  const float wa = static_cast<float>(1.0 - r1), wb = static_cast<float>(r1 * (1.0 - r2)),
              wc = static_cast<float>(r1 * r2);
  const auto& c = corners_[k];
  Sample s;
  s.face = selected_[k];
  s.barycentric = Vec3f(wa, wb, wc);
  s.point = wa * c[0] + wb * c[1] + wc * c[2];
  return s;
}

TriangleAreaSampler::Sample TriangleAreaSampler::stratified(std::size_t i, std::size_t n,
                                                            Rng& rng) const {
  const double u =
      (static_cast<double>(i) + rng.uniform()) / static_cast<double>(std::max<std::size_t>(n, 1));
  return at(u, rng);
}

TriangleAreaSampler::Sample TriangleAreaSampler::uniform(Rng& rng) const {
  return at(rng.uniform(), rng);
}

// --- ParametricHead -----------------------------------------------------------

void ParametricHeadOptions::validate() const { validate_fields(*this, "parametric_head"); }

ParametricHead::ParametricHead(const ParametricHeadOptions& options) : options_(options) {
  options_.validate();
  centre_ = kProjectionCentre * options_.scale;
  HAIRFAB_CHECK(sdf(centre_) < 0);

  // Sampling mesh: an icosphere on the surface; candidate faces have a
  // vertex in the scalp (roots are then accepted by in_scalp exactly).
  std::vector<V3> dirs;
  icosphere(options_.sampling_resolution, dirs, sample_faces_);
  sample_positions_.resize(dirs.size());
  sample_vertex_in_scalp_.resize(dirs.size());
  parallel_for(0, dirs.size(), [&](std::size_t v) {
    const V3 p = surface_along(dirs[v]);
    sample_positions_[v] = p.cast<float>();
    sample_vertex_in_scalp_[v] = in_scalp(sample_positions_[v]) ? 1 : 0;
  });
  std::vector<std::uint32_t> candidates;
  for (std::size_t f = 0; f < sample_faces_.size(); ++f) {
    const Face& t = sample_faces_[f];
    if (sample_vertex_in_scalp_[t[0]] || sample_vertex_in_scalp_[t[1]] ||
        sample_vertex_in_scalp_[t[2]])
      candidates.push_back(static_cast<std::uint32_t>(f));
    const Vec3f a = sample_positions_[t[0]], b = sample_positions_[t[1]],
                c = sample_positions_[t[2]];
    if (in_scalp((a + b + c) / 3.f))
      scalp_area_ += 0.5 * (b - a).cast<double>().cross((c - a).cast<double>()).norm();
  }
  sampler_ = TriangleAreaSampler(sample_positions_, sample_faces_, candidates);
  if (sampler_.empty())
    throw InvalidArgument("hairline_front_deg",
                          "the hairline leaves no scalp (lower the hairline elevations)");
}

double ParametricHead::sdf(const V3& p) const {
  const double s = options_.scale;
  double d = smooth_min(ellipsoid_sdf(p, kCraniumCentre * s, kCraniumRadii * s),
                        ellipsoid_sdf(p, kJawCentre * s, kJawRadii * s), kBlendJaw * s);
  if (options_.neck)
    d = smooth_min(d,
                   rounded_cylinder_sdf(p, kNeckX * s, kNeckZ * s, kNeckRadius * s, kNeckBottom * s,
                                        kNeckTop * s, kNeckRounding * s),
                   kBlendNeck * s);
  return d;
}

V3 ParametricHead::sdf_gradient(const V3& p) const {
  const double s = options_.scale;
  Field f = smooth_min_field(ellipsoid_field(p, kCraniumCentre * s, kCraniumRadii * s),
                             ellipsoid_field(p, kJawCentre * s, kJawRadii * s), kBlendJaw * s);
  if (options_.neck)
    f = smooth_min_field(f,
                         rounded_cylinder_field(p, kNeckX * s, kNeckZ * s, kNeckRadius * s,
                                                kNeckBottom * s, kNeckTop * s, kNeckRounding * s),
                         kBlendNeck * s);
  const double len = f.g.norm();
  if (!(len > 1e-12)) return V3::UnitY();
  return f.g / len;
}

float ParametricHead::signed_distance(const Vec3f& p) const {
  return static_cast<float>(sdf(p.cast<double>()));
}

Vec3f ParametricHead::gradient(const Vec3f& p) const {
  return sdf_gradient(p.cast<double>()).cast<float>();
}

float ParametricHead::signed_distance(const Vec3f& p, Vec3f& gradient_out) const {
  const V3 q = p.cast<double>();
  gradient_out = sdf_gradient(q).cast<float>();
  return static_cast<float>(sdf(q));
}

V3 ParametricHead::surface_along(const V3& direction) const {
  // Root of f(r) = sdf(centre + r d) on a bracket [lo, hi] with f(lo) < 0 <
  // f(hi), by the Illinois variant of regula falsi (superlinear, never
  // leaves the bracket).
  const V3 d = direction.normalized();
  auto f = [&](double r) { return sdf(centre_ + r * d); };
  double a = 0, fa = f(a);
  double b = 12.0 * options_.scale, fb = f(b);
  for (int k = 0; k < 60 && fb <= 0; ++k) {
    a = b;
    fa = fb;
    b *= 1.5;
    fb = f(b);
  }
  HAIRFAB_CHECK(fa <= 0 && fb > 0);
  const double tol_x = 1e-10 * options_.scale, tol_f = 1e-9 * options_.scale;
  double c = a;
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    c = (a * fb - b * fa) / (fb - fa);
    const double fc = f(c);
    if (std::abs(fc) < tol_f || b - a < tol_x) break;
    if (fc > 0) {
      b = c;
      fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    } else {
      a = c;
      fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    }
  }
  return centre_ + c * d;
}

Vec3f ParametricHead::project_to_surface(const Vec3f& p) const {
  V3 d = p.cast<double>() - centre_;
  if (!(d.norm() > 1e-12)) d = V3::UnitY();
  return surface_along(d).cast<float>();
}

V3 ParametricHead::cranium_direction(const V3& p) const {
  const double s = options_.scale;
  V3 q = (p - kCraniumCentre * s).cwiseQuotient(kCraniumRadii * s);
  const double len = q.norm();
  return len > 1e-12 ? V3(q / len) : V3::UnitY();
}

double ParametricHead::hairline_elevation(double azimuth) const {
  const double deg = kPi / 180.0;
  const double front = options_.hairline_front_deg * deg, side = options_.hairline_side_deg * deg,
               back = options_.hairline_back_deg * deg;
  const double c = std::cos(azimuth);
  return side + 0.5 * (front - back) * c + (0.5 * (front + back) - side) * c * c;
}

bool ParametricHead::in_scalp(const Vec3f& p) const {
  const V3 q = cranium_direction(p.cast<double>());
  const double elevation = std::asin(std::clamp(q.y(), -1.0, 1.0));
  return elevation >= hairline_elevation(std::atan2(q.x(), q.z()));
}

Vec2f ParametricHead::uv(const Vec3f& p) const {
  return scalp_uv(cranium_direction(p.cast<double>()).cast<float>());
}

std::vector<ScalpSample> ParametricHead::sample_scalp(std::size_t count, std::uint64_t seed) const {
  std::vector<ScalpSample> out(count);
  parallel_for(
      0, count,
      [&](std::size_t i) {
        Rng rng = Rng::for_item(seed, i);
        Vec3f p = Vec3f::Zero();
        bool found = false;
        std::uint32_t face = 0;
        for (int attempt = 0; attempt < kMaxRootAttempts && !found; ++attempt) {
          // The first try keeps the stratum; retries (outside the hairline on a
          // boundary face) draw anywhere, which keeps the density uniform.
          const auto s = attempt == 0 ? sampler_.stratified(i, count, rng) : sampler_.uniform(rng);
          face = s.face;
          p = push_outside(*this, project_to_surface(s.point));
          found = in_scalp(p);
        }
        if (!found) {
          // Every candidate face has a scalp vertex, which lies on the surface.
          for (std::uint32_t v : sample_faces_[face])
            if (sample_vertex_in_scalp_[v]) p = push_outside(*this, sample_positions_[v]);
        }
        ScalpSample& r = out[i];
        r.position = p;
        r.normal = gradient(p);
        r.uv = uv(p);
      },
      256);
  return out;
}

TriMesh ParametricHead::mesh(int resolution) const {
  if (resolution < 1 || resolution > 512)
    throw InvalidArgument("resolution", "must be in [1, 512], got " + std::to_string(resolution));
  std::vector<V3> dirs;
  TriMesh m;
  icosphere(resolution, dirs, m.faces);
  m.positions.resize(dirs.size());
  m.normals.resize(dirs.size());
  NamedScalars scalp{"scalp", std::vector<float>(dirs.size())};
  parallel_for(
      0, dirs.size(),
      [&](std::size_t v) {
        const V3 p = surface_along(dirs[v]);
        m.positions[v] = p.cast<float>();
        m.normals[v] = sdf_gradient(p).cast<float>();
        scalp.values[v] = in_scalp(m.positions[v]) ? 1.f : 0.f;
      },
      256);
  m.scalars.push_back(std::move(scalp));
  m.unit = LengthUnit::kCentimeter;
  return m;
}

}  // namespace hairfab
