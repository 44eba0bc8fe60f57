#include "hairfab/orient/orientation_field.h"

#include <tbb/task_arena.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr double kPi = 3.14159265358979323846;

// exp(x) for -4e6 < x <= 0 to ~3e-7 relative (0 below -87), branch-free so
// that the spectrum loops vectorise (two exponentials per frequency per
// orientation: libm's expf would cost as much as the inverse DFTs; even a
// std::max keeps GCC from vectorising with SSE2, hence the integer mask).
inline float fast_exp_neg(float x) {
  const float t = x * 1.44269504088896341f;  // log2(e): exp(x) = 2^t
  // Round to nearest by the 1.5 * 2^23 trick (no branch, no SSE4 floor):
  // t = n + f with f in [-0.5, 0.5], n in the low bits of `shifted`.
  constexpr float kMagic = 12582912.f;
  const float shifted = t + kMagic;
  const float n = shifted - kMagic;
  const float f = t - n;
  const std::int32_t ni = std::bit_cast<std::int32_t>(shifted) - std::bit_cast<std::int32_t>(kMagic);
  // 2^f = exp(f ln 2) on [-0.5, 0.5], Taylor to degree 6 (error < 3e-7).
  float p = 1.5403530e-4f;
  p = p * f + 1.3333558e-3f;
  p = p * f + 9.6181291e-3f;
  p = p * f + 5.5504109e-2f;
  p = p * f + 2.4022651e-1f;
  p = p * f + 6.9314718e-1f;
  p = p * f + 1.f;
  const std::int32_t e = ni + 127;  // the biased exponent; <= 0: underflow
  return p * std::bit_cast<float>((e & ~(e >> 31)) << 23);
}

// Constants of the closed-form spectrum of one K_theta.
struct Kernel {
  float a, b, c;  // 2 pi^2 s^2, 2 pi^2 (r s)^2, 2 pi^2 s_v^2
  float gain;     // 1 / peak of the DoG's spectrum: F is an amplitude
  float cos_t, sin_t;
  // K^ at pixel frequency (fx, fy) in cycles per pixel.
  float operator()(float fx, float fy) const {
    const float fu = fx * sin_t + fy * cos_t;  // across
    const float fv = fx * cos_t - fy * sin_t;  // along
    const float u2 = fu * fu, along = -c * fv * fv;
    return gain * (fast_exp_neg(along - a * u2) - fast_exp_neg(along - b * u2));
  }
};

Kernel make_kernel(const OrientationFieldOptions& o, double theta) {
  Kernel k;
  const double s2 = 2 * kPi * kPi * o.sigma_across_px * o.sigma_across_px;
  const double r2 = o.dog_ratio * o.dog_ratio;
  k.a = float(s2);
  k.b = float(s2 * r2);
  k.c = float(2 * kPi * kPi * o.sigma_along_px * o.sigma_along_px);
  // exp(-g) - exp(-r^2 g) peaks at g = ln(r^2) / (r^2 - 1).
  const double g = std::log(r2) / (r2 - 1);
  k.gain = float(1.0 / (std::exp(-g) - std::exp(-r2 * g)));
  // Strand direction (cos t, -sin t) in pixels (y down): counter-clockwise on screen.
  k.cos_t = float(std::cos(theta));
  k.sin_t = float(std::sin(theta));
  return k;
}

// The DoG's peak frequency across the strand, cycles per pixel.
double peak_frequency(const OrientationFieldOptions& o) {
  const double r2 = o.dog_ratio * o.dog_ratio;
  const double g = std::log(r2) / (r2 - 1);
  return std::sqrt(g / (2 * kPi * kPi)) / o.sigma_across_px;
}

// out = spec * K^ for a real DFT spectrum in OpenCV's CCS packing (rows M
// and columns N both even): K^ is real, so every stored real or imaginary
// part is scaled by the kernel at its frequency. `row` is scratch of N / 2
// floats (the kernel along one row first, a loop the compiler vectorises).
void multiply_ccs(const cv::Mat& spec, cv::Mat& out, const Kernel& kernel, std::vector<float>& row) {
  const int rows = spec.rows, cols = spec.cols, half = cols / 2;
  const float inv_rows = 1.f / float(rows), inv_cols = 1.f / float(cols);
  row.resize(half);
  for (int i = 0; i < rows; ++i) {
    const float* s = spec.ptr<float>(i);
    float* o = out.ptr<float>(i);
    // Columns 1..N-2: Y(i, j) for j = 1..N/2-1 as (re, im) pairs, i the full
    // signed row frequency.
    const float fy = float(i <= rows / 2 ? i : i - rows) * inv_rows;
    float* k = row.data();
    for (int j = 1; j < half; ++j) k[j] = kernel(float(j) * inv_cols, fy);
    for (int j = 1; j < half; ++j) {
      o[2 * j - 1] = s[2 * j - 1] * k[j];
      o[2 * j] = s[2 * j] * k[j];
    }
    // Columns 0 and N-1 (frequencies 0 and 1/2 across): Y(0), then
    // (re, im) of Y(1), Y(2), ... down the rows, the last row Y(M/2).
    const float fy0 = float((i + 1) / 2) * inv_rows;
    o[0] = s[0] * kernel(0.f, fy0);
    o[cols - 1] = s[cols - 1] * kernel(0.5f, fy0);
  }
}

int even_dft_size(int n) {
  int m = cv::getOptimalDFTSize(n);
  while (m % 2) m = cv::getOptimalDFTSize(m + 1);
  return m;
}

// The running state of one thread's share of the bank, per pixel.
struct Partial {
  std::vector<float> best, left, right;
  std::vector<int> index;
  // sum F, F cos 2t, F sin 2t, F^2, F^2 cos 2t, F^2 sin 2t.
  std::vector<float> m0, mc, ms, q0, qc, qs;
  explicit Partial(std::size_t n)
      : best(n, -1.f), left(n, 0.f), right(n, 0.f), index(n, 0),
        m0(n, 0.f), mc(n, 0.f), ms(n, 0.f), q0(n, 0.f), qc(n, 0.f), qs(n, 0.f) {}
};

// Confidence before normalisation from the moments (see the header):
// 2 V / F^2 with V = 1/N sum sin^2(t - T) (F_t - F)^2, sum cos 2t = sum
// sin 2t = 0 over the bank.
float raw_confidence(float fmax, float theta, int n, float m0, float mc, float ms, float q0, float qc, float qs) {
  if (!(fmax > 0.f)) return 0.f;
  const float c2 = std::cos(2 * theta), s2 = std::sin(2 * theta);
  const double sum = 0.5 * (double(n) * fmax * fmax - 2.0 * fmax * (m0 - c2 * mc - s2 * ms) + (q0 - c2 * qc - s2 * qs));
  const double v = 2.0 * sum / (double(n) * fmax * fmax);
  return float(std::clamp(v, 0.0, 1.0));
}

// The raw confidence of an ideal grating at the DoG's peak frequency, the
// bank's own response profile F(t) = |K^| at that frequency turned by t.
float reference_confidence(const OrientationFieldOptions& o) {
  const int n = o.orientations;
  const double f = peak_frequency(o);
  double m0 = 0, mc = 0, ms = 0, q0 = 0, qc = 0, qs = 0, fmax = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * kPi / n;
    // A grating whose stripes run at angle 0 (varying along y).
    const Kernel kernel = make_kernel(o, t);
    const double r = std::abs(kernel(0.f, float(f)));
    fmax = std::max(fmax, r);
    m0 += r, mc += r * std::cos(2 * t), ms += r * std::sin(2 * t);
    q0 += r * r, qc += r * r * std::cos(2 * t), qs += r * r * std::sin(2 * t);
  }
  return std::max(1e-6f, raw_confidence(float(fmax), 0.f, n, float(m0), float(mc), float(ms), float(q0),
                                        float(qc), float(qs)));
}

void check_finite(const Image& image, const char* name) {
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < image.channels; ++c) {
        const float v = image.at(x, y, c);
        if (!std::isfinite(v))
          throw InvalidData(std::string(name) + " pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") channel " + std::to_string(c) + " is " + (std::isnan(v) ? "NaN" : "infinite"));
      }
}

void check_image(const Image& image, const Image* mask) {
  if (image.empty() || image.width <= 0 || image.height <= 0 || image.channels <= 0)
    throw InvalidArgument("image", "is empty");
  if (mask && (mask->width != image.width || mask->height != image.height || mask->channels < 1))
    throw InvalidArgument("mask", "is " + std::to_string(mask->width) + "x" + std::to_string(mask->height) +
                                      ", the image " + std::to_string(image.width) + "x" +
                                      std::to_string(image.height));
  check_finite(image, "image");
}

// The field of a checked grey image.
Image field_of_grey(const Image& grey, const Image* mask, const OrientationFieldOptions& o) {
  const int w = grey.width, h = grey.height, n = o.orientations;
  const std::size_t pixels = std::size_t(w) * h;
  Image out(w, h, 3);

  auto in_mask = [&](std::size_t p) { return !mask || mask->data[p * mask->channels] > 0.5f; };
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (std::size_t p = 0; p < pixels; ++p)
    if (in_mask(p)) lo = std::min(lo, grey.data[p]), hi = std::max(hi, grey.data[p]);
  if (!(hi > lo)) {  // flat (or nothing in the mask): no orientation anywhere
    for (std::size_t p = 0; p < pixels; ++p) out.data[p * 3 + 2] = in_mask(p) ? 1.f : 0.f;
    return out;
  }
  // The float DFT's round-off is ~1e-7 of the largest grey value: responses
  // near it are noise, whatever their pattern across the bank.
  const float floor = std::max(float(o.min_response) * (hi - lo), 1e-5f * std::max(std::abs(lo), std::abs(hi)));

  // Mirrored padding beyond the kernels' reach (3 sigma), to an even fast size.
  const int reach = int(std::ceil(3 * std::max(o.sigma_along_px, o.sigma_across_px * o.dog_ratio)));
  const int cols = even_dft_size(w + 2 * reach), rows = even_dft_size(h + 2 * reach);
  const cv::Mat src(h, w, CV_32F, const_cast<float*>(grey.data.data()));
  cv::Mat padded;
  cv::copyMakeBorder(src, padded, reach, rows - h - reach, reach, cols - w - reach, cv::BORDER_REFLECT_101);
  cv::Mat spectrum;
  cv::dft(padded, spectrum, 0);

  const int parts = std::clamp(tbb::this_task_arena::max_concurrency(), 1, n);
  std::vector<Partial> partial;
  partial.reserve(parts);
  for (int t = 0; t < parts; ++t) partial.emplace_back(pixels);
  // Responses are made `batch` orientations at a time and then folded into
  // the per-pixel state in one pass: the state (11 floats a pixel) is far
  // larger than the caches, so touching it once per orientation would make
  // the bank memory-bound.
  constexpr int batch = 8;
  parallel_for(0, std::size_t(parts), [&](std::size_t t) {
    Partial& s = partial[t];
    const int k0 = int(std::int64_t(n) * int(t) / parts), k1 = int(std::int64_t(n) * (int(t) + 1) / parts);
    cv::Mat product(rows, cols, CV_32F);
    std::vector<float> scratch;
    // The padded responses of the step before the batch (for `left`) and
    // of the batch.
    std::vector<cv::Mat> full(batch + 1);
    full[0] = cv::Mat::zeros(rows, cols, CV_32F);
    // Steps k0-1 .. k1: one bin either side of the share, for the parabola's
    // neighbours (bin -1 is N-1: the bank is cyclic).
    for (int first = k0 - 1; first <= k1; first += batch) {
      const int count = std::min(batch, k1 + 1 - first);
      for (int j = 0; j < count; ++j) {
        const int k = ((first + j) % n + n) % n;
        multiply_ccs(spectrum, product, make_kernel(o, k * kPi / n), scratch);
        cv::dft(product, full[j + 1], cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
      }
      parallel_for(0, std::size_t(h), [&](std::size_t y) {
        const std::size_t base = y * w;
        float* best = &s.best[base];
        float* left = &s.left[base];
        float* right = &s.right[base];
        int* index = &s.index[base];
        float *m0 = &s.m0[base], *mc = &s.mc[base], *ms = &s.ms[base];
        float *q0 = &s.q0[base], *qc = &s.qc[base], *qs = &s.qs[base];
        for (int j = 0; j < count; ++j) {
          const int step = first + j, k = ((step % n) + n) % n;
          const float* now = full[j + 1].ptr<float>(int(y) + reach) + reach;
          const float* before = full[j].ptr<float>(int(y) + reach) + reach;
          // The bin after the maximum gives its right neighbour.
          if (step - 1 >= k0 && step - 1 < k1) {
            const int kprev = (k + n - 1) % n;
            for (int x = 0; x < w; ++x) right[x] = index[x] == kprev ? std::abs(now[x]) : right[x];
          }
          if (step < k0 || step >= k1) continue;
          const double theta = k * kPi / n;
          const float c2 = float(std::cos(2 * theta)), s2 = float(std::sin(2 * theta));
          // Branch-free selects: the loop vectorises.
          for (int x = 0; x < w; ++x) {
            const float r = std::abs(now[x]), l = std::abs(before[x]);
            const bool up = r > best[x];
            best[x] = up ? r : best[x];
            index[x] = up ? k : index[x];
            left[x] = up ? l : left[x];
            const float r2 = r * r;
            m0[x] += r, mc[x] += r * c2, ms[x] += r * s2;
            q0[x] += r2, qc[x] += r2 * c2, qs[x] += r2 * s2;
          }
        }
      }, 8);
      std::swap(full[0], full[count]);
    }
  }, 1);

  const float reference = reference_confidence(o);
  parallel_for(0, std::size_t(h), [&](std::size_t y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t p = y * w + x;
      float* px = &out.data[p * 3];
      if (!in_mask(p)) continue;  // all 0
      px[2] = 1.f;
      // The share with the largest maximum (ties: the lowest bin).
      int best = 0;
      for (int t = 1; t < parts; ++t)
        if (partial[t].best[p] > partial[best].best[p]) best = t;
      const Partial& s = partial[best];
      const float fmax = s.best[p], l = s.left[p], r = s.right[p];
      const float curvature = l - 2 * fmax + r;
      const float offset = curvature < 0 ? std::clamp(0.5f * (l - r) / curvature, -0.5f, 0.5f) : 0.f;
      float theta = float((s.index[p] + offset) * kPi / n);
      if (theta < 0) theta += float(kPi);
      if (theta >= float(kPi)) theta -= float(kPi);
      if (!(theta >= 0.f && theta < float(kPi))) theta = 0.f;
      px[0] = theta;
      if (!(fmax > floor)) continue;
      float m[6] = {0, 0, 0, 0, 0, 0};
      for (const Partial& q : partial) {
        m[0] += q.m0[p], m[1] += q.mc[p], m[2] += q.ms[p];
        m[3] += q.q0[p], m[4] += q.qc[p], m[5] += q.qs[p];
      }
      const float raw = raw_confidence(fmax, theta, n, m[0], m[1], m[2], m[3], m[4], m[5]);
      px[1] = std::clamp(raw / reference, 0.f, 1.f);
    }
  }, 16);
  return out;
}

}  // namespace

void OrientationFieldOptions::validate() const { validate_fields(*this, "orient"); }

Image orientation_luminance(const Image& image) {
  if (image.empty() || image.width <= 0 || image.height <= 0 || image.channels <= 0)
    throw InvalidArgument("image", "is empty");
  Image grey(image.width, image.height, 1);
  const std::size_t pixels = std::size_t(image.width) * image.height;
  const int nc = image.channels;
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* v = &image.data[p * nc];
    grey.data[p] = nc >= 3 ? 0.2126f * v[0] + 0.7152f * v[1] + 0.0722f * v[2] : v[0];
  }
  return grey;
}

Image orientation_field(const Image& image, const Image* mask, const OrientationFieldOptions& options) {
  options.validate();
  check_image(image, mask);
  return field_of_grey(orientation_luminance(image), mask, options);
}

std::vector<Image> orientation_pyramid(const Image& image, const Image* mask, const OrientationFieldOptions& options) {
  options.validate();
  check_image(image, mask);
  const int scale = 1 << (options.levels - 1);
  const int top_w = (image.width + scale - 1) / scale, top_h = (image.height + scale - 1) / scale;
  if (top_w < 8 || top_h < 8)
    throw InvalidArgument("orient.levels",
                          std::to_string(options.levels) + " levels of a " + std::to_string(image.width) + "x" +
                              std::to_string(image.height) + " image leave a " + std::to_string(top_w) + "x" +
                              std::to_string(top_h) + " top level (at least 8x8 needed)");
  Image grey = orientation_luminance(image);
  Image level_mask;
  if (mask) {  // the first channel, as a 0/1 coverage to average
    level_mask = Image(mask->width, mask->height, 1);
    for (std::size_t p = 0; p < level_mask.data.size(); ++p)
      level_mask.data[p] = mask->data[p * mask->channels] > 0.5f ? 1.f : 0.f;
  }
  std::vector<Image> levels;
  for (int l = 0; l < options.levels; ++l) {
    if (l > 0) {
      const int w = (grey.width + 1) / 2, h = (grey.height + 1) / 2;  // ceil(w / 2^l) by induction
      grey = resize_area(grey, w, h);
      if (mask) level_mask = resize_area(level_mask, w, h);  // > 0.5: more than half is hair
    }
    levels.push_back(field_of_grey(grey, mask ? &level_mask : nullptr, options));
  }
  return levels;
}

Image orientation_complex(const Image& field) {
  if (field.channels != 3) throw InvalidArgument("field", "must have 3 channels (angle, confidence, valid)");
  Image out(field.width, field.height, 2);
  const std::size_t pixels = std::size_t(field.width) * field.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* f = &field.data[p * 3];
    const float weight = f[2] > 0.5f ? f[1] : 0.f;
    out.data[p * 2] = weight * std::cos(2 * f[0]);
    out.data[p * 2 + 1] = weight * std::sin(2 * f[0]);
  }
  return out;
}

}  // namespace hairfab
