#include "hairfab/strands/resample.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// A location on the input polyline: segment j (points j, j+1), fraction u.
struct CurveParam {
  std::size_t j = 0;
  double u = 0;
};

double strand_length(std::span<const Vec3f> pts) {
  double L = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) L += (pts[i] - pts[i - 1]).cast<double>().norm();
  return L;
}

// Arc-length uniform: parameter of arc length i L / n, i = 0..n.
void arc_length_params(std::span<const Vec3f> pts, std::size_t n, std::vector<CurveParam>& out) {
  std::vector<double> cum(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i)
    cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).cast<double>().norm();
  const double L = cum.back();
  out.resize(n + 1);
  std::size_t j = 0;
  for (std::size_t i = 0; i <= n; ++i) {
    const double s = L * static_cast<double>(i) / static_cast<double>(n);
    while (j + 2 < pts.size() && cum[j + 1] <= s) ++j;
    const double len = cum[j + 1] - cum[j];
    out[i] = {j, len > 0 ? std::clamp((s - cum[j]) / len, 0.0, 1.0) : 0.0};
  }
  out.front() = {0, 0.0};
  out.back() = {pts.size() - 2, 1.0};
}

// Compass walk: from the current location take `steps` steps of chord d,
// each landing on the first point farther along the polyline at distance d
// from the previous one. Returns false if the polyline ends first.
bool compass_walk(std::span<const Vec3f> pts, double d, std::size_t steps,
                  std::vector<CurveParam>* out, Vec3d* last) {
  CurveParam at{0, 0.0};
  Vec3d c = pts[0].cast<double>();
  if (out) out->assign(1, at);
  const double d2 = d * d;
  for (std::size_t k = 0; k < steps; ++k) {
    bool found = false;
    for (std::size_t j = at.j; j + 1 < pts.size(); ++j) {
      const Vec3d a = pts[j].cast<double>(), e = pts[j + 1].cast<double>() - a;
      const double A = e.squaredNorm();
      if (A == 0) continue;
      const Vec3d ac = a - c;
      const double B = e.dot(ac), C = ac.squaredNorm() - d2;
      // Segment end still inside the sphere: move on.
      if ((a + e - c).squaredNorm() < d2) continue;
      // Exit of the sphere along the segment: the larger root.
      const double disc = std::max(0.0, B * B - A * C);
      double u = (-B + std::sqrt(disc)) / A;
      u = std::clamp(u, j == at.j ? at.u : 0.0, 1.0);
      at = {j, u};
      c = a + u * e;
      found = true;
      break;
    }
    if (!found) return false;
    if (out) out->push_back(at);
  }
  if (last) *last = c;
  return true;
}

// Equal chords: finds d with n steps landing on the tip (Illinois variant of
// regula falsi on g(d) = |tip - q_{n-1}(d)| - d, which is <= 0 at d = L / n
// because chords never exceed arcs). Falls back to arc-length spacing when
// no bracket is found (e.g. a strand whose tip returns onto its root).
void chord_params(std::span<const Vec3f> pts, std::size_t n, double L,
                  std::vector<CurveParam>& out) {
  const Vec3d tip = pts.back().cast<double>();
  auto g = [&](double d) {
    Vec3d q;
    if (!compass_walk(pts, d, n - 1, nullptr, &q)) return -d;  // overshoot: d too large
    return (tip - q).norm() - d;
  };
  double hi = L / static_cast<double>(n), g_hi = g(hi);
  if (g_hi >= 0) {
    // d = L / n already exact (straight strand).
    compass_walk(pts, hi, n - 1, &out, nullptr);
    out.push_back({pts.size() - 2, 1.0});
    return;
  }
  // Start near the answer: the mean chord of the arc-length-uniform points.
  arc_length_params(pts, n, out);
  auto at = [&](const CurveParam& c) {
    const Vec3d a = pts[c.j].cast<double>();
    return Vec3d(a + c.u * (pts[c.j + 1].cast<double>() - a));
  };
  double chords = 0;
  for (std::size_t i = 1; i < out.size(); ++i) chords += (at(out[i]) - at(out[i - 1])).norm();
  const double estimate = chords / static_cast<double>(n);
  // Newton with the model slope dg/dd = -n (each of the n steps grows by
  // the change of d); g is close to linear, so this usually converges in two
  // or three walks.
  {
    double d = estimate;
    for (int it = 0; it < 8 && d > 0 && d <= hi; ++it) {
      const double gd = g(d);
      if (std::abs(gd) <= 1e-8 * d) {
        if (compass_walk(pts, d, n - 1, &out, nullptr)) {
          out.push_back({pts.size() - 2, 1.0});
          return;
        }
        break;
      }
      d += gd / static_cast<double>(n);
    }
    arc_length_params(pts, n, out);
  }
  double lo = 0, g_lo = 0;
  bool bracket = false;
  std::vector<double> tries{estimate};
  for (double f : {2.0, 8.0, 32.0}) tries.push_back(estimate - f * (hi - estimate));
  for (double f : {0.9, 0.5, 0.1}) tries.push_back(hi * f);
  for (double d : tries) {
    if (!(d > 0 && d < hi)) continue;
    const double gd = g(d);
    if (gd > 0) {
      lo = d, g_lo = gd;
      bracket = true;
      break;
    }
    hi = d, g_hi = gd;
  }
  if (!bracket) return;  // keep the arc-length parameters
  int side = 0;
  double d = hi;
  for (int it = 0; it < 100; ++it) {
    d = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    if (!(d > lo && d < hi)) d = 0.5 * (lo + hi);
    const double gd = g(d);
    if (std::abs(gd) <= 1e-8 * d || hi - lo <= 1e-10 * hi) break;
    if (gd > 0) {
      lo = d, g_lo = gd;
      if (side == 1) g_hi *= 0.5;
      side = 1;
    } else {
      hi = d, g_hi = gd;
      if (side == -1) g_lo *= 0.5;
      side = -1;
    }
  }
  if (!compass_walk(pts, d, n - 1, &out, nullptr)) compass_walk(pts, lo, n - 1, &out, nullptr);
  out.push_back({pts.size() - 2, 1.0});
}

template <typename T>
T lerp(const T& a, const T& b, double u) {
  return a + static_cast<float>(u) * (b - a);
}

}  // namespace

void ResampleOptions::validate() const {
  validate_fields(*this, "resample");
  if (mode == ResampleMode::kSegmentLength && min_segments >= max_points_per_strand)
    throw InvalidArgument("resample.min_segments",
                          "must be below max_points_per_strand (" +
                              std::to_string(max_points_per_strand) + "), got " +
                              std::to_string(min_segments),
                          InvalidArgument::kSentence);
  if (mode == ResampleMode::kPointCount && num_points > max_points_per_strand)
    throw InvalidArgument("resample.num_points",
                          "must be at most max_points_per_strand (" +
                              std::to_string(max_points_per_strand) + "), got " +
                              std::to_string(num_points),
                          InvalidArgument::kSentence);
}

Strands resample(const Strands& in, const ResampleOptions& opt) {
  opt.validate();
  const std::size_t ns = in.num_strands();
  // Pass 1: segment count per strand (0 = copy unchanged).
  std::vector<std::size_t> segs(ns, 0);
  std::vector<double> lengths(ns, 0.0);
  parallel_for(0, ns, [&](std::size_t s) {
    const auto pts = in.strand(s);
    if (pts.size() < 2) return;
    const double L = strand_length(pts);
    if (!(L > 0) || !std::isfinite(L)) return;
    lengths[s] = L;
    std::size_t n;
    if (opt.mode == ResampleMode::kPointCount) {
      n = opt.num_points - 1;
    } else {
      const double want = std::round(L / opt.segment_length);
      const double cap = static_cast<double>(opt.max_points_per_strand - 1);
      n = static_cast<std::size_t>(std::clamp(want, static_cast<double>(opt.min_segments), cap));
    }
    segs[s] = n;
  });
  Strands out;
  out.unit = in.unit;
  out.root_uv = in.root_uv;
  out.offsets.assign(ns + 1, 0);
  std::uint64_t total = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    total += segs[s] ? segs[s] + 1 : in.strand_size(s);
    if (total > std::numeric_limits<std::uint32_t>::max() || total > opt.max_total_points)
      throw InvalidArgument(
          opt.mode == ResampleMode::kPointCount ? "resample.num_points" : "resample.segment_length",
          "would give more than max_total_points (" + std::to_string(opt.max_total_points) +
              ") points",
          InvalidArgument::kSentence);
    out.offsets[s + 1] = static_cast<std::uint32_t>(total);
  }
  out.points.resize(total);
  const bool th = !in.thickness.empty(), tr = !in.transparency.empty(), co = !in.colors.empty();
  if (th) out.thickness.resize(total);
  if (tr) out.transparency.resize(total);
  if (co) out.colors.resize(total);

  // Pass 2: fill.
  parallel_for(0, ns, [&](std::size_t s) {
    const std::uint32_t ib = in.begin(s), ob = out.begin(s);
    const auto pts = in.strand(s);
    if (segs[s] == 0) {
      std::copy(pts.begin(), pts.end(), out.points.begin() + ob);
      const std::size_t n = pts.size();
      if (th) std::copy_n(in.thickness.begin() + ib, n, out.thickness.begin() + ob);
      if (tr) std::copy_n(in.transparency.begin() + ib, n, out.transparency.begin() + ob);
      if (co) std::copy_n(in.colors.begin() + ib, n, out.colors.begin() + ob);
      return;
    }
    std::vector<CurveParam> params;
    if (opt.spacing == ResampleSpacing::kChord)
      chord_params(pts, segs[s], lengths[s], params);
    else
      arc_length_params(pts, segs[s], params);
    for (std::size_t i = 0; i < params.size(); ++i) {
      const std::size_t j = params[i].j, o = ob + i, a = ib + j, b = ib + j + 1;
      const double u = params[i].u;
      // Exact copies at u = 0 / 1 keep the root and tip bit-identical.
      if (u == 0.0 || u == 1.0) {
        const std::size_t src = u == 0.0 ? a : b;
        out.points[o] = in.points[src];
        if (th) out.thickness[o] = in.thickness[src];
        if (tr) out.transparency[o] = in.transparency[src];
        if (co) out.colors[o] = in.colors[src];
        continue;
      }
      out.points[o] =
          (in.points[a].cast<double>() + u * (in.points[b] - in.points[a]).cast<double>())
              .cast<float>();
      if (th) out.thickness[o] = lerp(in.thickness[a], in.thickness[b], u);
      if (tr) out.transparency[o] = lerp(in.transparency[a], in.transparency[b], u);
      if (co) out.colors[o] = lerp<Vec3f>(in.colors[a], in.colors[b], u);
    }
  });
  return out;
}

}  // namespace hairfab
