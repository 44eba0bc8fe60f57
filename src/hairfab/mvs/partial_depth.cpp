#include "hairfab/mvs/partial_depth.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/mvs/depth_labels.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/timer.h"

namespace hairfab {

void orientation_edge_weights(const Image& o, double sigma_o, std::vector<float>& right, std::vector<float>& down) {
  const int w = o.width, h = o.height;
  right.assign(std::size_t(w) * h, 0.f);
  down.assign(std::size_t(w) * h, 0.f);
  const double k = 1.0 / (2 * sigma_o * sigma_o);
  auto weight = [&](int x0, int y0, int x1, int y1) {
    const double da = o.at(x0, y0, 0) - o.at(x1, y1, 0), db = o.at(x0, y0, 1) - o.at(x1, y1, 1);
    return float(std::exp(-(da * da + db * db) * k));
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + 1 < w) right[std::size_t(y) * w + x] = weight(x, y, x + 1, y);
      if (y + 1 < h) down[std::size_t(y) * w + x] = weight(x, y, x, y + 1);
    }
}

namespace {

// Sub-label position of the cost minimum near label l: the parabola through
// (l - 1, l, l + 1); its curvature says how sharp the match is.
void parabola(float cm, float c0, float cp, double& offset, double& curvature) {
  curvature = cm + cp - 2.0 * c0;
  offset = curvature > 1e-9 ? std::clamp(0.5 * (cm - cp) / curvature, -0.5, 0.5) : 0.0;
  curvature = std::max(curvature, 0.0);
}

}  // namespace

PartialDepth partial_depth(const ViewPyramid& reference, const std::vector<const ViewPyramid*>& neighbours,
                           double near, double far, const PartialDepthOptions& options,
                           const std::vector<std::pair<double, double>>* hull) {
  validate_fields(options, "depth");
  if (neighbours.empty()) throw InvalidArgument("neighbours", "a partial depth map needs at least one neighbour");
  const int levels = int(reference.levels.size());  // every level of the pyramid is summed
  if (levels < 1 || reference.masks.size() < std::size_t(levels))
    throw InvalidArgument("reference", "its pyramid has no levels or no masks");
  for (int l = 0; l < levels; ++l)
    require_same_size(reference.levels[l].field, reference.masks[l], "reference mask", 1);
  for (const auto* n : neighbours)
    if (!n || n->levels.size() < std::size_t(levels))
      throw InvalidArgument("neighbours", "a neighbour's pyramid has fewer levels than the reference's");
  const std::vector<double> depths = inverse_depth_labels(near, far, options.labels);
  const int w = reference.levels[0].field.width, h = reference.levels[0].field.height;
  const std::size_t pixels = std::size_t(w) * h;
  PartialDepth result;
  result.near = near, result.far = far;

  Timer timer;
  std::vector<std::uint8_t> active(pixels);
  for (std::size_t i = 0; i < pixels; ++i) active[i] = reference.masks[0].data[i] > 0.5f;
  CostVolume total;
  for (int l = 0; l < levels; ++l) {
    std::vector<OrientationView> views;
    for (const auto* n : neighbours) views.push_back(n->levels[l]);
    CostVolume volume = orientation_cost_volume(reference.levels[l], reference.masks[l], views, depths, options.cost);
    aggregate_costs(volume, reference.levels[l].field, options.aggregation);
    accumulate_upsampled(volume, w, h, active, total);
  }
  result.sweep_seconds = timer.seconds();

  timer = Timer();
  const int labels = options.labels;
  std::vector<float> data(pixels * labels);
  if (hull && hull->size() != pixels) throw InvalidArgument("hull", "needs one interval per reference pixel");
  parallel_for(0, pixels, [&](std::size_t i) {
    for (int l = 0; l < labels; ++l) data[i * labels + l] = std::max(total.cost[l][i], 0.f);
    if (!hull || options.hull_penalty <= 0 || !active[i]) return;
    const auto [first, last] = (*hull)[i];
    if (!(first > 0 && last >= first)) return;
    // A voxel's slack on both sides: the hull is sampled at voxel size.
    const double lo = depth_to_label(first, near, far, labels) - 1, hi = depth_to_label(last, near, far, labels) + 1;
    for (int l = 0; l < labels; ++l)
      if (l < lo || l > hi) data[i * labels + l] += float(options.hull_penalty);
  });
  std::vector<float> right, down;
  orientation_edge_weights(reference.levels[0].field, options.smoothness.sigma_o, right, down);
  const LabelGrid grid = alpha_expansion(w, h, labels, data, active, right, down, options.smoothness.lambda,
                                         options.smoothness.truncation, options.expansion);
  result.energy = grid.energy;
  result.expansion_seconds = timer.seconds();

  timer = Timer();
  // Matching optimum and confidence per pixel.
  std::vector<double> match(pixels, 0), confidence(pixels, 0), label(pixels, -1);
  std::vector<double> curvatures;
  for (std::size_t i = 0; i < pixels; ++i) {
    const int l = grid.labels[i];
    if (!active[i] || l < 0) continue;
    double offset = 0, curvature = 0;
    if (options.refinement.enabled && l > 0 && l + 1 < labels)
      parabola(data[i * labels + l - 1], data[i * labels + l], data[i * labels + l + 1], offset, curvature);
    match[i] = l + offset;
    confidence[i] = curvature;
    label[i] = match[i];
    if (curvature > 0) curvatures.push_back(curvature);
  }
  if (options.refinement.enabled && !curvatures.empty() && options.refinement.iterations > 0) {
    std::nth_element(curvatures.begin(), curvatures.begin() + curvatures.size() / 2, curvatures.end());
    const double scale = 1.0 / std::max(curvatures[curvatures.size() / 2], 1e-12);
    const double ws = options.refinement.surface_weight;
    std::vector<double> next = label;
    for (int it = 0; it < options.refinement.iterations; ++it) {
      parallel_for(0, std::size_t(h), [&](std::size_t yy) {
        const int y = int(yy);
        for (int x = 0; x < w; ++x) {
          const std::size_t i = std::size_t(y) * w + x;
          if (label[i] < 0) continue;
          double sum = 0, weights = 0;
          auto add = [&](std::size_t j, float wpq) {
            // Only neighbours within the truncation: across a depth edge the
            // blend would smear two wisps together.
            if (label[j] < 0 || std::abs(label[j] - label[i]) > options.smoothness.truncation) return;
            sum += wpq * label[j];
            weights += wpq;
          };
          if (x + 1 < w) add(i + 1, right[i]);
          if (x > 0) add(i - 1, right[i - 1]);
          if (y + 1 < h) add(i + w, down[i]);
          if (y > 0) add(i - w, down[i - w]);
          const double wm = confidence[i] * scale;
          // (wm + ws = 0: a flat cost and no surface weight; keep the match, not 0 / 0.)
          next[i] = weights > 0 && wm + ws > 0 ? (wm * match[i] + ws * sum / weights) / (wm + ws) : match[i];
          // Stay within the winning label's cell: the blend refines, it does
          // not re-decide the match.
          next[i] = std::clamp(next[i], grid.labels[i] - 1.0, grid.labels[i] + 1.0);
        }
      });
      std::swap(label, next);
    }
  }
  result.depth = Image(w, h, 1, 0.f);
  result.cost = Image(w, h, 1, 0.f);
  for (std::size_t i = 0; i < pixels; ++i) {
    if (label[i] < 0) continue;
    const double l = std::clamp(label[i], 0.0, double(labels - 1));
    result.depth.data[i] = float(label_to_depth(l, near, far, labels));
    result.cost.data[i] = data[i * labels + grid.labels[i]];
  }
  result.refine_seconds = timer.seconds();
  return result;
}

}  // namespace hairfab
