#include "hairfab/orient/structure_tensor.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr float kPi = 3.14159265358979f;

}  // namespace

LocalOrientation local_orientation(float e, float f, float g) {
  LocalOrientation o;
  const float trace = e + g;
  const float root = std::sqrt((e - g) * (e - g) + 4.f * f * f);
  o.lambda1 = std::max(0.f, 0.5f * (trace + root));
  o.lambda2 = std::max(0.f, 0.5f * (trace - root));
  if (!(root > 1e-12f * std::max(trace, 1e-30f)) || !(trace > 0.f)) {
    // Isotropic (or flat): no preferred direction; the default axes.
    o.anisotropy = 0.f;
  } else {
    // Eigenvector of lambda1 from whichever row is better conditioned.
    Eigen::Vector2f v = e >= g ? Eigen::Vector2f(o.lambda1 - g, f) : Eigen::Vector2f(f, o.lambda1 - e);
    o.gradient = v.normalized();
    o.anisotropy = (o.lambda1 - o.lambda2) / (o.lambda1 + o.lambda2);
  }
  o.tangent = {-o.gradient.y(), o.gradient.x()};
  // Screen angle: y down in pixels, so counter-clockwise on screen is -y.
  float a = std::atan2(-o.tangent.y(), o.tangent.x());
  if (a < 0.f) a += kPi;
  if (a >= kPi) a -= kPi;
  o.angle = a;
  return o;
}

Image structure_tensor(const Image& image, const StructureTensorOptions& options) {
  validate_fields(options, "tensor");
  if (image.empty() || image.width <= 0 || image.height <= 0 || image.channels <= 0)
    throw InvalidArgument("image", "is empty");
  const int w = image.width, h = image.height, nc = image.channels;
  cv::Mat e = cv::Mat::zeros(h, w, CV_32F), f = e.clone(), g = e.clone();
  const cv::Mat all(h, w, CV_MAKETYPE(CV_32F, nc), const_cast<float*>(image.data.data()));
  std::vector<cv::Mat> planes;
  cv::split(all, planes);
  for (const cv::Mat& c : planes) {
    cv::Mat dx, dy;
    // Sobel / 8: a ramp of slope 1 has derivative 1.
    cv::Sobel(c, dx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
    cv::Sobel(c, dy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
    e += dx.mul(dx);
    f += dx.mul(dy);
    g += dy.mul(dy);
  }
  cv::Mat tensor;
  cv::merge(std::vector<cv::Mat>{e, f, g}, tensor);
  if (options.sigma_d > 0)
    cv::GaussianBlur(tensor, tensor, cv::Size(0, 0), options.sigma_d, options.sigma_d, cv::BORDER_REPLICATE);
  Image out(w, h, 3);
  std::copy(tensor.ptr<float>(0), tensor.ptr<float>(0) + out.data.size(), out.data.begin());
  return out;
}

LocalOrientation orientation_at(const Image& tensor, float x, float y) {
  // Index space (pixel centres at integers), as sample_bilinear.
  float t[3];
  sample_bilinear(tensor, x, y, t);
  return local_orientation(t[0], t[1], t[2]);
}

Image orientation_map(const Image& tensor) {
  if (tensor.channels != 3) throw InvalidArgument("tensor", "must have 3 channels (E, F, G)");
  Image out(tensor.width, tensor.height, 3);
  parallel_for(0, std::size_t(tensor.height), [&](std::size_t y) {
    for (int x = 0; x < tensor.width; ++x) {
      const float e = tensor.at(x, int(y), 0), f = tensor.at(x, int(y), 1), g = tensor.at(x, int(y), 2);
      const LocalOrientation o = local_orientation(e, f, g);
      out.at(x, int(y), 0) = o.angle;
      out.at(x, int(y), 1) = o.anisotropy;
      out.at(x, int(y), 2) = (e + g) > 0.f ? 1.f : 0.f;
    }
  });
  return out;
}

}  // namespace hairfab
