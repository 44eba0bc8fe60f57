#include "hairfab/mvs/mvs_metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double line_angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const double c = std::abs(double(a.normalized().dot(b.normalized())));
  return std::acos(std::min(c, 1.0)) * kDeg;
}

}  // namespace

ErrorSummary summarize_errors(std::vector<double> e) {
  ErrorSummary s;
  s.count = e.size();
  if (e.empty()) return s;
  double sum = 0;
  for (double v : e) sum += v;
  s.mean = sum / double(e.size());
  auto at = [&](double q) {
    const std::size_t k = std::min(e.size() - 1, std::size_t(q * double(e.size())));
    std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
    return e[k];
  };
  s.median = at(0.5);
  s.p90 = at(0.9);
  return s;
}

std::pair<std::size_t, std::size_t> depth_errors(const Image& estimate, const Image& truth, double scale,
                                                 std::vector<double>& errors) {
  require_same_size(truth, estimate, "depth estimate", 1);
  std::size_t truth_pixels = 0, covered = 0;
  for (std::size_t i = 0; i < truth.data.size(); ++i) {
    if (truth.data[i] <= 0) continue;
    ++truth_pixels;
    if (estimate.data[i] <= 0) continue;
    ++covered;
    errors.push_back(std::abs(double(estimate.data[i]) - truth.data[i]) * scale);
  }
  return {truth_pixels, covered};
}

std::vector<double> orientation_errors_deg(const Image& estimate, const Image& truth, double min_truth_confidence) {
  if (estimate.width != truth.width || estimate.height != truth.height || estimate.channels < 3 || truth.channels < 3)
    throw InvalidArgument("orientation", "estimate and truth fields differ in size or layout");
  std::vector<double> errors;
  for (int y = 0; y < truth.height; ++y)
    for (int x = 0; x < truth.width; ++x) {
      if (truth.at(x, y, 2) < 0.5f || truth.at(x, y, 1) <= min_truth_confidence || estimate.at(x, y, 2) < 0.5f)
        continue;
      double d = std::fmod(std::abs(double(estimate.at(x, y, 0)) - truth.at(x, y, 0)), std::numbers::pi);
      errors.push_back(std::min(d, std::numbers::pi - d) * kDeg);
    }
  return errors;
}

struct StrandDistance::Impl {
  std::vector<Eigen::Vector3f> a, b;  // segments
  std::vector<std::uint32_t> sample_segment;
  std::unique_ptr<detail::PointIndex> index;
};

StrandDistance::StrandDistance(const Strands& strands) : impl_(new Impl) {
  double length = 0;
  for (std::size_t s = 0; s < strands.num_strands(); ++s)
    for (std::uint32_t i = strands.offsets[s] + 1; i < strands.offsets[s + 1]; ++i)
      length += (strands.points[i] - strands.points[i - 1]).norm();
  if (length <= 0) throw InvalidData("truth strands have no segments");
  // About 2M samples at most, at least one per segment: a nearest sample
  // then names a segment near the nearest one, checked exactly with its
  // neighbours below.
  const double spacing = std::max(length / 2e6, 1e-9);
  std::vector<Vec3f> samples;
  for (std::size_t s = 0; s < strands.num_strands(); ++s)
    for (std::uint32_t i = strands.offsets[s] + 1; i < strands.offsets[s + 1]; ++i) {
      const Vec3f p = strands.points[i - 1], q = strands.points[i];
      const auto seg = std::uint32_t(impl_->a.size());
      impl_->a.push_back(p);
      impl_->b.push_back(q);
      const int n = std::max(1, int(std::ceil((q - p).norm() / spacing)));
      for (int k = 0; k < n; ++k) {
        samples.push_back(p + (q - p) * ((k + 0.5f) / n));
        impl_->sample_segment.push_back(seg);
      }
    }
  impl_->index = std::make_unique<detail::PointIndex>(std::move(samples));
}

StrandDistance::~StrandDistance() { delete impl_; }

double StrandDistance::distance(const Eigen::Vector3f& p, Eigen::Vector3f* tangent) const {
  float d0 = 0;
  const std::uint32_t s = impl_->index->nearest(p, &d0);
  const std::uint32_t seg = impl_->sample_segment[s];
  double best = 1e300;
  Eigen::Vector3f best_t = Eigen::Vector3f::UnitY();
  for (std::int64_t k = std::int64_t(seg) - 1; k <= std::int64_t(seg) + 1; ++k) {
    if (k < 0 || k >= std::int64_t(impl_->a.size())) continue;
    const Eigen::Vector3f a = impl_->a[k], ab = impl_->b[k] - a;
    const float len2 = ab.squaredNorm();
    const float t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.f, 1.f) : 0.f;
    const double d = (a + t * ab - p).norm();
    if (d < best && len2 > 0) best = d, best_t = ab.normalized();
  }
  if (tangent) *tangent = best_t;
  return std::min(best, double(d0));
}

std::vector<OrientedSample> truth_surface(const std::vector<Camera>& cameras, const std::vector<Image>& truth_depths,
                                          const StrandDistance& strands, int stride) {
  std::vector<OrientedSample> out;
  for (std::size_t v = 0; v < cameras.size(); ++v) {
    const Image& d = truth_depths[v];
    for (int y = 0; y < d.height; y += stride)
      for (int x = 0; x < d.width; x += stride)
        if (d.at(x, y) > 0)
          out.push_back({cameras[v].unproject(Eigen::Vector2d(x + 0.5, y + 0.5), d.at(x, y)).cast<float>(),
                         Eigen::Vector3f::UnitY()});
  }
  parallel_for(0, out.size(), [&](std::size_t i) { strands.distance(out[i].position, &out[i].tangent); });
  return out;
}

PointScores score_points(const std::vector<HairPoint>& points, const StrandDistance& strands,
                         const std::vector<OrientedSample>& surface, double mm_per_unit) {
  PointScores scores;
  std::vector<double> dist(points.size()), angle(points.size());
  parallel_for(0, points.size(), [&](std::size_t i) {
    Eigen::Vector3f t;
    dist[i] = strands.distance(points[i].position, &t) * mm_per_unit;
    angle[i] = line_angle_deg(points[i].direction, t);
  });
  scores.distance_mm = summarize_errors(dist);
  scores.angle_deg = summarize_errors(angle);
  if (points.empty() || surface.empty()) return scores;

  std::vector<Vec3f> recon(points.size()), truth(surface.size());
  for (std::size_t i = 0; i < points.size(); ++i) recon[i] = points[i].position;
  for (std::size_t i = 0; i < surface.size(); ++i) truth[i] = surface[i].position;
  const detail::PointIndex recon_index(recon), truth_index(truth);
  std::vector<float> to_recon(surface.size());
  parallel_for(0, surface.size(), [&](std::size_t i) { to_recon[i] = recon_index.distance(surface[i].position); });
  std::size_t within2 = 0, within5 = 0;
  for (float d : to_recon) within2 += d * mm_per_unit <= 2, within5 += d * mm_per_unit <= 5;
  scores.completeness_2mm = double(within2) / double(surface.size());
  scores.completeness_5mm = double(within5) / double(surface.size());

  for (auto [dmm, adeg] : {std::pair{2.0, 20.0}, {3.0, 30.0}, {4.0, 40.0}}) {
    const float r = float(dmm / mm_per_unit);
    std::vector<std::uint8_t> good(points.size(), 0), hit(surface.size(), 0);
    parallel_for(0, points.size(), [&](std::size_t i) {
      truth_index.for_each_within(points[i].position, r, [&](std::uint32_t j, float) {
        if (!good[i] && line_angle_deg(points[i].direction, surface[j].tangent) <= adeg) good[i] = 1;
      });
    });
    parallel_for(0, surface.size(), [&](std::size_t j) {
      recon_index.for_each_within(surface[j].position, r, [&](std::uint32_t i, float) {
        if (!hit[j] && line_angle_deg(points[i].direction, surface[j].tangent) <= adeg) hit[j] = 1;
      });
    });
    PrecisionRecall pr{dmm, adeg};
    for (auto g : good) pr.precision += g;
    for (auto h : hit) pr.recall += h;
    pr.precision /= double(points.size());
    pr.recall /= double(surface.size());
    pr.f1 = pr.precision + pr.recall > 0 ? 2 * pr.precision * pr.recall / (pr.precision + pr.recall) : 0;
    scores.pr.push_back(pr);
  }
  return scores;
}

}  // namespace hairfab
