// MeshHead: a head given as a triangle mesh, as a HeadModel.
#include "hairfab/spatial/mesh_head.h"

#include <algorithm>
#include <string>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"
#include "hairfab/util/parallel.h"

namespace hairfab {
namespace {

TriMesh to_centimetres(const TriMesh& mesh) {
  TriMesh m;
  const float scale = mesh.unit == LengthUnit::kUnknown
                          ? 1.f
                          : static_cast<float>(unit_scale(mesh.unit, LengthUnit::kCentimeter));
  m.positions.reserve(mesh.positions.size());
  for (const Vec3f& p : mesh.positions) m.positions.push_back(scale * p);
  m.faces = mesh.faces;
  m.unit = LengthUnit::kCentimeter;
  return m;
}

}  // namespace

void MeshHeadOptions::validate() const { validate_fields(*this, "mesh_head"); }

MeshHead::MeshHead(const TriMesh& mesh, const MeshHeadOptions& options)
    : mesh_((options.validate(), to_centimetres(mesh))), distance_(mesh_) {
  mesh_.compute_vertex_normals();
  const auto [lo, hi] = mesh_.bounds();
  const float height = std::max(hi.y() - lo.y(), 1e-20f);
  const float half_depth = std::max(0.5f * (hi.z() - lo.z()), 1e-20f);
  const float centre_z = 0.5f * (lo.z() + hi.z());
  scalp_face_.assign(mesh_.num_faces(), 0);
  std::vector<std::uint32_t> scalp;
  for (std::size_t f = 0; f < mesh_.num_faces(); ++f) {
    const Face& t = mesh_.faces[f];
    const Vec3f c = (mesh_.positions[t[0]] + mesh_.positions[t[1]] + mesh_.positions[t[2]]) / 3.f;
    const Vec3f n = mesh_.face_normal(f);
    if (!(n.norm() > 0)) continue;
    const float y = (c.y() - lo.y()) / height, z = (c.z() - centre_z) / half_depth;
    const bool face_region = z > options.face_front && y < options.forehead_height;
    if (y >= options.scalp_min_height && n.normalized().y() >= options.min_normal_y &&
        !face_region) {
      scalp_face_[f] = 1;
      scalp.push_back(static_cast<std::uint32_t>(f));
    }
  }
  sampler_ = TriangleAreaSampler(mesh_.positions, mesh_.faces, scalp);
  if (sampler_.empty())
    throw InvalidArgument("scalp_min_height",
                          "no face of the head mesh is scalp under the heuristic (is +y up?)");
  uv_centre_ =
      Vec3f(0.5f * (lo.x() + hi.x()), lo.y() + options.scalp_min_height * height, centre_z);
  uv_half_extent_ = Vec3f(std::max(0.5f * (hi.x() - lo.x()), 1e-20f),
                          std::max((1.f - options.scalp_min_height) * height, 1e-20f), half_depth);
}

float MeshHead::signed_distance(const Vec3f& p) const {
  return distance_.signed_distance(p);
}

float MeshHead::signed_distance(const Vec3f& p, Vec3f& gradient_out) const {
  // As MeshDistance::signed_distance, from the same closest-point query.
  const MeshDistance::Closest c = distance_.closest(p);
  const Vec3f v = p - c.point;
  const float sign = v.dot(c.normal) < 0 ? -1.f : 1.f;
  gradient_out = c.distance > 1e-6f ? Vec3f(sign * v / c.distance) : c.normal;
  if (!gradient_out.allFinite() || gradient_out.isZero()) gradient_out = Vec3f::UnitY();
  return sign * c.distance;
}

Vec3f MeshHead::gradient(const Vec3f& p) const {
  Vec3f g;
  signed_distance(p, g);
  return g;
}

bool MeshHead::in_scalp(const Vec3f& p) const {
  const MeshDistance::Closest c = distance_.closest(p);
  return c.face < scalp_face_.size() && scalp_face_[c.face] != 0;
}

std::vector<ScalpSample> MeshHead::sample_scalp(std::size_t count, std::uint64_t seed) const {
  std::vector<ScalpSample> out(count);
  parallel_for(
      0, count,
      [&](std::size_t i) {
        Rng rng = Rng::for_item(seed, i);
        TriangleAreaSampler::Sample s;
        Vec3f p = Vec3f::Zero();
        // Points pushed out near a concave edge may have a non-scalp face as
        // their closest: those are redrawn (rare, keeps the density uniform).
        for (int attempt = 0; attempt < 64; ++attempt) {
          s = attempt == 0 ? sampler_.stratified(i, count, rng) : sampler_.uniform(rng);
          p = push_outside(*this, s.point);
          if (in_scalp(p)) break;
        }
        const Face& t = mesh_.faces[s.face];
        Vec3f n = s.barycentric[0] * mesh_.normals[t[0]] + s.barycentric[1] * mesh_.normals[t[1]] +
                  s.barycentric[2] * mesh_.normals[t[2]];
        const Vec3f fn = mesh_.face_normal(s.face).normalized();
        n = n.norm() > 1e-6f && n.dot(fn) > 0 ? Vec3f(n.normalized()) : fn;
        ScalpSample& r = out[i];
        r.position = p;
        r.normal = n;
        r.uv = scalp_uv((p - uv_centre_).cwiseQuotient(uv_half_extent_).normalized());
      },
      256);
  return out;
}

}  // namespace hairfab
