// Scalp-offset compensation, Chen et al. eq. 2; see scalp_offset.h.
#include "hairfab/printable/scalp_offset.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

std::vector<Vec3f> roots_of(const Strands& strands) {
  std::vector<Vec3f> roots;
  roots.reserve(strands.num_strands());
  for (std::size_t s = 0; s < strands.num_strands(); ++s)
    if (strands.strand_size(s) > 0 && strands.strand(s)[0].allFinite())
      roots.push_back(strands.strand(s)[0]);
  return roots;
}

// Squared distance from p to the segment [a, b].
float segment_distance2(const Vec3f& p, const Vec3f& a, const Vec3f& b) {
  const Vec3f ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0.f ? std::clamp((p - a).dot(ab) / len2, 0.f, 1.f) : 0.f;
  return (a + t * ab - p).squaredNorm();
}

// Squared distance from p to the triangle abc: to its plane when p projects
// inside, else to the nearest edge.
float triangle_distance2(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f n = (b - a).cross(c - a);
  const float n2 = n.squaredNorm();
  if (n2 > 0.f) {
    const float h = (p - a).dot(n);
    const Vec3f q = p - (h / n2) * n;
    // Inside when q is on the inner side of all three edges.
    if ((b - a).cross(q - a).dot(n) >= 0.f && (c - b).cross(q - b).dot(n) >= 0.f &&
        (a - c).cross(q - c).dot(n) >= 0.f)
      return h * h / n2;
  }
  return std::min({segment_distance2(p, a, b), segment_distance2(p, b, c),
                   segment_distance2(p, c, a)});
}

// The head's faces within `band` of a root, as a mesh (all vertices kept);
// nullopt when there are none.
std::optional<TriMesh> scalp_faces(const TriMesh& head, const std::vector<Vec3f>& roots,
                                   const detail::PointIndex& index, float band) {
  std::vector<char> is_scalp(head.faces.size(), 0);
  parallel_for(0, head.faces.size(), [&](std::size_t f) {
    const Face& t = head.faces[f];
    const Vec3f a = head.positions[t[0]], b = head.positions[t[1]], c = head.positions[t[2]];
    const Vec3f centroid = (a + b + c) / 3.f;
    // Roots within band of the triangle lie within band + reach of its
    // centroid; those candidates are checked exactly.
    const float reach =
        std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
    for (const std::uint32_t r : index.within(centroid, band + reach))
      if (triangle_distance2(roots[r], a, b, c) <= band * band) {
        is_scalp[f] = 1;
        break;
      }
  });
  TriMesh scalp;
  scalp.positions = head.positions;
  scalp.unit = head.unit;
  for (std::size_t f = 0; f < head.faces.size(); ++f)
    if (is_scalp[f]) scalp.faces.push_back(head.faces[f]);
  if (scalp.faces.empty()) return std::nullopt;
  return scalp;
}

}  // namespace

void ScalpOffsetOptions::validate(const std::string& path) const { validate_fields(*this, path); }

double scalp_longitudinal_length(const Strands& calibrated) {
  const std::vector<Vec3f> roots = roots_of(calibrated);
  if (roots.empty()) return 0.0;
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  for (const Vec3f& r : roots) {
    lo = std::min(lo, r.z());
    hi = std::max(hi, r.z());
  }
  return static_cast<double>(hi - lo);
}

LengthUnit assumed_length_unit(const Strands& strands) {
  if (strands.unit != LengthUnit::kUnknown) return strands.unit;
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const Vec3f& p : strands.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diag = strands.points.empty() ? 0.0 : double((hi - lo).norm());
  constexpr LengthUnit kCandidates[] = {LengthUnit::kMeter, LengthUnit::kCentimeter,
                                        LengthUnit::kMillimeter};
  LengthUnit nearest = LengthUnit::kMeter;
  double nearest_log = HUGE_VAL;
  for (const LengthUnit u : kCandidates) {
    const double metres = diag * unit_scale(u, LengthUnit::kMeter);
    if (metres >= 0.1 && metres <= 3.0) return u;
    const double off = metres > 0 ? std::abs(std::log(metres / 0.5)) : HUGE_VAL;
    if (off < nearest_log) nearest_log = off, nearest = u;
  }
  return nearest;
}

void compensate_scalp_offset(OrientedPoints& points, const Strands& calibrated,
                             const TriMesh* head, const ScalpOffsetOptions& options,
                             ScalpOffsetStats* stats) {
  ScalpOffsetStats local;
  ScalpOffsetStats& st = stats ? *stats : local;
  st = ScalpOffsetStats{};
  options.validate();
  if (points.normals.size() != points.points.size())
    throw InvalidData("points: " + std::to_string(points.points.size()) + " points but " +
                      std::to_string(points.normals.size()) + " normals");
  if (!options.enabled || points.points.empty()) return;
  const std::vector<Vec3f> roots = roots_of(calibrated);
  if (roots.empty()) throw InvalidData("strands: no roots, the scalp is unknown");
  const double length = scalp_longitudinal_length(calibrated);
  const double beta = options.beta_fraction * length;
  st.beta = beta;
  if (!(beta > 0)) return;
  st.unit = assumed_length_unit(calibrated);
  st.unit_assumed = calibrated.unit == LengthUnit::kUnknown;

  const detail::PointIndex root_index(roots);
  std::optional<TriMesh> scalp;
  if (head && !head->faces.empty()) {
    head->validate();
    scalp = scalp_faces(*head, roots, root_index,
                        static_cast<float>(options.scalp_band_fraction * length));
  }
  std::unique_ptr<MeshDistance> scalp_distance;
  if (scalp) scalp_distance = std::make_unique<MeshDistance>(*scalp);

  const std::size_t n = points.size();
  std::vector<float> d(n);
  parallel_for(0, n, [&](std::size_t i) {
    d[i] = scalp_distance ? scalp_distance->closest(points.points[i]).distance
                          : root_index.distance(points.points[i]);
  });
  // dis(i): the distance in metres, clamped to [0, 1] (eq. 2 as the paper
  // states it), or over the largest distance (normalised).
  const float max_d = *std::max_element(d.begin(), d.end());
  const double to_dis = options.distance == ScalpDistance::kMetres
                            ? unit_scale(st.unit, LengthUnit::kMeter)
                            : (max_d > 0 ? 1.0 / max_d : 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double dis = std::min(1.0, static_cast<double>(d[i]) * to_dis);
    const double w = beta * (1.0 - dis) * (1.0 - dis);
    if (w > 0) ++st.moved_points;
    points.points[i] += static_cast<float>(w) * points.normals[i];
  }
}

}  // namespace hairfab
