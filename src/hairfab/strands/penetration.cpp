#include "hairfab/strands/penetration.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

struct StrandCount {
  std::size_t tested = 0, inside = 0, margin = 0, moved = 0;
  float depth = 0;
};

void check_units(const Strands& s, const MeshDistance& head) {
  if (s.unit != LengthUnit::kUnknown && head.unit() != LengthUnit::kUnknown &&
      s.unit != head.unit())
    throw InvalidData("penetration: strands are in " + std::string(unit_name(s.unit)) +
                      " but the head mesh is in " + std::string(unit_name(head.unit())) +
                      "; convert one of them first");
}

// Tests the points of one strand; with mutable points (P = Vec3f) also
// pushes them out.
template <typename P>
StrandCount process_strand(std::span<P> pts, const MeshDistance& head,
                           const PenetrationOptions& opt, float push_eps) {
  constexpr bool fix = !std::is_const_v<P>;
  StrandCount c;
  // Distance is 1-Lipschitz along the strand: after an exact query at the
  // previous point, |d_i - d_{i-1}| <= |p_i - p_{i-1}| bounds this one from
  // below (skip the query when that proves it clear) and from above (a tight
  // initial search radius for the BVH).
  bool bounded = false;  // `bound` is a lower bound on the previous point's outside distance
  bool exact = false;    // `prev_abs` is the previous point's exact unsigned distance
  float bound = 0, prev_abs = 0;
  auto query = [&](const Vec3f& p, float step) {
    if (exact) {
      const float radius = (prev_abs + step) * 1.0001f + 1e-6f;
      if (auto q = head.closest_within(p, radius)) return *q;
    }
    return head.closest(p);
  };
  for (std::size_t i = opt.skip_root ? 1 : 0; i < pts.size(); ++i) {
    P& p = pts[i];
    if (!p.allFinite()) {
      bounded = exact = false;
      continue;
    }
    ++c.tested;
    const float step = i > 0 && pts[i - 1].allFinite() ? (p - pts[i - 1]).norm() : 0.f;
    if (i == 0 || !pts[i - 1].allFinite()) bounded = exact = false;
    if (bounded) {
      const float lb = bound - step;
      if (lb > opt.margin) {
        bound = lb;
        exact = false;
        continue;
      }
    }
    auto q = query(p, step);
    float sd = (p - q.point).dot(q.normal) < 0 ? -q.distance : q.distance;
    if (sd < opt.margin) {
      if (sd < 0) {
        ++c.inside;
        c.depth = std::max(c.depth, -sd);
      } else {
        ++c.margin;
      }
      if constexpr (fix) {
        // First onto the surface and out along its normal; if another part
        // of the surface then claims the point (concave creases, open or
        // self-intersecting meshes), step on along the new normal by the
        // remaining deficit, doubling the step each time.
        p = q.point + (opt.margin + push_eps) * q.normal;
        q = head.closest(p);
        sd = (p - q.point).dot(q.normal) < 0 ? -q.distance : q.distance;
        float extra = push_eps;
        for (int it = 1; it < opt.max_iterations && sd < opt.margin; ++it) {
          extra *= 2.f;
          p += (opt.margin - sd + extra) * q.normal;
          q = head.closest(p);
          sd = (p - q.point).dot(q.normal) < 0 ? -q.distance : q.distance;
          extra = std::max(extra, opt.margin - sd);
        }
        ++c.moved;
      }
    }
    bounded = sd >= 0;
    bound = sd;
    exact = true;
    prev_abs = std::abs(sd);
  }
  return c;
}

template <typename S>  // Strands (push out) or const Strands (find only)
PenetrationReport run(S& strands, const MeshDistance& head, const PenetrationOptions& opt) {
  opt.validate();
  check_units(strands, head);
  const std::size_t ns = strands.num_strands();
  const float diag = (head.bounds_max() - head.bounds_min()).norm();
  const float push_eps = std::max(1e-6f * diag, 1e-30f);
  std::vector<StrandCount> counts(ns);
  parallel_for(
      0, ns,
      [&](std::size_t s) { counts[s] = process_strand(strands.strand(s), head, opt, push_eps); },
      16);
  PenetrationReport r;
  for (std::size_t s = 0; s < ns; ++s) {
    const StrandCount& c = counts[s];
    r.num_points_tested += c.tested;
    r.num_points_inside += c.inside;
    r.num_points_within_margin += c.margin;
    r.num_points_moved += c.moved;
    r.max_depth = std::max(r.max_depth, c.depth);
    const std::size_t bad = c.inside + c.margin;
    if (bad > 0 && double(bad) > opt.strand_fraction * double(c.tested))
      r.affected_strands.push_back(static_cast<std::uint32_t>(s));
  }
  r.num_strands_affected = r.affected_strands.size();
  return r;
}

}  // namespace

void PenetrationOptions::validate() const {
  validate_fields(*this, "penetration");
}

PenetrationReport find_penetrations(const Strands& strands, const MeshDistance& head,
                                    const PenetrationOptions& options) {
  return run(strands, head, options);
}

PenetrationReport push_out_penetrations(Strands& strands, const MeshDistance& head,
                                        const PenetrationOptions& options) {
  return run(strands, head, options);
}

}  // namespace hairfab
