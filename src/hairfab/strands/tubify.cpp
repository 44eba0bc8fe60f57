#include "hairfab/strands/tubify.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// Unit tangent per point: bisector of the adjacent segment directions;
// zero-length segments borrow the nearest valid direction.
std::vector<Vec3d> point_tangents(std::span<const Vec3f> pts) {
  const std::size_t n = pts.size();
  std::vector<Vec3d> seg(n - 1, Vec3d::Zero());
  std::vector<char> valid(n - 1, 0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3d d = (pts[i + 1] - pts[i]).cast<double>();
    const double len = d.norm();
    if (len > 0) seg[i] = d / len, valid[i] = 1;
  }
  // Fill invalid directions from the previous valid one, then from the next.
  Vec3d last = Vec3d::Zero();
  bool have = false;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (valid[i])
      last = seg[i], have = true;
    else if (have)
      seg[i] = last;
  }
  have = false;
  for (std::size_t i = n - 1; i-- > 0;) {
    if (valid[i])
      last = seg[i], have = true;
    else if (seg[i].isZero() && have)
      seg[i] = last;
  }
  for (auto& d : seg)
    if (d.isZero()) d = Vec3d::UnitZ();  // all points coincide
  std::vector<Vec3d> t(n);
  t[0] = seg[0];
  t[n - 1] = seg[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec3d b = seg[i - 1] + seg[i];
    const double len = b.norm();
    t[i] = len > 1e-6 ? Vec3d(b / len) : seg[i - 1];  // a hairpin keeps the incoming direction
  }
  return t;
}

Vec3d any_perpendicular(const Vec3d& t) {
  int axis;
  t.cwiseAbs().minCoeff(&axis);
  const Vec3d a = Vec3d::Unit(axis);
  return (a - t * t.dot(a)).normalized();
}

}  // namespace

void TubifyOptions::validate() const {
  validate_fields(*this, "tubify");
}

double tubify_auto_radius(const Strands& strands) {
  Vec3d lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3f& p : strands.points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  return (hi.array() >= lo.array()).all() ? kTubifyAutoRadiusFraction * (hi - lo).norm() : 0.0;
}

TriMesh tubify(const Strands& strands, const TubifyOptions& opt) {
  opt.validate();
  const bool use_thickness =
      !opt.radius && strands.thickness.size() == strands.num_points() && !strands.thickness.empty();
  const double radius = opt.radius      ? double(*opt.radius)
                        : use_thickness ? 0.0
                                        : tubify_auto_radius(strands);
  const std::size_t ns = strands.num_strands(), k = static_cast<std::size_t>(opt.sides);
  const bool colors = opt.colors && strands.colors.size() == strands.num_points();

  // Strand -> first vertex / first face of its tube (skipped strands get none).
  std::vector<std::uint64_t> vbeg(ns + 1, 0), fbeg(ns + 1, 0);
  for (std::size_t s = 0; s < ns; ++s) {
    const auto pts = strands.strand(s);
    bool ok = pts.size() >= 2;
    for (std::size_t i = 0; ok && i < pts.size(); ++i) ok = pts[i].allFinite();
    vbeg[s + 1] = vbeg[s] + (ok ? pts.size() * k + 2 : 0);
    fbeg[s + 1] = fbeg[s] + (ok ? 2 * k * pts.size() : 0);
  }
  if (vbeg[ns] > std::numeric_limits<std::uint32_t>::max() || vbeg[ns] > opt.max_vertices)
    throw InvalidArgument("tubify.max_vertices",
                          "is " + std::to_string(opt.max_vertices) + ", the tube mesh would have " +
                              std::to_string(vbeg[ns]) + " vertices",
                          InvalidArgument::kSentence);
  TriMesh mesh;
  mesh.unit = strands.unit;
  mesh.positions.resize(vbeg[ns]);
  mesh.faces.resize(fbeg[ns]);
  if (colors) mesh.colors.resize(vbeg[ns]);
  if (opt.directions) mesh.directions.resize(vbeg[ns]);

  std::vector<double> cos_t(k), sin_t(k);
  for (std::size_t j = 0; j < k; ++j) {
    cos_t[j] = std::cos(2.0 * M_PI * double(j) / double(k));
    sin_t[j] = std::sin(2.0 * M_PI * double(j) / double(k));
  }

  parallel_for(
      0, ns,
      [&](std::size_t s) {
        if (vbeg[s + 1] == vbeg[s]) return;
        const auto pts = strands.strand(s);
        const std::size_t n = pts.size(), v0 = vbeg[s];
        const std::vector<Vec3d> t = point_tangents(pts);
        Vec3d normal = any_perpendicular(t[0]);
        for (std::size_t i = 0; i < n; ++i) {
          if (i > 0) {
            // Parallel transport: rotate the normal by the minimal rotation
            // taking the previous tangent to this one.
            normal = Eigen::Quaterniond::FromTwoVectors(t[i - 1], t[i]) * normal;
            normal = normal - t[i] * t[i].dot(normal);
            normal = normal.norm() > 1e-9 ? Vec3d(normal.normalized()) : any_perpendicular(t[i]);
          }
          const Vec3d binormal = t[i].cross(normal);
          const std::size_t p = strands.begin(s) + i;
          double r = use_thickness ? 0.5 * strands.thickness[p] : radius;
          if (!(r >= 0) || !std::isfinite(r)) r = 0;  // bad thickness values: a degenerate ring
          r = std::max(r, double(opt.min_radius));
          const Vec3d c = pts[i].cast<double>();
          for (std::size_t j = 0; j < k; ++j) {
            const std::size_t v = v0 + i * k + j;
            mesh.positions[v] = (c + r * (cos_t[j] * normal + sin_t[j] * binormal)).cast<float>();
            if (colors) mesh.colors[v] = strands.colors[p];
            if (opt.directions) mesh.directions[v] = t[i].cast<float>();
          }
        }
        const std::size_t root_c = v0 + n * k, tip_c = root_c + 1;
        mesh.positions[root_c] = pts[0];
        mesh.positions[tip_c] = pts[n - 1];
        if (colors) {
          mesh.colors[root_c] = strands.colors[strands.begin(s)];
          mesh.colors[tip_c] = strands.colors[strands.end(s) - 1];
        }
        if (opt.directions) {
          mesh.directions[root_c] = t[0].cast<float>();
          mesh.directions[tip_c] = t[n - 1].cast<float>();
        }
        // Rings run counter-clockwise about the tangent, so (a_j, a_j+1, b_j+1)
        // has normal (T x R) x T = R: outward.
        std::size_t f = fbeg[s];
        auto id = [&](std::size_t i, std::size_t j) {
          return static_cast<std::uint32_t>(v0 + i * k + j % k);
        };
        for (std::size_t i = 0; i + 1 < n; ++i)
          for (std::size_t j = 0; j < k; ++j) {
            mesh.faces[f++] = {id(i, j), id(i, j + 1), id(i + 1, j + 1)};
            mesh.faces[f++] = {id(i, j), id(i + 1, j + 1), id(i + 1, j)};
          }
        for (std::size_t j = 0; j < k; ++j) {
          mesh.faces[f++] = {static_cast<std::uint32_t>(root_c), id(0, j + 1),
                             id(0, j)};  // faces -T
          mesh.faces[f++] = {static_cast<std::uint32_t>(tip_c), id(n - 1, j),
                             id(n - 1, j + 1)};  // faces +T
        }
      },
      16);
  return mesh;
}

}  // namespace hairfab
