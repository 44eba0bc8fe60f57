// Baseline `sdf`: Zhu & Bridson's particle surface; see sdf_baseline.h.
//
// The sums are splatted from each particle to the voxels within R (the
// kernel's support), in per-thread sparse grids that are then added: the
// weight sum_i w_i and sum_i w_i (x_i - x), relative to the voxel centre x
// so that float keeps the precision of a voxel far from the origin. With
// one radius for every particle, r_bar = r.
#include "hairfab/printable/sdf_baseline.h"
#include "hairfab/printable/vdb_iso_surface.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "hairfab/printable/voxel_baseline.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

struct Sums {
  openvdb::FloatGrid::Ptr weight = openvdb::FloatGrid::create(0.f);
  openvdb::Vec3SGrid::Ptr moment = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.f));
};

// Zhu & Bridson's kernel k(s) = max(0, (1 - s^2)^3) at s^2.
inline float kernel(float s2) {
  const float t = 1.f - s2;
  return t > 0.f ? t * t * t : 0.f;
}

void splat(const std::vector<Vec3f>& particles, std::size_t begin, std::size_t end, double dx,
           double kernel_radius, Sums& out) {
  auto w_acc = out.weight->getAccessor();
  auto m_acc = out.moment->getAccessor();
  const float inv_dx = float(1.0 / dx), fdx = float(dx);
  const float inv_r2 = float(1.0 / (kernel_radius * kernel_radius));
  const int reach = int(std::ceil(kernel_radius / dx));
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3f& p = particles[i];
    const int cx = int(std::lround(p.x() * inv_dx)), cy = int(std::lround(p.y() * inv_dx)),
              cz = int(std::lround(p.z() * inv_dx));
    for (int x = cx - reach; x <= cx + reach; ++x)
      for (int y = cy - reach; y <= cy + reach; ++y)
        for (int z = cz - reach; z <= cz + reach; ++z) {
          const Vec3f d = p - Vec3f(float(x) * fdx, float(y) * fdx, float(z) * fdx);
          const float w = kernel(d.squaredNorm() * inv_r2);
          if (w <= 0.f) continue;
          const openvdb::Coord c(x, y, z);
          w_acc.setValue(c, w_acc.getValue(c) + w);
          m_acc.setValue(c, m_acc.getValue(c) + openvdb::Vec3s(w * d.x(), w * d.y(), w * d.z()));
        }
  }
}

}  // namespace

void SdfOptions::validate(const std::string& path) const {
  validate_fields(*this, path);
  if (!(particle_radius_voxels < kernel_radius_spacings * sample_spacing_voxels))
    throw InvalidArgument(path + ".particle_radius_voxels",
                          "must be below the kernel radius (" +
                              detail::format_number(kernel_radius_spacings * sample_spacing_voxels) +
                              " voxels), got " + detail::format_number(particle_radius_voxels),
                          InvalidArgument::kSentence);
}

TriMesh sdf_baseline(const Strands& strands, const SdfOptions& options) {
  options.validate();
  const double kernel_voxels = options.kernel_radius_spacings * options.sample_spacing_voxels;
  const double dx = detail::checked_voxel_size(strands, options.grid,
                                               kernel_voxels + 2.0, "sdf baseline");
  const double kernel_radius = kernel_voxels * dx;
  const std::vector<Vec3f> particles =
      detail::strand_samples(strands, options.sample_spacing_voxels * dx, "sdf baseline");
  detail::init_openvdb();

  // Per-thread sums over contiguous runs of particles (neighbours along a
  // strand share voxels, so each thread's grid stays compact), then added.
  const std::size_t chunks =
      std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(),
                                                     particles.size() / 4096 + 1));
  std::vector<Sums> partial(chunks);
  parallel_for(0, chunks, [&](std::size_t c) {
    splat(particles, particles.size() * c / chunks, particles.size() * (c + 1) / chunks, dx,
          kernel_radius, partial[c]);
  }, 1);
  for (std::size_t c = 1; c < chunks; ++c) {
    openvdb::tools::compSum(*partial[0].weight, *partial[c].weight);
    openvdb::tools::compSum(*partial[0].moment, *partial[c].moment);
  }

  // phi = |x - x_bar| - r over the voxels any kernel reaches; outside
  // (the background) elsewhere.
  using openvdb::FloatGrid;
  const float r = float(options.particle_radius_voxels * dx);
  FloatGrid::Ptr phi = FloatGrid::create(float(kernel_radius));
  phi->setTransform(openvdb::math::Transform::createLinearTransform(dx));
  {
    auto phi_acc = phi->getAccessor();
    auto m_acc = partial[0].moment->getConstAccessor();
    for (auto it = partial[0].weight->cbeginValueOn(); it; ++it) {
      const float w = *it;
      if (!(w > 0.f)) continue;
      const openvdb::Vec3s offset = m_acc.getValue(it.getCoord()) / w;  // x_bar - x
      phi_acc.setValue(it.getCoord(), offset.length() - r);
    }
  }
  return detail::vdb_iso_surface(*phi, 0.0, strands.unit, "sdf baseline");
}

}  // namespace hairfab
