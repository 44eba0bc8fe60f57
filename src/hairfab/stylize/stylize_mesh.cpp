#include "hairfab/stylize/stylize_mesh.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "hairfab/core/color_space.h"
#include "hairfab/core/mesh_topology.h"
#include "hairfab/geometry/surface_trace.h"
#include "hairfab/stylize/mesh_lic.h"
#include "hairfab/stylize/mesh_shock.h"
#include "hairfab/stylize/stylize_image.h"
#include "hairfab/stylize/tensor_transfer.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/progress.h"
#include "hairfab/util/timer.h"

namespace hairfab {
namespace {

constexpr std::size_t kChannels = 3;  // (S cos 2 pi H, S sin 2 pi H, V)
constexpr std::size_t kValue = 2;

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

void check_inputs(const TriMesh& proxy, std::span<const Camera> cameras, std::span<const Image> images,
                  std::span<const Image> masks) {
  if (cameras.empty()) throw InvalidArgument("cameras", "none given: stylization needs calibrated views");
  if (images.size() != cameras.size())
    throw InvalidArgument("images", std::to_string(images.size()) + " photos for " + std::to_string(cameras.size()) +
                                        " cameras");
  if (!masks.empty() && masks.size() != cameras.size())
    throw InvalidArgument("masks", std::to_string(masks.size()) + " masks for " + std::to_string(cameras.size()) +
                                       " cameras");
  for (std::size_t j = 0; j < cameras.size(); ++j) {
    cameras[j].validate();
    const Image& im = images[j];
    const std::string name = "view " + std::to_string(j);
    if (im.empty() || im.width != cameras[j].width || im.height != cameras[j].height)
      throw InvalidArgument("images", name + ": the photo is " + size_text(im.width, im.height) + ", its camera " +
                                          size_text(cameras[j].width, cameras[j].height));
    for (float x : im.data)
      if (!std::isfinite(x)) throw InvalidArgument("images", name + ": the photo has non-finite pixels");
    if (!masks.empty() && !masks[j].empty() &&
        (masks[j].width != im.width || masks[j].height != im.height || masks[j].channels != 1))
      throw InvalidArgument("masks", name + ": the mask is " + size_text(masks[j].width, masks[j].height) + "x" +
                                         std::to_string(masks[j].channels) + ", the photo " +
                                         size_text(im.width, im.height) + "x1 expected");
  }
  proxy.validate();
  if (proxy.num_faces() == 0) throw InvalidData("proxy mesh has no faces");
  const MeshTopology topology(proxy);
  const std::size_t boundary = topology.num_boundary_edges(), nm_edges = topology.non_manifold_edges().size(),
                    nm_vertices = topology.non_manifold_vertices().size();
  if (boundary || nm_edges || nm_vertices)
    throw InvalidData("proxy mesh is not closed and 2-manifold (" + std::to_string(boundary) + " boundary edges, " +
                      std::to_string(nm_edges) + " non-manifold edges, " + std::to_string(nm_vertices) +
                      " non-manifold vertices): repair it first (hairfab autofix, or printable's output)");
}

std::vector<float> flatten(const std::vector<Eigen::Vector3f>& v) {
  std::vector<float> out(v.size() * kChannels);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t c = 0; c < kChannels; ++c) out[i * kChannels + c] = v[i][int(c)];
  return out;
}

Eigen::Vector3f at(const std::vector<float>& v, std::size_t i) {
  return {v[i * kChannels], v[i * kChannels + 1], v[i * kChannels + 2]};
}

// Vertices no view sees take the mean of their seen (or already filled)
// neighbours, ring by ring outwards, in every one of `fields` (per-vertex
// colors); returns how many are left (a component no view sees), which get
// fallback[i] in field i.
std::size_t fill_unseen(const MeshTopology& topology, std::vector<char> known,
                        std::span<std::vector<Eigen::Vector3f>* const> fields,
                        std::span<const Eigen::Vector3f> fallback) {
  const std::size_t n = known.size(), nf = fields.size();
  std::vector<std::uint32_t> frontier;
  for (std::size_t v = 0; v < n; ++v)
    if (!known[v]) frontier.push_back(std::uint32_t(v));
  while (!frontier.empty()) {
    std::vector<std::uint32_t> next, filled;
    std::vector<Eigen::Vector3f> values;  // nf per filled vertex
    for (std::uint32_t v : frontier) {
      std::vector<Eigen::Vector3f> sum(nf, Eigen::Vector3f::Zero());
      int count = 0;
      for (std::uint32_t u : topology.vertex_neighbors(v))
        if (known[u]) {
          for (std::size_t i = 0; i < nf; ++i) sum[i] += (*fields[i])[u];
          ++count;
        }
      if (count) {
        filled.push_back(v);
        for (const Eigen::Vector3f& s : sum) values.push_back(s / float(count));
      } else {
        next.push_back(v);
      }
    }
    if (filled.empty()) break;
    for (std::size_t k = 0; k < filled.size(); ++k) {
      for (std::size_t i = 0; i < nf; ++i) (*fields[i])[filled[k]] = values[k * nf + i];
      known[filled[k]] = 1;
    }
    frontier.swap(next);
  }
  for (std::uint32_t v : frontier)
    for (std::size_t i = 0; i < nf; ++i) (*fields[i])[v] = fallback[i];
  return frontier.size();
}

// The mask shrunk by r pixels: a (2r + 1)^2 minimum (the image border
// does not erode).
Image erode(const Image& mask, int r) {
  if (r <= 0) return mask;
  Image out(mask.width, mask.height, 1);
  const cv::Mat in(mask.height, mask.width, CV_32F, const_cast<float*>(mask.data.data()));
  cv::Mat dst(out.height, out.width, CV_32F, out.data.data());
  cv::erode(in, dst, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1)));
  return out;
}

Eigen::Vector3f disc_to_linear_rgb(const Eigen::Vector3f& disc) {
  const Eigen::Vector3f srgb = hsv_disc_to_rgb(disc).cwiseMax(0.f).cwiseMin(1.f);
  return {srgb_to_linear(srgb.x()), srgb_to_linear(srgb.y()), srgb_to_linear(srgb.z())};
}

}  // namespace

void StylizeMeshOptions::validate() const { validate_fields(*this, "stylize"); }

StylizeMeshResult stylize_mesh(const TriMesh& proxy, std::span<const Camera> cameras, std::span<const Image> images,
                               std::span<const Image> masks, const StylizeMeshOptions& options) {
  options.validate();
  check_inputs(proxy, cameras, images, masks);
  Timer total;
  StylizeMeshResult result;
  StylizeMeshReport& report = result.report;
  report.options = options;
  Report* run = &report.run;
  const std::size_t nv = proxy.num_vertices(), nviews = cameras.size();
  Progress progress("stylize", 4 + 4 * std::uint64_t(options.iterations) + (options.geometry ? 1 : 0));

  TriMesh mesh = proxy;
  mesh.compute_vertex_normals();
  const MeshTopology topology(mesh);
  const auto [lo, hi] = mesh.bounds();
  const double height = double(hi.y() - lo.y());
  if (!(height > 0)) throw InvalidData("proxy mesh has zero height (y extent): cannot scale it to print size");
  report.mm_per_unit = options.print_height_mm / height;

  std::vector<Image> eroded(masks.size());
  std::vector<const Image*> mask_ptrs(nviews, nullptr);
  for (std::size_t j = 0; j < masks.size(); ++j)
    if (!masks[j].empty()) {
      eroded[j] = erode(masks[j], options.mask_erosion_px);
      mask_ptrs[j] = &eroded[j];
    }
  if (options.hair_mask_from_views && std::all_of(mask_ptrs.begin(), mask_ptrs.end(), [](auto* p) { return !p; }))
    throw InvalidArgument("hair_mask_from_views", "needs hair masks, and no view has one");

  // 1. Visibility and foreshortening; the hair region. From the views:
  // hair = inside the best view's mask, decided on the views without masks
  // (which drop hair vertices outside them), then the views again.
  result.hair.assign(nv, 1);
  if (options.hair_mask_from_views) {
    ScopedStage stage(run, "hair_region");
    const VertexViews unmasked = compute_vertex_views(mesh, cameras, {}, options.views);
    for (std::size_t v = 0; v < nv; ++v) {
      result.hair[v] = 0;  // unseen: no view says it is hair
      if (!unmasked.seen(v)) continue;
      const ViewSample& s = unmasked.best_sample(v);
      const Image* m = mask_ptrs[s.view];
      result.hair[v] = !m || in_mask(m, m->width, m->height, s.pixel.x() - 0.5f, s.pixel.y() - 0.5f);
    }
    mesh.hair_mask.assign(nv, 0.f);
    for (std::size_t v = 0; v < nv; ++v) mesh.hair_mask[v] = result.hair[v] ? 1.f : 0.f;
  } else if (!mesh.hair_mask.empty()) {
    for (std::size_t v = 0; v < nv; ++v) result.hair[v] = mesh.hair_mask[v] > 0.5f;
  }
  {
    ScopedStage stage(run, "views");
    result.views = compute_vertex_views(mesh, cameras, mask_ptrs, options.views);
  }
  progress.advance();
  const VertexViews& views = result.views;
  std::vector<char> active(nv, 0);
  std::size_t hair_count = 0, unseen = 0, unseen_hair = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    hair_count += result.hair[v];
    if (!views.seen(v)) {
      ++unseen;
      unseen_hair += result.hair[v];
    }
    active[v] = result.hair[v] && views.seen(v);
  }
  if (unseen == nv) throw InvalidData("no view sees the proxy mesh: are the cameras and the mesh in one frame?");
  if (hair_count > 0 && unseen_hair == hair_count)
    throw InvalidData("no view sees the hair of the proxy (" + std::to_string(hair_count) +
                      " hair vertices): do the hair masks match the mesh's hair_mask?");
  {
    std::vector<std::size_t> hair_samples(nviews, 0);
    for (std::size_t v = 0; v < nv; ++v)
      if (result.hair[v])
        for (const ViewSample& s : views.of(v)) ++hair_samples[s.view];
    for (std::size_t j = 0; j < nviews; ++j)
      if (hair_samples[j] == 0 && hair_count > 0) {
        run->add_event("views.no_hair", {{"view", std::int64_t(j)}});
        log_warning("stylize: view " + std::to_string(j) + " sees no hair vertex (its mask or its framing)");
      }
  }
  run->set_counter("vertices", std::int64_t(nv));
  run->set_counter("hair_vertices", std::int64_t(hair_count));
  run->set_counter("views", std::int64_t(nviews));
  run->set_counter("masks", std::int64_t(std::count_if(mask_ptrs.begin(), mask_ptrs.end(), [](auto* p) { return p; })));
  run->set_counter("unseen_vertices", std::int64_t(unseen));
  run->set_counter("unseen_hair_vertices", std::int64_t(unseen_hair));
  if (unseen)
    run->add_event("views.unseen", {{"vertices", std::int64_t(unseen)}, {"hair_vertices", std::int64_t(unseen_hair)}});

  // 2. Bands and colors.
  std::vector<ViewBands> bands(nviews);
  {
    ScopedStage stage(run, "bands");
    for (std::size_t j = 0; j < nviews; ++j) bands[j] = split_view_bands(images[j], options.bands, mask_ptrs[j]);
  }
  progress.advance();
  VertexColors colors;
  {
    ScopedStage stage(run, "colors");
    colors = initialize_vertex_colors(views, cameras, bands, options.bands);
  }
  progress.advance();
  bands.clear();
  Eigen::Vector3f mean_low = Eigen::Vector3f::Zero();
  {
    std::size_t count = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (views.seen(v)) mean_low += colors.low[v], ++count;
    mean_low /= float(std::max<std::size_t>(count, 1));
  }
  std::vector<Eigen::Vector3f> plain_high = colors.high;

  // 3-7. Coupled mesh-view iterations on the high band of the hair. The
  // views for the tensors and the 2D filter, shrunk to tensor_max_width:
  // their cameras scaled (COLMAP's continuous pixel coordinates scale
  // exactly), the samples' pixels too, the pixel parameters with them.
  std::vector<float> high = flatten(colors.high);
  std::vector<Image> current(nviews), small_masks(nviews);
  std::vector<const Image*> small_mask_ptrs(nviews, nullptr);
  std::vector<Camera> small_cameras(cameras.begin(), cameras.end());
  std::vector<StylizeImageOptions> view_filter(nviews);
  std::vector<StructureTensorOptions> view_tensor(nviews, options.tensor);
  VertexViews small_views = views;
  {
    ScopedStage stage(run, "view_resize");
    std::vector<Eigen::Vector2f> factor(nviews, Eigen::Vector2f::Ones());
    for (std::size_t j = 0; j < nviews; ++j) {
      const Camera& cam = cameras[j];
      double s = 1.0;
      if (options.tensor_max_width > 0 && cam.width > options.tensor_max_width)
        s = double(options.tensor_max_width) / cam.width;
      const int w = std::max(1, int(std::lround(cam.width * s))), h = std::max(1, int(std::lround(cam.height * s)));
      factor[j] = Eigen::Vector2f(float(double(w) / cam.width), float(double(h) / cam.height));
      small_cameras[j] = cam.resized(w, h);
      current[j] = s < 1.0 ? resize_area(images[j], w, h) : images[j];
      if (mask_ptrs[j]) {
        small_masks[j] = s < 1.0 ? resize_area(*mask_ptrs[j], w, h) : *mask_ptrs[j];
        for (float& m : small_masks[j].data) m = m > 0.5f ? 1.f : 0.f;
        small_mask_ptrs[j] = &small_masks[j];
      }
      StylizeImageOptions& f = view_filter[j];
      f.tensor.sigma_d = options.tensor.sigma_d * s;
      f.lic = options.lic;
      f.lic.sigma_t = options.lic.sigma_t * s;
      f.shock.sigma_g = std::max(0.3, options.shock.sigma_g * s);
      f.shock.radius = options.shock.radius * s;
      f.iterations = 1;
      f.antialias_sigma_px = 0;
      view_tensor[j].sigma_d = options.tensor.sigma_d * s;
    }
    for (ViewSample& sample : small_views.samples) sample.pixel = sample.pixel.cwiseProduct(factor[sample.view]);
  }
  MeshFilterField field{mesh, topology, result.tensors, views.pixel_size, &active};
  field.step = mean_edge_length(mesh);
  std::vector<float> beta(nv, 0.f);
  std::int64_t gathered = 0;
  for (int it = 0; it < options.iterations; ++it) {
    std::vector<Image> tensors(nviews);
    {
      ScopedStage stage(run, "view_tensors");
      for (std::size_t j = 0; j < nviews; ++j) tensors[j] = structure_tensor(current[j], view_tensor[j]);
    }
    {
      ScopedStage stage(run, "transfer");
      result.tensors = transfer_tensors(mesh, small_cameras, tensors, small_views);
    }
    progress.advance();
    {
      ScopedStage stage(run, "gathering");
      GatheringResult g = directional_gathering(mesh, topology, result.tensors, high, kChannels, options.gathering,
                                                &active, &views.pixel_size);
      high = std::move(g.values);
      beta = std::move(g.beta);
      gathered += std::int64_t(g.num_updated);
    }
    progress.advance();
    {
      ScopedStage stage(run, "lic");
      std::vector<float> weights(nv);
      for (std::size_t v = 0; v < nv; ++v) weights[v] = std::clamp(1.f - beta[v], 0.f, 1.f);
      high = mesh_line_integral_convolution(field, high, kChannels, options.lic, &weights);
    }
    {
      ScopedStage stage(run, "shock");
      high = mesh_shock_filter(field, high, kChannels, kValue, options.shock);
    }
    progress.advance();
    if (options.couple_views && it + 1 < options.iterations) {
      ScopedStage stage(run, "view_stylize");
      for (std::size_t j = 0; j < nviews; ++j)
        current[j] = stylize_image(current[j], view_filter[j], small_mask_ptrs[j]);
    }
    progress.advance();
  }
  run->set_counter("gathered_vertices", gathered);
  double beta_sum = 0;
  std::size_t beta_count = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (active[v]) beta_sum += beta[v], ++beta_count;
  run->set_metric("mean_beta", beta_count ? beta_sum / double(beta_count) : 0.0);
  if (options.antialias_sigma_px > 0) {
    ScopedStage stage(run, "antialias");
    LicOptions aa = options.lic;
    aa.sigma_t = options.antialias_sigma_px;
    aa.adapt_to_anisotropy = false;
    high = mesh_line_integral_convolution(field, high, kChannels, aa);
  }
  progress.advance();

  // Non-hair vertices keep the plain initialization; unseen ones are filled.
  std::vector<Eigen::Vector3f> low = colors.low, styl_high(nv);
  for (std::size_t v = 0; v < nv; ++v) styl_high[v] = active[v] ? at(high, v) : plain_high[v];
  {
    ScopedStage stage(run, "fill");
    std::vector<char> known(nv);
    for (std::size_t v = 0; v < nv; ++v) known[v] = views.seen(v);
    std::vector<Eigen::Vector3f> plain_low = low;
    std::vector<Eigen::Vector3f>* fields[] = {&low, &styl_high, &plain_low, &plain_high};
    const Eigen::Vector3f zero = Eigen::Vector3f::Zero();
    const Eigen::Vector3f fallback[] = {mean_low, zero, mean_low, zero};
    const std::size_t left = fill_unseen(topology, known, fields, fallback);
    result.plain.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) result.plain[v] = disc_to_linear_rgb(plain_low[v] + plain_high[v]);
    if (left) run->add_event("fill.uncolored", {{"vertices", std::int64_t(left)}});
  }
  progress.advance();

  // 8. Geometry.
  std::size_t limited = 0;
  if (options.geometry && hair_count > 0) {
    ScopedStage stage(run, "geometry");
    std::vector<float> value(nv);
    for (std::size_t v = 0; v < nv; ++v) value[v] = active[v] ? styl_high[v].z() : 0.f;
    std::vector<float> d = wisp_displacements(mesh, topology, value, result.tensors, views.pixel_size, active,
                                              report.mm_per_unit, options.displacement);
    if (options.displacement_smoothing_px > 0) {
      LicOptions smooth = options.lic;
      smooth.sigma_t = options.displacement_smoothing_px;
      smooth.adapt_to_anisotropy = false;
      d = mesh_line_integral_convolution(field, d, 1, smooth);
    }
    // Limited where it would self-intersect, fold or degenerate, and where a
    // wall would get thinner than the print's minimum (narrow deep wisps,
    // stripes converging at a crown, are fins no print holds).
    const double min_wall = PrintabilityOptions{}.min_wall_mm / report.mm_per_unit;
    DisplacementResult displaced = displace_along_normals(mesh, d, options.displacement, min_wall);
    limited = displaced.limited_vertices;
    double sum_d = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (result.hair[v]) sum_d += std::abs(displaced.displacements[v]);
    run->set_metric("max_displacement_mm", displaced.max_displacement * report.mm_per_unit);
    run->set_metric("mean_abs_displacement_mm", sum_d / double(hair_count) * report.mm_per_unit);
    mesh.positions = std::move(displaced.mesh.positions);
    mesh.compute_vertex_normals();
    if (limited) run->add_event("geometry.limited", {{"vertices", std::int64_t(limited)}});
    progress.advance();
  }
  run->set_counter("limited_vertices", std::int64_t(limited));

  // 9. Output colors.
  mesh.colors.resize(nv);
  const float b = float(options.blend);
  for (std::size_t v = 0; v < nv; ++v)
    mesh.colors[v] = b * disc_to_linear_rgb(low[v] + styl_high[v]) + (1.f - b) * result.plain[v];
  {
    ScopedStage stage(run, "check");
    PrintabilityOptions check;
    check.print_height_mm = options.print_height_mm;
    report.check = check_printability(mesh, check);
  }
  progress.advance();
  progress.finish();
  result.mesh = std::move(mesh);
  report.total_seconds = total.seconds();
  return result;
}

}  // namespace hairfab
