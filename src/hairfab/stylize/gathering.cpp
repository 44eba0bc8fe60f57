#include "hairfab/stylize/gathering.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/geometry/surface_trace.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

bool is_active(const std::vector<char>* active, std::size_t v) { return !active || (*active)[v] != 0; }

// The first sample along one direction whose interpolated beta is below tau.
struct Found {
  bool ok = false;
  float distance = 0.f;
  float beta = 0.f;
  SurfacePoint at;
};

}  // namespace

std::vector<float> discrepancy(const std::vector<VertexTensor>& combined,
                               const std::vector<VertexTensor>& mesh_tensors) {
  if (combined.size() != mesh_tensors.size())
    throw InvalidArgument("mesh_tensors", "has " + std::to_string(mesh_tensors.size()) + " tensors, expected " +
                                              std::to_string(combined.size()) + " (one per vertex)");
  std::vector<float> beta(combined.size(), 0.f);
  parallel_for(0, combined.size(), [&](std::size_t v) {
    const VertexTensor &a = combined[v], &b = mesh_tensors[v];
    if (!a.known() || !b.known()) return;  // no evidence of a disagreement
    const float na = a.gradient.norm(), nb = b.gradient.norm();
    const float c = std::abs(a.gradient.dot(b.gradient)) / (na * nb);  // line fields: sign-free
    beta[v] = std::isfinite(c) ? std::clamp(1.f - c, 0.f, 1.f) : 0.f;
  }, 1024);
  return beta;
}

GatheringResult gather(const TriMesh& mesh, const MeshTopology& topology, const std::vector<VertexTensor>& combined,
                       const std::vector<float>& values, std::size_t channels, const std::vector<float>& beta,
                       const GatheringOptions& options, const std::vector<char>* active,
                       const std::vector<float>* pixel_size) {
  validate_fields(options, "gathering");
  mesh.validate();
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (topology.num_vertices() != nv || topology.num_faces() != nf)
    throw InvalidData("gather: the topology was not built from this mesh");
  auto expect = [&](std::size_t got, std::size_t want, const char* name, const std::string& what) {
    if (got != want)
      throw InvalidArgument(name, "has " + std::to_string(got) + " entries, expected " + std::to_string(want) +
                                      " (" + what + ")");
  };
  if (channels == 0) throw InvalidArgument("channels", "must be at least 1");
  expect(combined.size(), nv, "combined", "one tensor per vertex");
  expect(values.size(), nv * channels, "values", std::to_string(channels) + " channels per vertex");
  expect(beta.size(), nv, "beta", "one per vertex");
  if (active) expect(active->size(), nv, "active", "one per vertex");
  if (pixel_size) expect(pixel_size->size(), nv, "pixel_size", "one per vertex");
  for (std::size_t v = 0; v < nv; ++v) {
    if (!std::isfinite(beta[v])) throw InvalidArgument("beta", "of vertex " + std::to_string(v) + " is not finite");
    if (pixel_size && !(std::isfinite((*pixel_size)[v]) && (*pixel_size)[v] >= 0.f))
      throw InvalidArgument("pixel_size", "of vertex " + std::to_string(v) + " must be finite and >= 0");
    const VertexTensor& t = combined[v];
    if (!t.gradient.allFinite() || !t.tangent.allFinite())
      throw InvalidArgument("combined", "tensor of vertex " + std::to_string(v) + " is not finite");
    if (!is_active(active, v)) continue;
    for (std::size_t c = 0; c < channels; ++c)
      if (!std::isfinite(values[v * channels + c]))
        throw InvalidArgument("values", "of vertex " + std::to_string(v) + " are not finite");
  }

  GatheringResult out;
  out.values = values;
  out.beta = beta;
  if (nf == 0) return out;

  const double edge = mean_edge_length(mesh);
  const double step = options.step > 0 ? options.step : edge;
  if (!(step > 0)) return out;  // all edges of zero length: nowhere to go
  // One face per vertex (the start of its traces), -1 for unused vertices.
  std::vector<std::int64_t> first_face(nv, -1);
  for (std::size_t f = nf; f-- > 0;)
    for (int i = 0; i < 3; ++i) first_face[mesh.faces[f][i]] = std::int64_t(f);
  std::vector<Vec3f> field(nv);
  for (std::size_t v = 0; v < nv; ++v) field[v] = combined[v].tangent;
  const float tau = float(options.tau);

  auto face_active = [&](std::uint32_t f) {
    const Face& t = mesh.faces[f];
    return is_active(active, t[0]) && is_active(active, t[1]) && is_active(active, t[2]);
  };
  auto beta_at = [&](const SurfacePoint& sp) {
    const Face& t = mesh.faces[sp.face];
    return sp.bary[0] * beta[t[0]] + sp.bary[1] * beta[t[1]] + sp.bary[2] * beta[t[2]];
  };
  // Scans a trace for the first usable low-beta sample; `complete`: the
  // trace ran its full length without finding one nor being cut.
  auto scan = [&](const FieldTrace& trace, bool& complete) {
    Found found;
    complete = false;
    for (std::size_t k = 1; k < trace.points.size(); ++k) {
      const SurfacePoint& sp = trace.points[k];
      if (!face_active(sp.face)) return found;  // left the active region
      const float b = beta_at(sp);
      if (b < tau) {
        found.ok = true, found.distance = trace.distances[k], found.beta = b, found.at = sp;
        return found;
      }
    }
    complete = trace.stop == StopReason::kDistance;
    return found;
  };

  std::vector<char> updated(nv, 0);
  parallel_for(0, nv, [&](std::size_t v) {
    if (!is_active(active, v) || !(beta[v] > tau) || !combined[v].known() || first_face[v] < 0) return;
    const double px = pixel_size && (*pixel_size)[v] > 0.f ? double((*pixel_size)[v]) : edge;
    const double reach = std::ceil(options.max_distance_px * px / step - 1e-9);
    const int steps = int(std::clamp(reach, 1.0, double(options.max_steps)));
    SurfacePoint start;
    start.face = std::uint32_t(first_face[v]);
    start.bary = Vec3f::Zero();
    for (int i = 0; i < 3; ++i)
      if (mesh.faces[start.face][i] == v) start.bary[i] = 1.f;
    Found side[2];
    for (int s = 0; s < 2; ++s) {
      // A short trace first (most seams are narrow), the full reach only if
      // that found nothing: the same RK2 path, so the same first sample.
      FieldTraceOptions trace_options;
      trace_options.step = step;
      trace_options.num_steps = std::min(steps, 4);
      bool complete = false;
      side[s] = scan(trace_along_field(mesh, topology, start, field, trace_options, s == 0 ? 1 : -1), complete);
      if (!side[s].ok && complete && steps > trace_options.num_steps) {
        trace_options.num_steps = steps;
        side[s] = scan(trace_along_field(mesh, topology, start, field, trace_options, s == 0 ? 1 : -1), complete);
      }
    }
    if (!side[0].ok && !side[1].ok) return;
    // Linear interpolation by geodesic distance: weights d2 / (d1 + d2) and d1 / (d1 + d2).
    float w[2] = {side[0].ok ? 1.f : 0.f, side[1].ok ? 1.f : 0.f};
    if (side[0].ok && side[1].ok) {
      const float d1 = side[0].distance, d2 = side[1].distance, sum = d1 + d2;
      if (sum > 0.f) w[0] = d2 / sum, w[1] = d1 / sum;
      else w[0] = w[1] = 0.5f;
    }
    float* c = out.values.data() + v * channels;
    for (std::size_t k = 0; k < channels; ++k) c[k] = 0.f;
    float b = 0.f;
    for (int s = 0; s < 2; ++s) {
      if (!side[s].ok) continue;
      const Face& t = mesh.faces[side[s].at.face];
      for (int i = 0; i < 3; ++i) {
        const float wi = w[s] * side[s].at.bary[i];
        const float* src = values.data() + std::size_t(t[i]) * channels;
        for (std::size_t k = 0; k < channels; ++k) c[k] += wi * src[k];
      }
      b += w[s] * side[s].beta;
    }
    out.beta[v] = b;
    updated[v] = 1;
  }, 16);
  out.num_updated = std::size_t(std::count(updated.begin(), updated.end(), char(1)));
  return out;
}

GatheringResult directional_gathering(const TriMesh& mesh, const MeshTopology& topology,
                                      const std::vector<VertexTensor>& combined, const std::vector<float>& values,
                                      std::size_t channels, const GatheringOptions& options,
                                      const std::vector<char>* active, const std::vector<float>* pixel_size) {
  validate_fields(options, "gathering");
  const std::vector<VertexTensor> own =
      mesh_structure_tensor(mesh, topology, values, channels, options.mesh_tensor, active, pixel_size);
  return gather(mesh, topology, combined, values, channels, discrepancy(combined, own), options, active,
                pixel_size);
}

}  // namespace hairfab
