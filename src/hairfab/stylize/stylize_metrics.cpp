#include "hairfab/stylize/stylize_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hairfab/core/color_space.h"
#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/surface_trace.h"
#include "hairfab/stylize/mesh_lic.h"
#include "hairfab/stylize/mesh_structure_tensor.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

Vec3f sample_rgb(const Image& photo, const Eigen::Vector2f& pixel) {
  float out[4] = {0, 0, 0, 0};
  sample_bilinear(photo, pixel.x() - 0.5f, pixel.y() - 0.5f, out);
  return photo.channels >= 3 ? Vec3f(out[0], out[1], out[2]) : Vec3f::Constant(out[0]);
}

Vec3f to_srgb(const Vec3f& linear) {
  return {linear_to_srgb(std::clamp(linear.x(), 0.f, 1.f)), linear_to_srgb(std::clamp(linear.y(), 0.f, 1.f)),
          linear_to_srgb(std::clamp(linear.z(), 0.f, 1.f))};
}

}  // namespace

std::vector<Vec3f> plain_vertex_colors(const VertexViews& views, std::span<const Image> photos,
                                       PlainColoring coloring) {
  std::vector<Vec3f> out(views.num_vertices(), Vec3f::Zero());
  for (std::size_t v = 0; v < views.num_vertices(); ++v) {
    if (!views.seen(v)) continue;
    Vec3f srgb = Vec3f::Zero();
    if (coloring == PlainColoring::kBestView) {
      const ViewSample& s = views.best_sample(v);
      if (s.view >= photos.size()) throw InvalidArgument("photos", "fewer photos than the views name");
      srgb = sample_rgb(photos[s.view], s.pixel);
    } else {
      float w = 0;
      for (const ViewSample& s : views.of(v)) {
        if (s.view >= photos.size()) throw InvalidArgument("photos", "fewer photos than the views name");
        srgb += s.weight * sample_rgb(photos[s.view], s.pixel);
        w += s.weight;
      }
      srgb /= std::max(w, 1e-12f);
    }
    for (int c = 0; c < 3; ++c) out[v][c] = srgb_to_linear(std::clamp(srgb[c], 0.f, 1.f));
  }
  return out;
}

StylizeMetrics measure_stylization(const TriMesh& mesh, const std::vector<Vec3f>& colors,
                                   const std::vector<Vec3f>& true_tangents, const VertexViews& views,
                                   const std::vector<VertexTensor>& tensors, const std::vector<char>& hair) {
  const std::size_t nv = mesh.num_vertices();
  if (colors.size() != nv || true_tangents.size() != nv || views.num_vertices() != nv || tensors.size() != nv ||
      hair.size() != nv)
    throw InvalidArgument("measure_stylization", "colors, tangents, views, tensors and hair must have #V entries");
  std::vector<char> used(nv);
  std::vector<float> srgb(3 * nv);
  std::vector<float> value(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    used[v] = hair[v] && views.seen(v);
    const Vec3f s = to_srgb(colors[v]);
    for (int c = 0; c < 3; ++c) srgb[3 * v + c] = s[c];
    value[v] = rgb_to_hsv(s).z();
  }
  StylizeMetrics m;
  const MeshTopology topology(mesh);
  const std::vector<VertexTensor> own = mesh_structure_tensor(mesh, topology, srgb, 3, {}, &used, &views.pixel_size);
  double angle_sum = 0;
  std::size_t angle_count = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    ++m.vertices;
    if (!own[v].known() || true_tangents[v].squaredNorm() == 0.f) continue;
    const float c = std::abs(own[v].tangent.normalized().dot(true_tangents[v].normalized()));
    angle_sum += std::acos(std::min(c, 1.f)) * 180.0 / std::numbers::pi;
    ++angle_count;
  }
  m.flow_error_deg = angle_count ? angle_sum / double(angle_count) : 0.0;

  // Sharpness counts the structure that runs along the hair, not noise:
  // V is first smoothed along the tangents (sigma_t = 10 px, eq. 4's
  // kernel without the adaptation), for every colorization alike.
  {
    MeshFilterField field{mesh, topology, tensors, views.pixel_size, &used};
    field.step = mean_edge_length(mesh);
    LicOptions along;
    along.adapt_to_anisotropy = false;
    value = mesh_line_integral_convolution(field, value, 1, along);
  }
  double seam_sum = 0, other_sum = 0, energy = 0, energy_w = 0;
  std::size_t seam_count = 0, other_count = 0;
  for (std::size_t h = 0; h < topology.num_halfedges(); ++h) {
    const std::uint32_t a = topology.from_vertex(std::uint32_t(h)), b = topology.to_vertex(std::uint32_t(h));
    if (a > b || !used[a] || !used[b]) continue;  // each interior edge once
    const float jump = (Vec3f(srgb[3 * a], srgb[3 * a + 1], srgb[3 * a + 2]) -
                        Vec3f(srgb[3 * b], srgb[3 * b + 1], srgb[3 * b + 2]))
                           .norm();
    if (views.best_sample(a).view != views.best_sample(b).view) {
      seam_sum += jump, ++seam_count;
    } else {
      other_sum += jump, ++other_count;
    }
    if (!tensors[a].known()) continue;
    const Vec3f e = mesh.positions[b] - mesh.positions[a];
    const float len_px = e.norm() / std::max(views.pixel_size[a], 1e-12f);
    if (!(len_px > 0)) continue;
    const float cosine = e.normalized().dot(tensors[a].gradient);
    const float w = cosine * cosine;
    const float dv = (value[a] - value[b]) / len_px;
    energy += w * dv * dv;
    energy_w += w;
  }
  const double other = other_count ? other_sum / double(other_count) : 0.0;
  m.seam_jump = seam_count && other > 0 ? seam_sum / double(seam_count) / other : 1.0;
  m.gradient_energy = energy_w > 0 ? energy / energy_w : 0.0;
  return m;
}

}  // namespace hairfab
