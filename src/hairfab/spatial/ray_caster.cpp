// RayCaster on Embree 3; see ray_caster.h.
//
// One Embree device serves the whole process (a device owns Embree's thread
// pool and settings; creating one per caster would be wasteful); every scene
// retains it. The mesh is copied into buffers owned by the caster and shared
// with Embree (rtcSetSharedGeometryBuffer), so Embree holds no second copy.
// ignore_face is an intersection-context filter (Embree's documented way to
// pass per-query data to a filter: the context is the first member of a
// larger struct), which rejects hits on that triangle while traversal goes on,
// so the closest other hit is still found in one traversal.
#include "hairfab/spatial/ray_caster.h"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

#include "hairfab/spatial/embree_device.h"
#include "hairfab/util/error.h"

namespace hairfab {
namespace {

// Intersection context carrying the face to skip. Embree passes the context
// pointer it was given to the filter unchanged.
struct IgnoreContext {
  RTCIntersectContext base;
  unsigned int ignore_face;
};

void ignore_face_filter(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const IgnoreContext*>(args->context);
  for (unsigned int i = 0; i < args->N; ++i)
    if (args->valid[i] != 0 && RTCHitN_primID(args->hit, args->N, i) == ctx->ignore_face)
      args->valid[i] = 0;
}

}  // namespace

struct RayCaster::Impl {
  // x, y, z per vertex plus one float of padding: Embree reads vertices with
  // 16-byte loads, so the buffer must extend 4 bytes past the last vertex.
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;  // 3 per face
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }

  Vec3f position(std::uint32_t v) const {
    return Vec3f(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]);
  }
};

RayCaster::RayCaster(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  mesh.validate();  // InvalidData for bad indices and non-finite positions
  if (mesh.faces.empty()) throw InvalidData("RayCaster: mesh has no faces");
  if (mesh.positions.size() >= std::size_t{0xFFFFFFFFu} ||
      mesh.faces.size() >= std::size_t{0xFFFFFFFFu})
    throw InvalidData("RayCaster: mesh too large for 32-bit indices");

  Impl& im = *impl_;
  im.vertices.resize(3 * mesh.positions.size() + 1, 0.f);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    for (int k = 0; k < 3; ++k) im.vertices[3 * v + k] = mesh.positions[v][k];
  im.indices.resize(3 * mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) im.indices[3 * f + k] = mesh.faces[f][k];

  RTCDevice device = detail::shared_embree_device();
  im.scene = rtcNewScene(device);
  detail::check_embree(device, "rtcNewScene");
  // Robust: no traversal shortcuts that lose hits at edges and vertices
  // (thickness rays start on the surface). Context filter: ignore_face.
  rtcSetSceneFlags(im.scene, static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST |
                                                        RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION));
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  detail::check_embree(device, "rtcNewGeometry");
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             im.vertices.data(), 0, 3 * sizeof(float), mesh.positions.size());
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, im.indices.data(),
                             0, 3 * sizeof(std::uint32_t), mesh.faces.size());
  rtcCommitGeometry(geom);
  rtcAttachGeometry(im.scene, geom);  // geometry id 0
  rtcReleaseGeometry(geom);           // the scene holds it now
  rtcCommitScene(im.scene);
  detail::check_embree(device, "building the ray-tracing scene");
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::size_t RayCaster::num_faces() const { return impl_->indices.size() / 3; }

std::optional<RayCaster::Hit> RayCaster::intersect(const Vec3f& origin, const Vec3f& direction,
                                                   float t_min, float t_max,
                                                   std::uint32_t ignore_face) const {
  detail::check_ray(origin, direction, t_min, t_max);
  if (t_min > t_max) return std::nullopt;
  IgnoreContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.ignore_face = ignore_face;
  if (ignore_face != kNoFace) ctx.base.filter = &ignore_face_filter;

  const RTCRayHit rh =
      detail::intersect_ray(impl_->scene, ctx.base, origin, direction, t_min, t_max);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

  Hit hit;
  hit.distance = rh.ray.tfar;
  hit.face = rh.hit.primID;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  // The normal from our own copy, by the face's winding (counter-clockwise
  // seen from outside), independent of Embree's Ng convention.
  const std::uint32_t* f = &impl_->indices[3 * std::size_t{hit.face}];
  const Vec3f p0 = impl_->position(f[0]);
  const Vec3f n = (impl_->position(f[1]) - p0).cross(impl_->position(f[2]) - p0);
  const float len = n.norm();
  hit.geometric_normal = len > 0.f ? Vec3f(n / len) : Vec3f::Zero();
  return hit;
}

bool RayCaster::occluded(const Vec3f& origin, const Vec3f& direction, float t_min,
                         float t_max) const {
  detail::check_ray(origin, direction, t_min, t_max);
  if (t_min > t_max) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  detail::fill_ray(ray, origin, direction, t_min, t_max);
  rtcOccluded1(impl_->scene, &ctx, &ray);
  // Embree sets tfar to -inf when the ray is occluded.
  return ray.tfar < 0.f;
}

}  // namespace hairfab
