#include "hairfab/strands/autofix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hairfab/util/error.h"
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


// Mesh-free root choice (see autofix.h). Lloyd-style 2-cluster refinement:
// each strand's root is its end nearer H, H moves to the centroid of those
// roots, until stable. Both clusters (roots near H, tips far) are fixed
// points, so the run is repeated from the other cluster and the partition
// whose root set is more compact wins.
template <typename First, typename Last>
void root_order_without_mesh(std::size_t ns, const std::vector<char>& keep_strand,
                             const std::vector<std::uint32_t>& kept, const First& first_kept,
                             const Last& last_kept, std::vector<char>& reverse) {
  std::vector<std::uint32_t> ids;
  for (std::size_t s = 0; s < ns; ++s)
    if (keep_strand[s] && kept[s] >= 2) ids.push_back(static_cast<std::uint32_t>(s));
  if (ids.size() < 2) return;
  std::vector<Vec3d> a(ids.size()), b(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    a[i] = first_kept(ids[i]).template cast<double>();
    b[i] = last_kept(ids[i]).template cast<double>();
  }
  std::vector<char> flip(ids.size(), 0);
  auto lloyd = [&](Vec3d h) {
    for (int round = 0; round < 32; ++round) {
      parallel_for(0, ids.size(), [&](std::size_t i) {
        flip[i] = (b[i] - h).squaredNorm() < (a[i] - h).squaredNorm();
      }, 1024);
      Vec3d next = Vec3d::Zero();
      for (std::size_t i = 0; i < ids.size(); ++i) next += flip[i] ? b[i] : a[i];
      next /= double(ids.size());
      if (next == h) return;
      h = next;
    }
  };
  // Mean distance of the chosen roots (or tips) to their centroid.
  auto spread = [&](bool roots) {
    Vec3d c = Vec3d::Zero();
    for (std::size_t i = 0; i < ids.size(); ++i) c += (flip[i] == roots) ? b[i] : a[i];
    c /= double(ids.size());
    double sum = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) sum += (((flip[i] == roots) ? b[i] : a[i]) - c).norm();
    return std::make_pair(sum, c);
  };
  Vec3d start = Vec3d::Zero();
  for (const Vec3d& p : a) start += p;
  lloyd(start / double(ids.size()));
  const auto [root_spread, root_c] = spread(true);
  const auto [tip_spread, tip_c] = spread(false);
  if (tip_spread < root_spread) lloyd(tip_c);
  for (std::size_t i = 0; i < ids.size(); ++i) reverse[ids[i]] = flip[i];
}

}  // namespace

void AutofixOptions::validate() const {
  if (!(epsilon >= 0) || !std::isfinite(epsilon))
    throw InvalidArgument("epsilon", "must be finite and >= 0");
}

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
        const float da = opt.scalp->closest(first_kept(s)).distance;
        const float db = opt.scalp->closest(last_kept(s)).distance;
        reverse[s] = db < da;
      });
    } else {
      root_order_without_mesh(ns, keep_strand, kept, first_kept, last_kept, reverse);
    }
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
