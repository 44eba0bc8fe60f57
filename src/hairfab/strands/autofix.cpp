#include "hairfab/strands/autofix.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hairfab/spatial/point_index.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

void check_offsets(const Strands& s) {
  if (s.offsets.empty() || s.offsets.front() != 0)
    throw InvalidData("autofix: strand offsets must start with 0");
  for (std::size_t i = 0; i + 1 < s.offsets.size(); ++i)
    if (s.offsets[i + 1] < s.offsets[i])
      throw InvalidData("autofix: strand offsets decrease at strand " + std::to_string(i));
  if (s.offsets.back() != s.points.size())
    throw InvalidData("autofix: last offset " + std::to_string(s.offsets.back()) +
                      " does not match the point count " + std::to_string(s.points.size()));
}

float fix_unit_interval(float v, std::size_t& fixes) {
  if (!std::isfinite(v)) return ++fixes, 0.f;
  if (v < 0.f) return ++fixes, 0.f;
  if (v > 1.f) return ++fixes, 1.f;
  return v;
}

// Root choice (see autofix.h), in two steps.
//
// 1. Without a mesh, the whole file's orientation: a Lloyd-style 2-cluster
//    split of the strand ends (each strand's root is its end nearer a centre
//    H, H moves to the centroid of those roots, until stable). Both "H among
//    the roots" and "H among the tips" are stable, so the split whose root
//    set has the smaller spread wins. If it reverses most strands, the file
//    is taken to be stored tip first. Centroid distances are not used per
//    strand: on real hairstyles hair wrapping around the head often ends
//    nearer the centre than it starts.
// 2. Individual strands, against that orientation (or against the mesh
//    decisions): a root sits among the other strands' roots, a tip rarely
//    does. With d6 the distance from an end to the 6th nearest other root
//    (infinite beyond 8 median root spacings), a strand is reversed only on
//    clear evidence: d6 of its other end is less than half d6 of its
//    provisional root. Iterated while that changes (at most 6 passes).

// Step 1: the whole file's orientation; flip is set all 0 or all 1.
void global_orientation(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b,
                        std::vector<char>& flip) {
  const std::size_t n = a.size();
  auto lloyd = [&](Vec3d h) {
    for (int round = 0; round < 32; ++round) {
      parallel_for(
          0, n,
          [&](std::size_t i) { flip[i] = (b[i] - h).squaredNorm() < (a[i] - h).squaredNorm(); },
          1024);
      Vec3d next = Vec3d::Zero();
      for (std::size_t i = 0; i < n; ++i) next += flip[i] ? b[i] : a[i];
      next /= double(n);
      if (next == h) return;
      h = next;
    }
  };
  // Mean distance of the chosen roots (or tips) to their centroid.
  auto spread = [&](bool roots) {
    Vec3d c = Vec3d::Zero();
    for (std::size_t i = 0; i < n; ++i) c += (flip[i] == roots) ? b[i] : a[i];
    c /= double(n);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += (((flip[i] == roots) ? b[i] : a[i]) - c).norm();
    return std::make_pair(sum, c);
  };
  Vec3d start = Vec3d::Zero();
  for (const Vec3d& p : a) start += p;
  lloyd(start / double(n));
  const auto [root_spread, root_c] = spread(true);
  const auto [tip_spread, tip_c] = spread(false);
  if (tip_spread < root_spread) lloyd(tip_c);
  const std::size_t flipped = static_cast<std::size_t>(std::count(flip.begin(), flip.end(), 1));
  const char global = 2 * flipped > n ? 1 : 0;
  std::fill(flip.begin(), flip.end(), global);
}

template <typename First, typename Last>
void choose_roots(std::size_t ns, const std::vector<char>& keep_strand,
                  const std::vector<std::uint32_t>& kept, const First& first_kept,
                  const Last& last_kept, bool from_mesh, std::vector<char>& reverse) {
  std::vector<std::uint32_t> ids;
  for (std::size_t s = 0; s < ns; ++s)
    if (keep_strand[s] && kept[s] >= 2) ids.push_back(static_cast<std::uint32_t>(s));
  if (ids.size() < 2) return;
  const std::size_t n = ids.size();
  std::vector<Vec3d> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = first_kept(ids[i]).template cast<double>();
    b[i] = last_kept(ids[i]).template cast<double>();
  }

  std::vector<char> flip(n, 0);
  if (from_mesh) {
    for (std::size_t i = 0; i < n; ++i) flip[i] = reverse[ids[i]];
  } else {
    global_orientation(a, b, flip);
  }

  // Step 2: individual strands.
  std::vector<Vec3f> roots(n);
  auto collect_roots = [&] {
    for (std::size_t i = 0; i < n; ++i) roots[i] = (flip[i] ? b[i] : a[i]).cast<float>();
  };
  collect_roots();
  const std::size_t probes = std::min<std::size_t>(128, n);
  std::vector<float> nn(probes, std::numeric_limits<float>::infinity());
  parallel_for(
      0, probes,
      [&](std::size_t t) {
        const std::size_t i = t * n / probes;
        for (std::size_t j = 0; j < n; ++j)
          if (j != i) nn[t] = std::min(nn[t], (roots[j] - roots[i]).norm());
      },
      8);
  std::nth_element(nn.begin(), nn.begin() + probes / 2, nn.end());
  const float spacing = nn[probes / 2];
  const float reach = 8.f * spacing;
  if (reach > 0 && std::isfinite(reach)) {
    constexpr int kNeighbors = 6;
    std::vector<char> next(n);
    for (int pass = 0; pass < 6; ++pass) {
      const detail::PointIndex index(roots);
      // Distance to the k-th nearest other root (infinite beyond `reach`):
      // small on the scalp, large away from it, adapting to local density.
      auto kth_distance = [&](const Vec3f& q, std::size_t self) {
        return index.kth_nearest(q, kNeighbors, static_cast<std::uint32_t>(self), reach);
      };
      parallel_for(
          0, n,
          [&](std::size_t i) {
            const Vec3f root = roots[i], tip = (flip[i] ? a[i] : b[i]).cast<float>();
            const float at_root = kth_distance(root, i), at_tip = kth_distance(tip, i);
            next[i] = at_tip < 0.5f * at_root ? !flip[i] : flip[i];
          },
          256);
      if (next == flip) break;
      flip = next;
      collect_roots();
    }
  }
  for (std::size_t i = 0; i < n; ++i) reverse[ids[i]] = flip[i];
}

}  // namespace

void AutofixOptions::validate() const { validate_fields(*this, "autofix"); }

Strands autofix(const Strands& in, const AutofixOptions& opt, AutofixReport* report_out) {
  opt.validate();
  check_offsets(in);
  AutofixReport rep;
  const std::size_t ns = in.num_strands(), np = in.num_points();
  rep.num_strands_in = ns;
  auto usable = [&](std::size_t size, std::size_t expected) {
    if (size == 0) return false;
    if (size != expected) return ++rep.attribute_arrays_dropped, false;
    return true;
  };
  const bool th = usable(in.thickness.size(), np), tr = usable(in.transparency.size(), np),
             co = usable(in.colors.size(), np), uv = usable(in.root_uv.size(), ns);

  // Pass 1 (per strand): which points survive, where the ends are.
  std::vector<char> keep_point(np, 0);
  std::vector<std::uint32_t> kept(ns, 0);
  std::vector<std::size_t> nonfinite(ns, 0), dups(ns, 0);
  const float eps2 = opt.epsilon * opt.epsilon;
  parallel_for(0, ns, [&](std::size_t s) {
    const std::uint32_t b = in.begin(s), e = in.end(s);
    const Vec3f* last = nullptr;
    for (std::uint32_t i = b; i < e; ++i) {
      const Vec3f& p = in.points[i];
      if (!p.allFinite()) {
        ++nonfinite[s];
        continue;
      }
      if (last && (opt.epsilon == 0 ? p == *last : (p - *last).squaredNorm() <= eps2)) {
        ++dups[s];
        continue;
      }
      keep_point[i] = 1;
      last = &p;
      ++kept[s];
    }
  });
  std::vector<char> keep_strand(ns, 0);
  for (std::size_t s = 0; s < ns; ++s) {
    rep.non_finite_points += nonfinite[s];
    rep.duplicate_points += dups[s];
    if (kept[s] == 0) {
      ++rep.empty_strands_dropped;
    } else if (kept[s] == 1 && opt.drop_short_strands) {
      ++rep.short_strands_dropped;
    } else {
      keep_strand[s] = 1;
    }
  }

  // Ends of the surviving strands.
  auto first_kept = [&](std::size_t s) {
    for (std::uint32_t i = in.begin(s); i < in.end(s); ++i)
      if (keep_point[i]) return in.points[i];
    return Vec3f(Vec3f::Zero());
  };
  auto last_kept = [&](std::size_t s) {
    for (std::uint32_t i = in.end(s); i-- > in.begin(s);)
      if (keep_point[i]) return in.points[i];
    return Vec3f(Vec3f::Zero());
  };
  std::vector<char> reverse(ns, 0);
  if (opt.root_order == RootOrder::kAuto) {
    if (opt.scalp) {
      parallel_for(0, ns, [&](std::size_t s) {
        if (!keep_strand[s] || kept[s] < 2) return;
        // Clear evidence only: roots lie on the scalp, but so do many tips
        // (hair lying on the head), so the first point must be well off the
        // mesh (10% of the strand length) and twice as far as the last.
        const float da = opt.scalp->closest(first_kept(s)).distance;
        const float db = opt.scalp->closest(last_kept(s)).distance;
        double length = 0;
        const Vec3f* prev = nullptr;
        for (std::uint32_t i = in.begin(s); i < in.end(s); ++i)
          if (keep_point[i]) {
            if (prev) length += (in.points[i] - *prev).norm();
            prev = &in.points[i];
          }
        reverse[s] = da > 0.1 * length && 2.f * db < da;
      });
    }
    choose_roots(ns, keep_strand, kept, first_kept, last_kept, opt.scalp != nullptr, reverse);
  }

  // Pass 2: copy, reversing where needed, fixing attribute values.
  Strands out;
  out.unit = in.unit;
  out.offsets.assign(1, 0);
  std::vector<std::uint32_t> src_strand;
  for (std::size_t s = 0; s < ns; ++s) {
    if (!keep_strand[s]) continue;
    src_strand.push_back(static_cast<std::uint32_t>(s));
    out.offsets.push_back(out.offsets.back() + kept[s]);
    if (reverse[s]) ++rep.reversed_strands;
  }
  const std::size_t total = out.offsets.back(), ns_out = src_strand.size();
  out.points.resize(total);
  if (th) out.thickness.resize(total);
  if (tr) out.transparency.resize(total);
  if (co) out.colors.resize(total);
  if (uv) out.root_uv.resize(ns_out);
  std::vector<std::size_t> fixes(ns_out, 0);
  parallel_for(0, ns_out, [&](std::size_t o) {
    const std::size_t s = src_strand[o];
    std::size_t k = reverse[s] ? out.end(o) - 1 : out.begin(o);
    const std::ptrdiff_t step = reverse[s] ? -1 : 1;
    for (std::uint32_t i = in.begin(s); i < in.end(s); ++i) {
      if (!keep_point[i]) continue;
      out.points[k] = in.points[i];
      if (th) {
        float v = in.thickness[i];
        if (!std::isfinite(v) || v < 0) v = 0, ++fixes[o];
        out.thickness[k] = v;
      }
      if (tr) out.transparency[k] = fix_unit_interval(in.transparency[i], fixes[o]);
      if (co)
        for (int c = 0; c < 3; ++c) out.colors[k][c] = fix_unit_interval(in.colors[i][c], fixes[o]);
      k += step;
    }
    if (uv) {
      Vec2f r = in.root_uv[s];
      for (int c = 0; c < 2; ++c)
        if (!std::isfinite(r[c])) r[c] = 0, ++fixes[o];
      out.root_uv[o] = r;
    }
  });
  for (std::size_t f : fixes) rep.attribute_values_fixed += f;
  rep.num_strands_out = ns_out;
  if (report_out) *report_out = rep;
  return out;
}

}  // namespace hairfab
