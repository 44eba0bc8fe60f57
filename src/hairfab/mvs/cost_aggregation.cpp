#include "hairfab/mvs/cost_aggregation.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_filter.hpp>

#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {

void aggregate_costs(CostVolume& volume, const Image& guide, const AggregationOptions& options) {
  validate_fields(options, "aggregation");
  if (!options.enabled || volume.cost.empty()) return;
  if (guide.width != volume.width || guide.height != volume.height || guide.channels < 2)
    throw InvalidArgument("aggregation", "the guide must be a complex orientation image of the volume's size");
  cv::Mat g(volume.height, volume.width, CV_32FC2);
  for (int y = 0; y < volume.height; ++y)
    for (int x = 0; x < volume.width; ++x)
      g.at<cv::Vec2f>(y, x) = {guide.at(x, y, 0), guide.at(x, y, 1)};
  // One filter object per worker: its guide statistics are computed once.
  const cv::Ptr<cv::ximgproc::GuidedFilter> filter =
      cv::ximgproc::createGuidedFilter(g, options.radius, options.epsilon);
  // The guided filter object is not documented as thread-safe; OpenCV's own
  // parallel_for_ inside it uses the cores.
  for (auto& slice : volume.cost) {
    cv::Mat src(volume.height, volume.width, CV_32F, slice.data());
    cv::Mat dst;
    filter->filter(src, dst);
    const float* d = dst.ptr<float>();
    for (std::size_t i = 0; i < slice.size(); ++i) slice[i] = volume.active[i] ? d[i] : 0.f;
  }
}

void accumulate_upsampled(const CostVolume& volume, int width, int height, const std::vector<std::uint8_t>& active,
                          CostVolume& total) {
  if (width < 1 || height < 1 || active.size() != std::size_t(width) * height)
    throw InvalidArgument("cost volume", "the active mask must have " + std::to_string(width) + "x" +
                                             std::to_string(height) + " pixels, got " + std::to_string(active.size()));
  if (total.cost.empty()) {
    total.width = width, total.height = height;
    total.active = active;
    total.cost.assign(volume.cost.size(), std::vector<float>(std::size_t(width) * height, 0.f));
  }
  if (total.width != width || total.height != height || total.cost.size() != volume.cost.size())
    throw InvalidArgument("cost volume", "levels disagree in size or label count");
  parallel_for(0, volume.cost.size(), [&](std::size_t l) {
    cv::Mat src(volume.height, volume.width, CV_32F, const_cast<float*>(volume.cost[l].data()));
    cv::Mat up;
    if (volume.width == width && volume.height == height)
      up = src;
    else
      cv::resize(src, up, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
    const float* u = up.ptr<float>();
    auto& out = total.cost[l];
    for (std::size_t i = 0; i < out.size(); ++i)
      if (active[i]) out[i] += u[i];
  });
}

}  // namespace hairfab
