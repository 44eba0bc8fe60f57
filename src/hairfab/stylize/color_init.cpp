#include "hairfab/stylize/color_init.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/core/color_space.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

// A 3-channel float Image as a cv::Mat header on its data (no copy).
cv::Mat as_mat(Image& image) { return cv::Mat(image.height, image.width, CV_32FC3, image.data.data()); }

cv::Mat blur(const cv::Mat& in, double sigma) {
  cv::Mat out;
  cv::GaussianBlur(in, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_REPLICATE);
  return out;
}

void require_band(const Image& band, const Camera& camera, const std::string& name) {
  if (band.empty() || band.channels != 3 || band.width != camera.width || band.height != camera.height ||
      band.data.size() != std::size_t(band.width) * band.height * 3)
    throw InvalidArgument(name, "must be " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                                    " with 3 channels (its camera's size, disc HSV), got " +
                                    std::to_string(band.width) + "x" + std::to_string(band.height) + " with " +
                                    std::to_string(band.channels));
}

void require_well_formed(const VertexViews& views, std::size_t num_cameras) {
  const std::size_t nv = views.best.size();
  if (views.pixel_size.size() != nv)
    throw InvalidArgument("views", "pixel_size has " + std::to_string(views.pixel_size.size()) +
                                       " entries for " + std::to_string(nv) + " vertices");
  if (nv == 0 && views.offsets.empty() && views.samples.empty()) return;
  if (views.offsets.size() != nv + 1 || views.offsets.front() != 0 || views.offsets.back() != views.samples.size())
    throw InvalidArgument("views", "offsets must have #V + 1 entries from 0 to the number of samples");
  for (std::size_t v = 0; v < nv; ++v) {
    if (views.offsets[v + 1] < views.offsets[v])
      throw InvalidArgument("views", "offsets decrease at vertex " + std::to_string(v));
    const std::int32_t b = views.best[v];
    if (b < -1 || (b >= 0 && (std::uint32_t(b) < views.offsets[v] || std::uint32_t(b) >= views.offsets[v + 1])) ||
        (b == -1 && views.offsets[v + 1] != views.offsets[v]))
      throw InvalidArgument("views", "best of vertex " + std::to_string(v) + " is not one of its samples");
  }
  for (std::size_t k = 0; k < views.samples.size(); ++k) {
    const ViewSample& s = views.samples[k];
    if (s.view >= num_cameras)
      throw InvalidArgument("views", "sample " + std::to_string(k) + " names view " + std::to_string(s.view) +
                                         " of " + std::to_string(num_cameras));
    if (!(s.weight > 0.f) || !std::isfinite(s.weight) || !s.pixel.allFinite())
      throw InvalidArgument("views", "sample " + std::to_string(k) + " has a non-positive weight or a non-finite pixel");
  }
}

Eigen::Vector3f sample_at(const Image& band, const Eigen::Vector2f& pixel) {
  Eigen::Vector3f c;
  // COLMAP pixel -> index space (pixel (i, j)'s centre at (i, j)).
  sample_bilinear(band, pixel.x() - 0.5f, pixel.y() - 0.5f, c.data());
  return c;
}

}  // namespace

ViewBands split_view_bands(const Image& rgb, const ColorBandOptions& options, const Image* mask) {
  validate_fields(options, "colors");
  if (rgb.empty() || rgb.width <= 0 || rgb.height <= 0 || rgb.channels <= 0 ||
      rgb.data.size() != std::size_t(rgb.width) * rgb.height * rgb.channels)
    throw InvalidArgument("image", "is empty or its data does not match its size");
  if (mask) require_same_size(rgb, *mask, "mask", 1);
  const int w = rgb.width, h = rgb.height, nc = rgb.channels;
  for (std::size_t i = 0; i < rgb.data.size(); ++i)
    if (!std::isfinite(rgb.data[i]))
      throw InvalidArgument("image", "has a non-finite value at pixel (" +
                                         std::to_string(i / nc % w) + ", " + std::to_string(i / nc / w) + ")");

  ViewBands out;
  Image disc(w, h, 3);
  parallel_for(0, std::size_t(h), [&](std::size_t y) {
    for (int x = 0; x < w; ++x) {
      const int yi = int(y);
      const Eigen::Vector3f c = nc >= 3 ? Eigen::Vector3f(rgb.at(x, yi, 0), rgb.at(x, yi, 1), rgb.at(x, yi, 2))
                                        : Eigen::Vector3f::Constant(rgb.at(x, yi, 0));
      const Eigen::Vector3f d = rgb_to_hsv_disc(c);
      for (int k = 0; k < 3; ++k) disc.at(x, yi, k) = d[k];
    }
  }, 16);

  if (options.dog_sigma_px == 0) {
    out.low = disc;
  } else if (!mask) {
    out.low = Image(w, h, 3);
    cv::GaussianBlur(as_mat(disc), as_mat(out.low), cv::Size(0, 0), options.dog_sigma_px, options.dog_sigma_px,
                     cv::BORDER_REPLICATE);
  } else {
    // Normalised convolution on each side of the mask: G * (m I) / G * m
    // inside, the same with 1 - m outside. Four blurs, not two plus
    // differences: 1 - G * m loses float precision where it is small.
    const double sigma = options.dog_sigma_px;
    cv::Mat inside(h, w, CV_32F), outside(h, w, CV_32F);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float m = mask->at(x, y) > 0.5f ? 1.f : 0.f;
        inside.at<float>(y, x) = m;
        outside.at<float>(y, x) = 1.f - m;
      }
    const cv::Mat image = as_mat(disc);
    cv::Mat in3, out3;
    cv::merge(std::vector<cv::Mat>{inside, inside, inside}, in3);
    cv::merge(std::vector<cv::Mat>{outside, outside, outside}, out3);
    const cv::Mat num_in = blur(image.mul(in3), sigma), num_out = blur(image.mul(out3), sigma);
    const cv::Mat den_in = blur(inside, sigma), den_out = blur(outside, sigma);
    out.low = Image(w, h, 3);
    parallel_for(0, std::size_t(h), [&](std::size_t yy) {
      const int y = int(yy);
      for (int x = 0; x < w; ++x) {
        const bool in = inside.at<float>(y, x) > 0.5f;
        const float den = in ? den_in.at<float>(y, x) : den_out.at<float>(y, x);
        const cv::Vec3f num = in ? num_in.at<cv::Vec3f>(y, x) : num_out.at<cv::Vec3f>(y, x);
        // The pixel's own weight keeps den > 0; the guard is for the
        // underflow of a tiny kernel centre at huge sigma.
        for (int k = 0; k < 3; ++k) out.low.at(x, y, k) = den > 1e-20f ? num[k] / den : disc.at(x, y, k);
      }
    }, 16);
  }
  out.high = Image(w, h, 3);
  for (std::size_t i = 0; i < disc.data.size(); ++i) out.high.data[i] = disc.data[i] - out.low.data[i];
  return out;
}

VertexColors initialize_vertex_colors(const VertexViews& views, std::span<const Camera> cameras,
                                      std::span<const ViewBands> bands, const ColorBandOptions& options) {
  validate_fields(options, "colors");
  if (bands.size() != cameras.size())
    throw InvalidArgument("bands", "must be one per camera (" + std::to_string(cameras.size()) + "), got " +
                                       std::to_string(bands.size()));
  for (std::size_t j = 0; j < bands.size(); ++j) {
    require_band(bands[j].low, cameras[j], "bands[" + std::to_string(j) + "].low");
    require_band(bands[j].high, cameras[j], "bands[" + std::to_string(j) + "].high");
  }
  require_well_formed(views, cameras.size());

  const std::size_t nv = views.num_vertices();
  VertexColors out;
  out.low.assign(nv, Eigen::Vector3f::Zero());
  out.high.assign(nv, Eigen::Vector3f::Zero());
  out.equalization.assign(nv, 0.f);
  const float max_eq = static_cast<float>(options.max_equalization);
  const float boost = static_cast<float>(options.high_boost);
  parallel_for(0, nv, [&](std::size_t v) {
    if (!views.seen(v)) return;
    // Eq. 1 on each disc channel: hue and saturation average as a chroma
    // point, so reds either side of hue 0 stay red.
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    float weight = 0.f;
    for (const ViewSample& s : views.of(v)) {
      sum += s.weight * sample_at(bands[s.view].low, s.pixel);
      weight += s.weight;
    }
    const Eigen::Vector3f low = sum / weight;  // weight > 0: a seen vertex has a sample of weight > 0
    const ViewSample& best = views.best_sample(v);
    const float l = low.z(), l_best = sample_at(bands[best.view].low, best.pixel).z();
    Eigen::Vector3f high = sample_at(bands[best.view].high, best.pixel);
    // Eq. 2 with 1/xi where l is darker: max / min >= 1, clamped.
    const float hi = std::max(l, l_best), lo = std::min(l, l_best);
    float factor = 1.f;
    if (hi > 0.f) factor = lo * max_eq <= hi ? max_eq : hi / lo;
    high.z() *= factor;
    out.low[v] = low;
    out.high[v] = boost * high;
    out.equalization[v] = factor;
  }, 256);
  return out;
}

}  // namespace hairfab
