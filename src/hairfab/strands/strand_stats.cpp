#include "hairfab/strands/strand_stats.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <numeric>

#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Value at fractional rank r in [0, n-1] of values (reordered); linear
// interpolation between the two neighbouring order statistics.
double quantile(std::span<double> v, double q) {
  const double r = q * static_cast<double>(v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::floor(r));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  const double lo = v[k];
  if (k + 1 >= v.size()) return lo;
  const double hi = *std::min_element(v.begin() + k + 1, v.end());
  return lo + (r - static_cast<double>(k)) * (hi - lo);
}

}  // namespace

Distribution summarize(std::span<double> values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) return d;
  double sum = 0;
  d.min = std::numeric_limits<double>::infinity();
  d.max = -d.min;
  for (double x : values) {
    sum += x;
    d.min = std::min(d.min, x);
    d.max = std::max(d.max, x);
  }
  d.mean = sum / static_cast<double>(values.size());
  double ss = 0;
  for (double x : values) ss += (x - d.mean) * (x - d.mean);
  d.std = std::sqrt(ss / static_cast<double>(values.size()));
  d.p5 = quantile(values, 0.05);
  d.median = quantile(values, 0.5);
  d.p95 = quantile(values, 0.95);
  return d;
}

StrandMeasures measure_strand(std::span<const Vec3f> pts) {
  StrandMeasures m;
  m.num_points = pts.size();
  m.num_segments = pts.empty() ? 0 : pts.size() - 1;
  double min_seg = std::numeric_limits<double>::infinity(), max_seg = 0;
  bool any_segment = false, prev_valid = false;
  Eigen::Vector3d prev_dir = Eigen::Vector3d::Zero();
  double prev_len = 0, curvature_sum = 0, angle_sum = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (!pts[i - 1].allFinite() || !pts[i].allFinite()) {
      prev_valid = false;
      continue;
    }
    const Eigen::Vector3d d = (pts[i] - pts[i - 1]).cast<double>();
    const double len = d.norm();
    m.length += len;
    min_seg = std::min(min_seg, len);
    max_seg = std::max(max_seg, len);
    any_segment = true;
    if (len == 0) {
      ++m.num_zero_length_segments;
      prev_valid = false;
      continue;
    }
    const Eigen::Vector3d dir = d / len;
    if (prev_valid) {
      // atan2 of |cross| and dot stays accurate for small angles (acos does not).
      const double angle = std::atan2(prev_dir.cross(dir).norm(), prev_dir.dot(dir));
      const double kappa = angle / (0.5 * (prev_len + len));
      ++m.num_curvature_points;
      curvature_sum += kappa;
      angle_sum += angle;
      m.max_curvature = std::max(m.max_curvature, kappa);
      m.max_turning_angle = std::max(m.max_turning_angle, angle * kRadToDeg);
    }
    prev_dir = dir;
    prev_len = len;
    prev_valid = true;
  }
  if (any_segment) {
    m.min_segment_length = min_seg;
    m.max_segment_length = max_seg;
  }
  m.turning_angle_sum = angle_sum * kRadToDeg;
  if (m.num_curvature_points > 0) {
    m.mean_curvature = curvature_sum / static_cast<double>(m.num_curvature_points);
    m.mean_turning_angle = m.turning_angle_sum / static_cast<double>(m.num_curvature_points);
  }
  return m;
}

std::vector<StrandMeasures> measure_strands(const Strands& strands) {
  std::vector<StrandMeasures> out(strands.num_strands());
  parallel_for(0, out.size(), [&](std::size_t s) { out[s] = measure_strand(strands.strand(s)); });
  return out;
}

StrandStats compute_strand_stats(const Strands& strands) {
  StrandStats st;
  const std::size_t ns = strands.num_strands();
  st.num_strands = ns;
  st.num_points = strands.num_points();
  st.unit = strands.unit;
  st.has_thickness = !strands.thickness.empty();
  st.has_transparency = !strands.transparency.empty();
  st.has_colors = !strands.colors.empty();
  st.has_root_uv = !strands.root_uv.empty();
  if (ns == 0) return st;

  const std::vector<StrandMeasures> m = measure_strands(strands);

  // Segment lengths: strand s owns slots [seg_begin[s], seg_begin[s+1]).
  std::vector<std::size_t> seg_begin(ns + 1, 0);
  for (std::size_t s = 0; s < ns; ++s) seg_begin[s + 1] = seg_begin[s] + m[s].num_segments;
  std::vector<double> seg(seg_begin[ns]);
  std::vector<std::size_t> non_finite(ns, 0);
  parallel_for(0, ns, [&](std::size_t s) {
    const auto pts = strands.strand(s);
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (!pts[i].allFinite()) ++non_finite[s];
    for (std::size_t i = 1; i < pts.size(); ++i)
      seg[seg_begin[s] + i - 1] = pts[i - 1].allFinite() && pts[i].allFinite()
                                      ? (pts[i] - pts[i - 1]).cast<double>().norm()
                                      : std::numeric_limits<double>::quiet_NaN();
  });
  seg.erase(std::remove_if(seg.begin(), seg.end(), [](double x) { return std::isnan(x); }),
            seg.end());
  st.segment_length = summarize(seg);
  st.num_segments = seg_begin[ns];

  std::vector<double> lengths, mean_angles;
  lengths.reserve(ns);
  st.min_points_per_strand = std::numeric_limits<std::size_t>::max();
  double curvature_sum = 0;
  std::size_t curvature_count = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    const StrandMeasures& x = m[s];
    st.min_points_per_strand = std::min(st.min_points_per_strand, x.num_points);
    st.max_points_per_strand = std::max(st.max_points_per_strand, x.num_points);
    if (x.num_points < 2) ++st.num_degenerate_strands;
    if (x.num_segments > 0) lengths.push_back(x.length);
    st.total_length += x.length;
    st.num_zero_length_segments += x.num_zero_length_segments;
    st.num_non_finite_points += non_finite[s];
    curvature_sum += x.mean_curvature * static_cast<double>(x.num_curvature_points);
    curvature_count += x.num_curvature_points;
    st.max_curvature = std::max(st.max_curvature, x.max_curvature);
    if (x.num_curvature_points > 0) mean_angles.push_back(x.mean_turning_angle);
  }
  st.mean_points_per_strand = static_cast<double>(st.num_points) / static_cast<double>(ns);
  st.strand_length = summarize(lengths);
  st.mean_turning_angle = summarize(mean_angles);
  if (curvature_count > 0) st.mean_curvature = curvature_sum / static_cast<double>(curvature_count);

  bool any = false;
  for (const Vec3f& p : strands.points) {
    if (!p.allFinite()) continue;
    if (!any) {
      st.bbox_min = st.bbox_max = p;
      any = true;
    } else {
      st.bbox_min = st.bbox_min.cwiseMin(p);
      st.bbox_max = st.bbox_max.cwiseMax(p);
    }
  }
  return st;
}

namespace {

std::string format_line(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format_line(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return std::string(buf) + "\n";
}

std::string distribution_row(const char* name, const Distribution& d, double scale) {
  return format_line("  %-22s %10.5g %10.5g %10.5g %10.5g %10.5g %10.5g %10.5g", name,
                     d.min * scale, d.p5 * scale, d.median * scale, d.mean * scale, d.p95 * scale,
                     d.max * scale, d.std * scale);
}

}  // namespace

std::string format_strand_stats(const StrandStats& st, LengthUnit display) {
  double scale = 1;
  std::string unit(unit_name(st.unit));
  if (display != LengthUnit::kUnknown && st.unit != LengthUnit::kUnknown) {
    scale = unit_scale(st.unit, display);
    unit = std::string(unit_name(display));
  }
  if (unit == "unknown") unit = "units";
  const char* u = unit.c_str();
  std::string out;
  out += format_line("strands                  %zu", st.num_strands);
  out += format_line("points                   %zu", st.num_points);
  out += format_line("segments                 %zu", st.num_segments);
  out += format_line("points per strand        min %zu  max %zu  mean %.2f",
                     st.min_points_per_strand, st.max_points_per_strand, st.mean_points_per_strand);
  out += format_line("total length             %.6g %s", st.total_length * scale, u);
  out += format_line("bounding box             (%.5g, %.5g, %.5g) - (%.5g, %.5g, %.5g) %s",
                     st.bbox_min.x() * scale, st.bbox_min.y() * scale, st.bbox_min.z() * scale,
                     st.bbox_max.x() * scale, st.bbox_max.y() * scale, st.bbox_max.z() * scale, u);
  out += format_line("  %-22s %10s %10s %10s %10s %10s %10s %10s", "distribution", "min", "p5",
                     "median", "mean", "p95", "max", "std");
  out += distribution_row(("strand length [" + unit + "]").c_str(), st.strand_length, scale);
  out += distribution_row(("segment length [" + unit + "]").c_str(), st.segment_length, scale);
  out += distribution_row("mean turning angle [deg]", st.mean_turning_angle, 1.0);
  out += format_line("curvature [1/%s]          mean %.5g  max %.5g", u, st.mean_curvature / scale,
                     st.max_curvature / scale);
  out +=
      format_line("degenerate strands       %zu (fewer than 2 points)", st.num_degenerate_strands);
  out += format_line("zero-length segments     %zu", st.num_zero_length_segments);
  out += format_line("non-finite points        %zu", st.num_non_finite_points);
  out +=
      format_line("attributes               thickness %s, transparency %s, colors %s, root uv %s",
                  st.has_thickness ? "yes" : "no", st.has_transparency ? "yes" : "no",
                  st.has_colors ? "yes" : "no", st.has_root_uv ? "yes" : "no");
  out += format_line("unit                     %s", std::string(unit_name(st.unit)).c_str());
  return out;
}

std::vector<std::pair<std::string, double>> strand_stats_fields(const StrandStats& st) {
  std::vector<std::pair<std::string, double>> f;
  auto add = [&](std::string name, double v) { f.emplace_back(std::move(name), v); };
  auto add_dist = [&](const std::string& name, const Distribution& d) {
    add(name + ".count", static_cast<double>(d.count));
    add(name + ".min", d.min);
    add(name + ".p5", d.p5);
    add(name + ".median", d.median);
    add(name + ".mean", d.mean);
    add(name + ".p95", d.p95);
    add(name + ".max", d.max);
    add(name + ".std", d.std);
  };
  add("num_strands", static_cast<double>(st.num_strands));
  add("num_points", static_cast<double>(st.num_points));
  add("num_segments", static_cast<double>(st.num_segments));
  add("points_per_strand.min", static_cast<double>(st.min_points_per_strand));
  add("points_per_strand.max", static_cast<double>(st.max_points_per_strand));
  add("points_per_strand.mean", st.mean_points_per_strand);
  add_dist("strand_length", st.strand_length);
  add_dist("segment_length", st.segment_length);
  add("total_length", st.total_length);
  add("bbox_min.x", st.bbox_min.x());
  add("bbox_min.y", st.bbox_min.y());
  add("bbox_min.z", st.bbox_min.z());
  add("bbox_max.x", st.bbox_max.x());
  add("bbox_max.y", st.bbox_max.y());
  add("bbox_max.z", st.bbox_max.z());
  add("curvature.mean", st.mean_curvature);
  add("curvature.max", st.max_curvature);
  add_dist("mean_turning_angle_deg", st.mean_turning_angle);
  add("num_degenerate_strands", static_cast<double>(st.num_degenerate_strands));
  add("num_zero_length_segments", static_cast<double>(st.num_zero_length_segments));
  add("num_non_finite_points", static_cast<double>(st.num_non_finite_points));
  add("has_thickness", st.has_thickness);
  add("has_transparency", st.has_transparency);
  add("has_colors", st.has_colors);
  add("has_root_uv", st.has_root_uv);
  return f;
}

}  // namespace hairfab
