#include "hairfab/printable/metrics.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include "hairfab/spatial/mesh_distance.h"
#include "hairfab/printable/direction_field.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

void FidelityOptions::validate(const std::string& path) const { validate_fields(*this, path); }

namespace {

struct Moments {
  double mean = 0, std = 0, max = 0;
};

Moments moments(const std::vector<double>& v) {
  Moments m;
  if (v.empty()) return m;
  double sum = 0, sum2 = 0;
  for (double x : v) sum += x, m.max = std::max(m.max, x);
  m.mean = sum / double(v.size());
  for (double x : v) sum2 += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(sum2 / double(v.size()));
  return m;
}

// Barycentric coordinates of p (on or near triangle abc) in that triangle.
Vec3f barycentric(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f e0 = b - a, e1 = c - a, d = p - a;
  const float d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
  const float d20 = d.dot(e0), d21 = d.dot(e1);
  const float den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {1.f / 3, 1.f / 3, 1.f / 3};
  const float v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1.f - v - w, v, w};
}

void validate_inputs(const TriMesh& mesh, const Strands& strands, const FidelityOptions& options) {
  options.validate();
  mesh.validate();
  strands.validate();
  if (strands.points.empty()) throw InvalidData("fidelity: the strands have no points");
}

// The metrics of validated inputs.
FidelityMetrics measure(const TriMesh& mesh, const Strands& strands, const StrandPointIndex& index,
                        const FidelityOptions& options);

}  // namespace

FidelityMetrics measure_fidelity(const TriMesh& mesh, const Strands& strands,
                                 const FidelityOptions& options) {
  validate_inputs(mesh, strands, options);
  return measure(mesh, strands, StrandPointIndex(strands), options);
}

FidelityMetrics measure_fidelity(const TriMesh& mesh, const Strands& strands, const StrandPointIndex& index,
                                 const FidelityOptions& options) {
  validate_inputs(mesh, strands, options);
  return measure(mesh, strands, index, options);
}

namespace {

FidelityMetrics measure(const TriMesh& mesh, const Strands& strands, const StrandPointIndex& index,
                        const FidelityOptions& options) {
  if (index.size() != strands.points.size())
    throw InvalidArgument("index", "is over " + std::to_string(index.size()) + " points, the strands have " +
                                       std::to_string(strands.points.size()));
  const MeshDistance distance(mesh);  // throws InvalidData for an empty mesh

  FidelityMetrics m;
  m.faces = mesh.num_faces();
  m.surface_points = mesh.num_vertices();
  const std::size_t n = strands.points.size();
  const std::size_t stride =
      options.max_strand_points == 0 ? 1 : std::max<std::size_t>(1, n / options.max_strand_points);
  const std::size_t count = (n + stride - 1) / stride;
  m.strand_points = count;

  Vec3f lo = strands.points[0], hi = lo;
  for (const Vec3f& p : strands.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const float band = float(options.direction_band) * (hi - lo).norm();
  const bool has_directions = mesh.directions.size() == mesh.num_vertices();
  m.coverage_distance =
      options.coverage_distance > 0 ? options.coverage_distance : double(hi.y() - lo.y()) / 250.0;
  const float covered_within = float(m.coverage_distance);
  const bool closed = distance.is_closed();

  std::vector<double> forward(count);
  std::vector<float> agreement(count, -1.f);
  std::vector<char> covered(count, 0);
  parallel_for(0, count, [&](std::size_t k) {
    const std::size_t i = k * stride;
    const MeshDistance::Closest c = distance.closest(strands.points[i]);
    forward[k] = c.distance;
    covered[k] = c.distance <= covered_within ||
                 (closed && (strands.points[i] - c.point).dot(c.normal) < 0.f);
    if (!has_directions || c.distance > band || index.tangent(i).isZero()) return;
    const Face& f = mesh.faces[c.face];
    const Vec3f w = barycentric(c.point, mesh.positions[f[0]], mesh.positions[f[1]],
                                mesh.positions[f[2]]);
    // The field is a line field (|cos| below): corner directions are
    // sign-aligned with the first before they are interpolated, or two
    // opposite ones would cancel.
    const Vec3f& d0 = mesh.directions[f[0]];
    auto aligned = [&](const Vec3f& d) { return d.dot(d0) < 0.f ? Vec3f(-d) : d; };
    const Vec3f d = w[0] * d0 + w[1] * aligned(mesh.directions[f[1]]) + w[2] * aligned(mesh.directions[f[2]]);
    if (d.norm() > 0) agreement[k] = std::abs(d.normalized().dot(index.tangent(i)));
  });
  std::vector<double> reverse(mesh.num_vertices());
  parallel_for(0, mesh.num_vertices(), [&](std::size_t v) {
    float d = 0;
    index.nearest(mesh.positions[v], &d);
    reverse[v] = d;
  });

  const Moments f = moments(forward), r = moments(reverse);
  m.mean_distance = f.mean, m.std_distance = f.std, m.max_distance = f.max;
  m.mean_reverse = r.mean, m.std_reverse = r.std, m.max_reverse = r.max;
  m.hausdorff = std::max(f.max, r.max);
  double sum = 0;
  for (float a : agreement)
    if (a >= 0) sum += a, ++m.direction_samples;
  if (m.direction_samples > 0) m.direction_agreement = sum / double(m.direction_samples);
  m.covered_fraction =
      double(std::count(covered.begin(), covered.end(), char(1))) / double(count);
  return m;
}

}  // namespace

}  // namespace hairfab
