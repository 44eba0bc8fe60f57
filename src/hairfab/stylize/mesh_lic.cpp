// Line integral convolution on a mesh (Echevarria et al. 2014 sections
// 6.1-6.2); see mesh_lic.h.
#include "hairfab/stylize/mesh_lic.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

std::vector<float> mesh_line_integral_convolution(const MeshFilterField& field, const std::vector<float>& values,
                                                  std::size_t channels, const LicOptions& options,
                                                  const std::vector<float>* sample_weights) {
  validate_fields(options, "lic");
  const detail::PreparedMeshField prepared = detail::prepare_mesh_field(field, values, channels, "mesh_lic");
  const TriMesh& mesh = field.mesh;
  const std::size_t nv = mesh.num_vertices();
  if (sample_weights) {
    if (sample_weights->size() != nv)
      throw InvalidArgument("mesh_lic.sample_weights", "has " + std::to_string(sample_weights->size()) +
                                                           " entries, expected " + std::to_string(nv) +
                                                           " (one per vertex)");
    for (std::size_t v = 0; v < nv; ++v)
      if (!std::isfinite((*sample_weights)[v]) || (*sample_weights)[v] < 0)
        throw InvalidArgument("mesh_lic.sample_weights", "vertex " + std::to_string(v) + " is " +
                                                             std::to_string((*sample_weights)[v]) +
                                                             " (must be finite and >= 0)");
  }
  std::vector<float> out = values;
  if (!(options.sigma_t > 0) || nv == 0) return out;

  // The line field O_t, zero where unknown or inactive (trace_along_field
  // interpolates it; zero vectors do not steer).
  std::vector<Vec3f> tangent(nv, Vec3f::Zero());
  for (std::size_t v = 0; v < nv; ++v)
    if (prepared.is_active(v) && field.tensors[v].known()) tangent[v] = field.tensors[v].tangent;

  const double step = prepared.step;
  auto weight_of = [&](std::size_t v) { return sample_weights ? (*sample_weights)[v] : 1.f; };
  parallel_for(0, nv, [&](std::size_t v) {
    if (!detail::filters_vertex(field, prepared, v)) return;
    const VertexTensor& tensor = field.tensors[v];
    const float a = tensor.anisotropy();
    const double sigma_px = options.sigma_t * (options.adapt_to_anisotropy ? 0.25 * (1 + a) * (1 + a) : 1.0);
    const double sigma = sigma_px * double(field.pixel_size[v]);  // mesh units
    if (!(sigma > 0)) return;
    const int l = int(std::min<double>(kMaxMeshFilterSteps, std::ceil(2 * sigma / step)));
    const double inv_two_sigma2 = 1.0 / (2 * sigma * sigma);

    // Per-thread scratch: no heap allocation per vertex after the first.
    thread_local std::vector<double> sum;
    sum.assign(channels, 0.0);
    const double w0 = weight_of(v);  // G(0) = 1
    double weight = w0;
    for (std::size_t c = 0; c < channels; ++c) sum[c] = w0 * values[v * channels + c];
    FieldTraceOptions trace_options;
    trace_options.step = step;
    trace_options.num_steps = l;
    for (const int sign : {1, -1}) {
      const FieldTrace trace = trace_along_field(mesh, field.topology, prepared.start[v], tangent, trace_options, sign);
      for (std::size_t k = 1; k < trace.points.size(); ++k) {
        const SurfacePoint& sp = trace.points[k];
        if (detail::reads_inactive(field, prepared, sp)) break;
        const double d = trace.distances[k];
        const double g = std::exp(-d * d * inv_two_sigma2);
        const Face& t = mesh.faces[sp.face];
        for (int i = 0; i < 3; ++i) {
          const double wi = g * double(sp.bary[i]) * weight_of(t[i]);
          if (!(wi > 0)) continue;
          weight += wi;
          const float* vi = &values[std::size_t(t[i]) * channels];
          for (std::size_t c = 0; c < channels; ++c) sum[c] += wi * vi[c];
        }
      }
    }
    if (!(weight > 0)) return;
    for (std::size_t c = 0; c < channels; ++c) {
      const double r = sum[c] / weight;
      if (std::isfinite(r)) out[v * channels + c] = float(r);
    }
  });
  return out;
}

}  // namespace hairfab
