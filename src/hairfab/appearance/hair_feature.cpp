#include "hairfab/appearance/hair_feature.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hairfab/core/color_space.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {

void HairFeatureOptions::validate() const {
  validate_fields(*this, "feature");
}

namespace {

// The subsample keeps at least this many pixels per cluster (when the mask
// has them): 1 in 50 of a small mask would leave k-means about as many
// points as clusters. With the defaults it binds below 50,000 masked pixels
// (a 640x480 back-of-head render has about 40,000).
constexpr std::size_t kMinSamplesPerCluster = 20;
constexpr std::size_t kMaxSignatureSize = 256;  // HairFeatureOptions::clusters' maximum

// Lab points, structure of arrays.
struct LabPoints {
  std::vector<float> l, a, b;
  explicit LabPoints(std::size_t n) : l(n), a(n), b(n) {}
  std::size_t size() const { return l.size(); }
};

struct Centres {
  std::vector<float> l, a, b;
  std::size_t size() const { return l.size(); }
  void push(float pl, float pa, float pb) {
    l.push_back(pl);
    a.push_back(pa);
    b.push_back(pb);
  }
};

float squared_distance(const LabPoints& p, std::size_t i, const Centres& c, std::size_t k) {
  const float dl = p.l[i] - c.l[k], da = p.a[i] - c.a[k], db = p.b[i] - c.b[k];
  return dl * dl + da * da + db * db;
}

// The nearest centre of point i (the lower index on ties).
std::uint32_t nearest(const LabPoints& p, std::size_t i, const Centres& c) {
  std::uint32_t best = 0;
  float best_d = std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < c.size(); ++k) {
    const float d = squared_distance(p, i, c, k);
    if (d < best_d) {
      best_d = d;
      best = std::uint32_t(k);
    }
  }
  return best;
}

void assign_all(const LabPoints& p, const Centres& c, std::vector<std::uint32_t>& label) {
  parallel_for(
      0, p.size(), [&](std::size_t i) { label[i] = nearest(p, i, c); }, 256);
}

// k-means++ (Arthur and Vassilvitskii 2007): the first seed uniform, each
// next one drawn with probability proportional to D^2, the squared distance
// to the nearest seed so far. Stops early when every point lies on a seed.
Centres kmeans_plus_plus(const LabPoints& p, std::size_t k, Rng& rng) {
  Centres c;
  const std::size_t n = p.size();
  std::size_t pick = std::size_t(rng.index(n));
  std::vector<float> d2(n, std::numeric_limits<float>::infinity());
  while (true) {
    c.push(p.l[pick], p.a[pick], p.b[pick]);
    if (c.size() == k) break;
    double total = 0;
    std::size_t last_positive = n;
    for (std::size_t i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], squared_distance(p, i, c, c.size() - 1));
      total += d2[i];
      if (d2[i] > 0) last_positive = i;
    }
    if (last_positive == n) break;  // fewer distinct colours than clusters
    const double u = rng.uniform() * total;
    double sum = 0;
    pick = last_positive;  // when rounding leaves the running sum short of u
    for (std::size_t i = 0; i < n; ++i) {
      sum += d2[i];
      if (sum > u && d2[i] > 0) {
        pick = i;
        break;
      }
    }
  }
  return c;
}

// Lloyd iterations: assign, then move each centre to its points' mean; a
// centre left without points is removed. Stops when an assignment repeats.
void lloyd(const LabPoints& p, Centres& c, int max_iterations) {
  std::vector<std::uint32_t> label(p.size()), previous;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    assign_all(p, c, label);
    if (label == previous) return;
    // Sums in point order (double): the same bytes whatever the threads.
    std::vector<double> sl(c.size()), sa(c.size()), sb(c.size());
    std::vector<std::size_t> count(c.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::uint32_t k = label[i];
      sl[k] += p.l[i];
      sa[k] += p.a[i];
      sb[k] += p.b[i];
      ++count[k];
    }
    Centres next;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (count[k] > 0)
        next.push(float(sl[k] / count[k]), float(sa[k] / count[k]), float(sb[k] / count[k]));
    // After a removal the labels index other centres: compare afresh.
    if (next.size() == c.size())
      previous.swap(label);
    else
      previous.clear();
    label.resize(p.size());
    c = std::move(next);
  }
}

void require_rgb(const Image& rgb) {
  if (rgb.empty() || rgb.width <= 0 || rgb.height <= 0) throw InvalidArgument("image", "is empty");
  if (rgb.channels != 3)
    throw InvalidArgument("image",
                          "must have 3 channels (RGB), got " + std::to_string(rgb.channels));
}

}  // namespace

Image blue_background_mask(const Image& rgb) {
  require_rgb(rgb);
  const int w = rgb.width, h = rgb.height;
  Image keep(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float r = rgb.at(x, y, 0), g = rgb.at(x, y, 1), b = rgb.at(x, y, 2);
      keep.at(x, y) = (b > g && b > r) ? 0.f : 1.f;
    }
  // 3x3 erosion, separable: the minimum over the row, then over the column.
  Image rows(w, h, 1), out(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      rows.at(x, y) = std::min(
          {keep.at(std::max(x - 1, 0), y), keep.at(x, y), keep.at(std::min(x + 1, w - 1), y)});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out.at(x, y) = std::min(
          {rows.at(x, std::max(y - 1, 0)), rows.at(x, y), rows.at(x, std::min(y + 1, h - 1))});
  return out;
}

ColorSignature hair_color_signature(const Image& rgb, const Image& mask,
                                    const HairFeatureOptions& options) {
  options.validate();
  require_rgb(rgb);
  require_same_size(rgb, mask, "mask", 1);

  std::vector<std::size_t> pixels;  // masked pixel indices, scan order
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    const float m = mask.data[i];
    const auto where = [&] {
      return " at pixel (" + std::to_string(i % rgb.width) + ", " + std::to_string(i / rgb.width) +
             ")";
    };
    if (!std::isfinite(m)) throw InvalidData("hair mask: a non-finite value" + where());
    if (!(m > 0.5f)) continue;
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(rgb.data[3 * i + c]))
        throw InvalidData("hair image: a non-finite value" + where());
    pixels.push_back(i);
  }
  if (pixels.size() < std::size_t(options.min_pixels))
    throw InvalidArgument("mask",
                          "selects " + std::to_string(pixels.size()) +
                              " hair pixels; the feature needs at least feature.min_pixels = " +
                              std::to_string(options.min_pixels));

  LabPoints lab(pixels.size());
  parallel_for(
      0, pixels.size(),
      [&](std::size_t i) {
        const float* p = &rgb.data[3 * pixels[i]];
        const Eigen::Vector3f v = linear_rgb_to_lab(
            {std::clamp(p[0], 0.f, 1.f), std::clamp(p[1], 0.f, 1.f), std::clamp(p[2], 0.f, 1.f)});
        lab.l[i] = v.x();
        lab.a[i] = v.y();
        lab.b[i] = v.z();
      },
      1024);

  const std::size_t k = std::size_t(options.clusters);
  const std::size_t stride = std::clamp<std::size_t>(pixels.size() / (kMinSamplesPerCluster * k), 1,
                                                     std::size_t(options.subsample));
  // One pixel drawn from each run of `stride` masked pixels (scan order):
  // stratified, so the subsample covers the hair evenly, and random, so a
  // pattern of period `stride` cannot alias (a fixed stride would).
  Rng rng(options.seed);
  LabPoints sample((pixels.size() + stride - 1) / stride);
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const std::size_t p = i * stride + rng.index(std::min(stride, pixels.size() - i * stride));
    sample.l[i] = lab.l[p];
    sample.a[i] = lab.a[p];
    sample.b[i] = lab.b[p];
  }

  Centres centres = kmeans_plus_plus(sample, k, rng);
  lloyd(sample, centres, options.max_iterations);

  // Sec. 4.1: the counts n_i over every masked pixel, n'_i = L_i n_i.
  std::vector<std::uint32_t> label(lab.size());
  assign_all(lab, centres, label);
  std::vector<std::size_t> count(centres.size());
  for (const std::uint32_t c : label) ++count[c];
  double total = 0;
  for (std::size_t c = 0; c < centres.size(); ++c) total += double(centres.l[c]) * double(count[c]);
  if (!(total > 0))
    throw InvalidData(
        "hair image: every masked pixel is black (L* = 0), so the luminance-weighted "
        "colour feature has no weight");
  ColorSignature s;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const double weight = double(centres.l[c]) * double(count[c]) / total;
    if (!(weight > 0)) continue;
    s.colors.emplace_back(centres.l[c], centres.a[c], centres.b[c]);
    s.weights.push_back(float(weight));
  }
  return s;
}

void validate_signature(const ColorSignature& s, const std::string& what) {
  if (s.colors.size() != s.weights.size())
    throw InvalidData(what + ": " + std::to_string(s.colors.size()) + " colours but " +
                      std::to_string(s.weights.size()) + " weights");
  if (s.colors.empty()) throw InvalidData(what + ": an empty colour signature");
  if (s.colors.size() > kMaxSignatureSize)
    throw InvalidData(what + ": " + std::to_string(s.colors.size()) + " clusters, at most " +
                      std::to_string(kMaxSignatureSize) + " expected");
  double sum = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::string cluster = what + ": cluster " + std::to_string(i);
    if (!s.colors[i].allFinite()) throw InvalidData(cluster + " has a non-finite Lab colour");
    if (!std::isfinite(s.weights[i]) || s.weights[i] < 0)
      throw InvalidData(cluster + " has weight " + std::to_string(s.weights[i]) +
                        ", a finite number >= 0 expected");
    sum += s.weights[i];
  }
  if (!(std::abs(sum - 1) <= 1e-4))
    throw InvalidData(what + ": the weights sum to " + std::to_string(sum) + ", 1 expected");
}

}  // namespace hairfab
