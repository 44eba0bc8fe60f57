#include "hairfab/io/tfx_follow_hairs.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/rng.h"

namespace hairfab::io {
namespace {

// Two unit vectors perpendicular to the unit vector n and to each other.
void perpendicular_basis(const Vec3f& n, Vec3f& t0, Vec3f& t1) {
  // Cross with the axis n is least aligned with, so the result is never tiny.
  Vec3f axis = Vec3f::Zero();
  Vec3f::Index least;
  n.cwiseAbs().minCoeff(&least);
  axis[least] = 1.f;
  t0 = n.cross(axis).normalized();
  t1 = n.cross(t0);
}

}  // namespace

void TfxFollowHairOptions::validate() const {
  if (per_guide < 0 || per_guide > kMaxTfxFollowHairsPerGuide)
    throw InvalidArgument("TfxFollowHairOptions.per_guide",
                          "must be in [0, " + std::to_string(kMaxTfxFollowHairsPerGuide) + "], got " +
                              std::to_string(per_guide));
  if (!std::isfinite(max_radius) || max_radius < 0)
    throw InvalidArgument("TfxFollowHairOptions.max_radius",
                          "must be finite and >= 0, got " + std::to_string(max_radius));
  if (!std::isfinite(tip_separation) || tip_separation < 0)
    throw InvalidArgument("TfxFollowHairOptions.tip_separation",
                          "must be finite and >= 0, got " + std::to_string(tip_separation));
}

Strands grow_tfx_follow_hairs(const Strands& guides, const TfxFollowHairOptions& options) {
  options.validate();
  const std::uint64_t copies = std::uint64_t(options.per_guide) + 1;
  if (guides.num_points() * copies > std::numeric_limits<std::uint32_t>::max())
    throw InvalidData("follow hairs: " + std::to_string(guides.num_points()) + " guide points x " +
                      std::to_string(copies) + " strands each exceed 2^32 - 1 points");
  Strands out;
  out.unit = guides.unit;
  out.reserve(guides.num_strands() * copies, guides.num_points() * copies);
  // Appends strand g of `guides` moved by offset * (1 + tip_separation k / n).
  auto append = [&](std::size_t g, const Vec3f& offset) {
    const std::size_t n = guides.strand_size(g);
    for (std::size_t k = 0; k < n; ++k) {
      const float factor = 1.f + options.tip_separation * float(k) / float(n);
      out.points.push_back(guides.strand(g)[k] + offset * factor);
    }
    const std::uint32_t b = guides.begin(g), e = guides.end(g);
    if (!guides.thickness.empty())
      out.thickness.insert(out.thickness.end(), guides.thickness.begin() + b, guides.thickness.begin() + e);
    if (!guides.transparency.empty())
      out.transparency.insert(out.transparency.end(), guides.transparency.begin() + b,
                              guides.transparency.begin() + e);
    if (!guides.colors.empty())
      out.colors.insert(out.colors.end(), guides.colors.begin() + b, guides.colors.begin() + e);
    if (!guides.root_uv.empty()) out.root_uv.push_back(guides.root_uv[g]);
    out.offsets.push_back(static_cast<std::uint32_t>(out.points.size()));
  };
  for (std::size_t g = 0; g < guides.num_strands(); ++g) {
    append(g, Vec3f::Zero());
    const auto p = guides.strand(g);
    if (p.size() < 2) continue;
    const Vec3f root_dir = p[1] - p[0];
    if (!(root_dir.squaredNorm() > 0.f)) continue;
    Vec3f t0, t1;
    perpendicular_basis(root_dir.normalized(), t0, t1);
    Rng rng = Rng::for_item(options.seed, g);
    const double r = options.max_radius;
    for (int j = 0; j < options.per_guide; ++j) {
      const float u = static_cast<float>(rng.uniform(-r, r));
      const float v = static_cast<float>(rng.uniform(-r, r));
      append(g, u * t0 + v * t1);
    }
  }
  return out;
}

}  // namespace hairfab::io
