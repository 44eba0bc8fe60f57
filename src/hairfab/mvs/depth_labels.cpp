#include "hairfab/mvs/depth_labels.h"

#include <cmath>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab {
namespace {

void check_range(double near, double far, int count) {
  if (!(std::isfinite(near) && std::isfinite(far) && near > 0 && far > near))
    throw InvalidArgument("depth range", "needs 0 < NEAR < FAR, got " + std::to_string(near) + "," +
                                             std::to_string(far));
  if (count < 2) throw InvalidArgument("labels", "needs at least 2 depth labels, got " + std::to_string(count));
}

}  // namespace

double label_to_depth(double label, double near, double far, int count) {
  const double t = label / (count - 1);
  return 1.0 / ((1.0 - t) / near + t / far);
}

double depth_to_label(double z, double near, double far, int count) {
  return (1.0 / near - 1.0 / z) / (1.0 / near - 1.0 / far) * (count - 1);
}

std::vector<double> inverse_depth_labels(double near, double far, int count) {
  check_range(near, far, count);
  std::vector<double> depths(count);
  for (int i = 0; i < count; ++i) depths[i] = label_to_depth(i, near, far, count);
  depths.front() = near;
  depths.back() = far;
  return depths;
}

}  // namespace hairfab
