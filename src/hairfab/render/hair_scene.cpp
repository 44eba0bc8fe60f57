// HairScene on Embree 3; see hair_scene.h.
//
// Layout (Embree 3 API, RTC_GEOMETRY_TYPE_*_CURVE(3)): the curve geometry
// (geometry id 0) has a vertex buffer of float4 (x, y, z, radius) control
// points and an index buffer with one 32-bit entry per segment, the index of
// its first control point (2 consecutive points for the linear basis, 4 for
// Catmull-Rom). Linear curves use the strands' points as they are; Catmull-
// Rom strands get their first and last points repeated, so that segment j of
// a strand runs exactly from point j to point j+1. For linear curves a flags
// buffer (RTC_BUFFER_TYPE_FLAGS, one byte per segment) says which segments
// have a left/right neighbour in the same strand, so that round linear
// segments join properly (Embree renders the start sphere only where there
// is no left neighbour). The optional mesh is geometry id 1. All buffers are
// owned here and shared with Embree (rtcSetSharedGeometryBuffer); the hit
// attributes (tangent, axis point, radius) are evaluated from the same copy.
//
// One Embree device serves every HairScene (as RayCaster does for its
// scenes; the two devices are separate since ray_caster.cpp keeps its own
// private). Scenes are built with RTC_BUILD_QUALITY_HIGH (static geometry).
#include "hairfab/render/hair_scene.h"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hairfab/spatial/embree_device.h"
#include "hairfab/util/error.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

constexpr unsigned int kCurveGeometry = 0;
constexpr unsigned int kMeshGeometry = 1;

// A unit vector perpendicular to the unit vector v.
Vec3f any_perpendicular(const Vec3f& v) {
  const Vec3f other = std::abs(v.x()) < 0.9f ? Vec3f::UnitX() : Vec3f::UnitY();
  return v.cross(other).normalized();
}

// A point of a curve segment: position, radius, derivative of the position.
struct CurvePoint {
  Vec3f position;
  float radius;
  Vec3f derivative;
};

// Uniform Catmull-Rom (through p1 and p2, tangents (p2 - p0) / 2 and
// (p3 - p1) / 2), as Embree's RTC_GEOMETRY_TYPE_*_CATMULL_ROM_CURVE.
CurvePoint eval_catmull_rom(const Eigen::Vector4f* p, float u) {
  const float u2 = u * u, u3 = u2 * u;
  const float w0 = 0.5f * (-u3 + 2.f * u2 - u);
  const float w1 = 0.5f * (3.f * u3 - 5.f * u2 + 2.f);
  const float w2 = 0.5f * (-3.f * u3 + 4.f * u2 + u);
  const float w3 = 0.5f * (u3 - u2);
  const float d0 = 0.5f * (-3.f * u2 + 4.f * u - 1.f);
  const float d1 = 0.5f * (9.f * u2 - 10.f * u);
  const float d2 = 0.5f * (-9.f * u2 + 8.f * u + 1.f);
  const float d3 = 0.5f * (3.f * u2 - 2.f * u);
  const Eigen::Vector4f value = w0 * p[0] + w1 * p[1] + w2 * p[2] + w3 * p[3];
  const Eigen::Vector4f deriv = d0 * p[0] + d1 * p[1] + d2 * p[2] + d3 * p[3];
  return {value.head<3>(), value.w(), deriv.head<3>()};
}

CurvePoint eval_linear(const Eigen::Vector4f* p, float u) {
  const Eigen::Vector4f value = (1.f - u) * p[0] + u * p[1];
  return {value.head<3>(), value.w(), (p[1] - p[0]).head<3>()};
}

}  // namespace

void HairSceneOptions::validate() const {
  validate_fields(*this, "scene");
  switch (curve_type) {
    case HairCurveType::kRoundLinear:
    case HairCurveType::kFlatLinear:
    case HairCurveType::kRoundCatmullRom:
      return;
  }
  throw InvalidArgument("scene.curve_type",
                        "is not a curve type: " + std::to_string(static_cast<int>(curve_type)),
                        InvalidArgument::kSentence);
}

float bonneel_fibre_radius(const Strands& strands) {
  constexpr double kRadiusMm = 0.12;
  if (strands.unit != LengthUnit::kUnknown) return float(kRadiusMm / millimeters_per(strands.unit));
  float lo = std::numeric_limits<float>::max(), hi = -lo;
  for (const Vec3f& p : strands.points) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  const double height = hi > lo ? double(hi - lo) : 1.0;
  log_info("render: the strands carry no unit; taking their height as 250 mm for the fibre radius");
  return float(kRadiusMm * height / 250.0);
}

struct HairScene::Impl {
  HairCurveType curve_type = HairCurveType::kRoundLinear;
  std::size_t num_strands = 0;
  // Curves: control points, first control point of each segment, the
  // segment's global start point in the Strands, its strand, and (linear
  // only) the neighbour flags.
  std::vector<Eigen::Vector4f> control_points;
  std::vector<std::uint32_t> curve_indices;
  std::vector<std::uint32_t> segment_start;
  std::vector<std::uint32_t> segment_strand;
  std::vector<std::uint8_t> curve_flags;
  // Mesh: x, y, z per vertex plus one float of padding (Embree reads
  // triangle vertices with 16-byte loads); 3 indices per face.
  std::vector<float> mesh_vertices;
  std::vector<std::uint32_t> mesh_indices;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }

  Vec3f mesh_position(std::uint32_t v) const {
    return Vec3f(mesh_vertices[3 * v], mesh_vertices[3 * v + 1], mesh_vertices[3 * v + 2]);
  }

  CurvePoint eval_curve(std::uint32_t prim, float u) const {
    const Eigen::Vector4f* p = &control_points[curve_indices[prim]];
    return curve_type == HairCurveType::kRoundCatmullRom ? eval_catmull_rom(p, u)
                                                         : eval_linear(p, u);
  }

  void fill_strand_hit(const RTCRayHit& rh, const Vec3f& origin, const Vec3f& direction,
                       HairHit& hit) const;
  void fill_mesh_hit(const RTCRayHit& rh, const Vec3f& direction, HairHit& hit) const;
};

HairScene::HairScene(const Strands& strands, const TriMesh* mesh, const HairSceneOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  StrandsValidateOptions strand_checks;
  strand_checks.allow_empty_strands = true;
  strand_checks.allow_single_point = true;
  strands.validate(strand_checks);  // InvalidData: NaN/Inf points, bad offsets or attributes
  const bool use_thickness = options.radius == 0.f;
  if (use_thickness && strands.thickness.empty() && strands.num_points() > 0)
    throw InvalidArgument("scene.radius",
                          "must be > 0 when the strands carry no per-point thickness",
                          InvalidArgument::kSentence);
  const float radius = options.radius             ? *options.radius
                       : strands.num_points() > 0 ? bonneel_fibre_radius(strands)
                                                  : 0.f;
  if (mesh != nullptr) {
    mesh->validate();  // InvalidData: bad indices, non-finite positions
    if (mesh->faces.empty()) throw InvalidData("HairScene: mesh has no faces");
    if (mesh->unit != LengthUnit::kUnknown && strands.unit != LengthUnit::kUnknown &&
        mesh->unit != strands.unit && strands.num_points() > 0)
      throw InvalidData(std::string("HairScene: strands are in ") +
                        std::string(unit_name(strands.unit)) + " but the mesh is in " +
                        std::string(unit_name(mesh->unit)));
  }
  const bool catmull_rom = options.curve_type == HairCurveType::kRoundCatmullRom;
  // Catmull-Rom adds 2 phantom points per strand.
  const std::size_t max_control_points =
      strands.num_points() + (catmull_rom ? 2 * strands.num_strands() : 0);
  if (max_control_points >= std::size_t{0xFFFFFFFFu} ||
      (mesh != nullptr && (mesh->positions.size() >= std::size_t{0xFFFFFFFFu / 3} ||
                           mesh->faces.size() >= std::size_t{0xFFFFFFFFu / 3})))
    throw InvalidData("HairScene: input too large for 32-bit indices");

  Impl& im = *impl_;
  im.curve_type = options.curve_type;
  im.num_strands = strands.num_strands();

  // Control points and segments.
  const auto radius_of = [&](std::size_t point) {
    return use_thickness ? 0.5f * strands.thickness[point] : radius;
  };
  const auto control_point = [&](std::size_t point) {
    const Vec3f& p = strands.points[point];
    return Eigen::Vector4f(p.x(), p.y(), p.z(), radius_of(point));
  };
  im.control_points.reserve(max_control_points);
  im.curve_indices.reserve(strands.num_points());
  im.segment_start.reserve(strands.num_points());
  im.segment_strand.reserve(strands.num_points());
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const std::uint32_t begin = strands.begin(s), end = strands.end(s);
    if (end - begin < 2) continue;  // no segment
    // Control point of strand point `begin` (Catmull-Rom: after the phantom).
    const auto first = static_cast<std::uint32_t>(im.control_points.size()) + (catmull_rom ? 1 : 0);
    if (catmull_rom) im.control_points.push_back(control_point(begin));
    for (std::uint32_t i = begin; i < end; ++i) im.control_points.push_back(control_point(i));
    if (catmull_rom) im.control_points.push_back(control_point(end - 1));
    for (std::uint32_t i = begin; i + 1 < end; ++i) {
      if (strands.points[i] == strands.points[i + 1]) continue;  // zero length
      const std::uint32_t local = i - begin;
      im.curve_indices.push_back(first + local - (catmull_rom ? 1 : 0));
      im.segment_start.push_back(i);
      im.segment_strand.push_back(static_cast<std::uint32_t>(s));
    }
  }
  const std::size_t num_segments = im.segment_start.size();
  if (!catmull_rom) {
    // Neighbours: the segment before/after in the same strand, kept (not of
    // zero length), sharing the joint point.
    im.curve_flags.assign(num_segments, 0);
    for (std::size_t k = 0; k + 1 < num_segments; ++k) {
      if (im.segment_strand[k] == im.segment_strand[k + 1] &&
          im.segment_start[k] + 1 == im.segment_start[k + 1]) {
        im.curve_flags[k] |= RTC_CURVE_FLAG_NEIGHBOR_RIGHT;
        im.curve_flags[k + 1] |= RTC_CURVE_FLAG_NEIGHBOR_LEFT;
      }
    }
  }
  if (num_segments == 0 && mesh == nullptr)
    throw InvalidData(
        "HairScene: nothing to trace (no strand segment of non-zero length and "
        "no mesh)");

  RTCDevice device = detail::shared_embree_device();
  im.scene = rtcNewScene(device);
  detail::check_embree(device, "rtcNewScene");
  // Context filter: ignore_segment.
  rtcSetSceneFlags(im.scene,
                   static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION |
                                              (options.robust ? RTC_SCENE_FLAG_ROBUST : 0)));
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);

  if (num_segments > 0) {
    RTCGeometryType type = RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE;
    if (options.curve_type == HairCurveType::kFlatLinear)
      type = RTC_GEOMETRY_TYPE_FLAT_LINEAR_CURVE;
    else if (catmull_rom)
      type = RTC_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE;
    RTCGeometry geom = rtcNewGeometry(device, type);
    detail::check_embree(device, "rtcNewGeometry (curves)");
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                               im.control_points.data(), 0, sizeof(Eigen::Vector4f),
                               im.control_points.size());
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                               im.curve_indices.data(), 0, sizeof(std::uint32_t), num_segments);
    if (!catmull_rom)
      rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_FLAGS, 0, RTC_FORMAT_UCHAR,
                                 im.curve_flags.data(), 0, sizeof(std::uint8_t), num_segments);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(im.scene, geom, kCurveGeometry);
    rtcReleaseGeometry(geom);  // the scene holds it now
    detail::check_embree(device, "creating the curve geometry");
  }

  if (mesh != nullptr) {
    im.mesh_vertices.resize(3 * mesh->positions.size() + 1, 0.f);
    for (std::size_t v = 0; v < mesh->positions.size(); ++v)
      for (int k = 0; k < 3; ++k) im.mesh_vertices[3 * v + k] = mesh->positions[v][k];
    im.mesh_indices.resize(3 * mesh->faces.size());
    for (std::size_t f = 0; f < mesh->faces.size(); ++f)
      for (int k = 0; k < 3; ++k) im.mesh_indices[3 * f + k] = mesh->faces[f][k];
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    detail::check_embree(device, "rtcNewGeometry (mesh)");
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               im.mesh_vertices.data(), 0, 3 * sizeof(float),
                               mesh->positions.size());
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               im.mesh_indices.data(), 0, 3 * sizeof(std::uint32_t),
                               mesh->faces.size());
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(im.scene, geom, kMeshGeometry);
    rtcReleaseGeometry(geom);
    detail::check_embree(device, "creating the mesh geometry");
  }

  rtcCommitScene(im.scene);
  detail::check_embree(device, "building the ray-tracing scene");
}

HairScene::~HairScene() = default;
HairScene::HairScene(HairScene&&) noexcept = default;
HairScene& HairScene::operator=(HairScene&&) noexcept = default;

std::size_t HairScene::num_strands() const {
  return impl_->num_strands;
}
std::size_t HairScene::num_segments() const {
  return impl_->segment_start.size();
}
std::size_t HairScene::num_faces() const {
  return impl_->mesh_indices.size() / 3;
}
HairCurveType HairScene::curve_type() const {
  return impl_->curve_type;
}

std::pair<Vec3f, Vec3f> HairScene::bounds() const {
  RTCBounds b;
  rtcGetSceneBounds(impl_->scene, &b);
  return {Vec3f(b.lower_x, b.lower_y, b.lower_z), Vec3f(b.upper_x, b.upper_y, b.upper_z)};
}

void HairScene::Impl::fill_strand_hit(const RTCRayHit& rh, const Vec3f& origin,
                                      const Vec3f& direction, HairHit& hit) const {
  const std::uint32_t prim = rh.hit.primID;
  hit.kind = HairHitKind::kStrand;
  hit.strand = segment_strand[prim];
  hit.segment = segment_start[prim];
  hit.u = std::clamp(rh.hit.u, 0.f, 1.f);
  const CurvePoint axis = eval_curve(prim, hit.u);
  hit.radius = std::max(axis.radius, 0.f);

  // x: the tangent (segments have non-zero length; a Catmull-Rom derivative
  // can still vanish at a cusp: fall back to the chord).
  Vec3f tangent = axis.derivative;
  if (!(tangent.squaredNorm() > 0.f)) {
    const Eigen::Vector4f* p = &control_points[curve_indices[prim]];
    tangent = curve_type == HairCurveType::kRoundCatmullRom ? (p[2] - p[1]).head<3>()
                                                            : (p[1] - p[0]).head<3>();
  }
  tangent.normalize();
  hit.tangent = tangent;

  // z: -direction made perpendicular to x; y = z x x.
  const Vec3f wo = -direction.normalized();
  Vec3f z = wo - wo.dot(tangent) * tangent;
  if (z.squaredNorm() < 1e-12f) {
    // The ray runs along the fibre: the surface normal, else any.
    const Vec3f ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    z = ng - ng.dot(tangent) * tangent;
    if (!(z.squaredNorm() > 0.f)) z = any_perpendicular(tangent);
  }
  z.normalize();
  const Vec3f y = z.cross(tangent);
  hit.fibre_normal = z;
  hit.fibre_bitangent = y;
  hit.h =
      hit.radius > 0.f ? std::clamp((origin - axis.position).dot(y) / hit.radius, -1.f, 1.f) : 0.f;

  // Geometric normal: Embree's surface normal for round curves (flat curves
  // report the tangent there), facing the ray.
  Vec3f n = z;
  if (curve_type != HairCurveType::kFlatLinear) {
    const Vec3f ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    if (ng.allFinite() && ng.squaredNorm() > 0.f) n = ng.normalized();
  }
  if (n.dot(direction) > 0.f) n = -n;
  hit.geometric_normal = n;
}

void HairScene::Impl::fill_mesh_hit(const RTCRayHit& rh, const Vec3f& direction,
                                    HairHit& hit) const {
  hit.kind = HairHitKind::kMesh;
  hit.face = rh.hit.primID;
  hit.bary_u = rh.hit.u;
  hit.bary_v = rh.hit.v;
  // The normal from our own copy, by the face's winding (counter-clockwise
  // seen from outside), independent of Embree's Ng convention.
  const std::uint32_t* f = &mesh_indices[3 * std::size_t{hit.face}];
  const Vec3f p0 = mesh_position(f[0]);
  Vec3f n = (mesh_position(f[1]) - p0).cross(mesh_position(f[2]) - p0);
  const float len = n.norm();
  n = len > 0.f ? Vec3f(n / len) : Vec3f(-direction.normalized());
  hit.front_face = n.dot(direction) < 0.f;
  hit.geometric_normal = hit.front_face ? n : Vec3f(-n);
}

namespace {

// Intersection context carrying the segment to skip (Embree passes the
// context pointer given to rtcIntersect1 to the filter unchanged).
struct IgnoreSegmentContext {
  RTCIntersectContext base;
  const std::uint32_t* segment_start;  // per curve primitive
  std::uint32_t ignore;                // a segment's global start point
};

// Segment starts s - 1 and s + 1 exist only on the strand of s (a strand's
// last point starts no segment), so no strand test is needed.
void ignore_segment_filter(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const IgnoreSegmentContext*>(args->context);
  for (unsigned int i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0 || RTCHitN_geomID(args->hit, args->N, i) != kCurveGeometry) continue;
    const std::uint32_t start = ctx->segment_start[RTCHitN_primID(args->hit, args->N, i)];
    if (start + 1 >= ctx->ignore && start <= ctx->ignore + 1) args->valid[i] = 0;
  }
}

IgnoreSegmentContext make_context(const std::vector<std::uint32_t>& segment_start,
                                  std::uint32_t ignore) {
  IgnoreSegmentContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.segment_start = segment_start.data();
  ctx.ignore = ignore;
  if (ignore != HairScene::kNoSegment && !segment_start.empty())
    ctx.base.filter = &ignore_segment_filter;
  return ctx;
}

}  // namespace

std::optional<HairHit> HairScene::intersect(const Vec3f& origin, const Vec3f& direction,
                                            float t_min, float t_max,
                                            std::uint32_t ignore_segment) const {
  detail::check_ray(origin, direction, t_min, t_max);
  if (t_min > t_max) return std::nullopt;
  IgnoreSegmentContext ctx = make_context(impl_->segment_start, ignore_segment);
  const RTCRayHit rh =
      detail::intersect_ray(impl_->scene, ctx.base, origin, direction, t_min, t_max);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

  HairHit hit;
  hit.distance = rh.ray.tfar;
  hit.position = origin + hit.distance * direction;
  if (rh.hit.geomID == kCurveGeometry)
    impl_->fill_strand_hit(rh, origin, direction, hit);
  else
    impl_->fill_mesh_hit(rh, direction, hit);
  return hit;
}

bool HairScene::occluded(const Vec3f& origin, const Vec3f& direction, float t_min,
                         float t_max, std::uint32_t ignore_segment) const {
  detail::check_ray(origin, direction, t_min, t_max);
  if (t_min > t_max) return false;
  IgnoreSegmentContext ctx = make_context(impl_->segment_start, ignore_segment);
  RTCRay ray;
  detail::fill_ray(ray, origin, direction, t_min, t_max);
  rtcOccluded1(impl_->scene, &ctx.base, &ray);
  // Embree sets tfar to -inf when the ray is occluded.
  return ray.tfar < 0.f;
}

namespace {

// Context of count_strand_hits: the ignore_segment rule plus the distinct
// segments counted so far.
struct CountContext {
  RTCIntersectContext base;
  const std::uint32_t* segment_start;
  std::uint32_t ignore;
  std::uint32_t max_count;
  std::uint32_t count = 0;
  bool blocked_by_mesh = false;
  bool saturated = false;
  std::uint32_t counted[HairScene::kMaxStrandCount];  // segment starts
};

void count_filter(const RTCFilterFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<CountContext*>(args->context);
  for (unsigned int i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    if (RTCHitN_geomID(args->hit, args->N, i) != kCurveGeometry) {
      ctx->blocked_by_mesh = true;  // accepted: ends the occlusion query
      continue;
    }
    const std::uint32_t start = ctx->segment_start[RTCHitN_primID(args->hit, args->N, i)];
    const auto near = [start](std::uint32_t other) { return start + 1 >= other && start <= other + 1; };
    if (ctx->ignore != HairScene::kNoSegment && near(ctx->ignore)) {
      args->valid[i] = 0;
      continue;
    }
    bool seen = false;
    for (std::uint32_t k = 0; k < ctx->count && !seen; ++k) seen = near(ctx->counted[k]);
    if (!seen) ctx->counted[ctx->count++] = start;
    if (ctx->count >= ctx->max_count) {
      ctx->saturated = true;  // accepted: stop traversal
      continue;
    }
    args->valid[i] = 0;  // rejected: traversal continues past this fibre
  }
}

}  // namespace

HairScene::StrandCrossings HairScene::count_strand_hits(const Vec3f& origin,
                                                        const Vec3f& direction, float t_min,
                                                        float t_max, std::uint32_t ignore_segment,
                                                        std::uint32_t max_count) const {
  detail::check_ray(origin, direction, t_min, t_max);
  StrandCrossings out;
  if (t_min > t_max) return out;
  CountContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.filter = &count_filter;
  ctx.segment_start = impl_->segment_start.data();
  ctx.ignore = ignore_segment;
  ctx.max_count = std::clamp<std::uint32_t>(max_count, 1u, kMaxStrandCount);
  RTCRay ray;
  detail::fill_ray(ray, origin, direction, t_min, t_max);
  rtcOccluded1(impl_->scene, &ctx.base, &ray);
  out.count = ctx.count;
  out.saturated = ctx.saturated;
  // A strand hit accepted at saturation also ends the query; only a mesh
  // hit means blocked (the filter may have seen a mesh hit before
  // saturating, in which case the light is blocked anyway).
  out.blocked_by_mesh = ctx.blocked_by_mesh;
  return out;
}

}  // namespace hairfab
