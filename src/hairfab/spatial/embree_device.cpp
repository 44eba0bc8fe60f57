// The shared Embree device and ray helpers; see embree_device.h.
#include "hairfab/spatial/embree_device.h"

#include <cmath>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab::detail {
namespace {

std::string embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "none";
    case RTC_ERROR_UNKNOWN: return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "code " + std::to_string(static_cast<int>(e));
}

}  // namespace

RTCDevice shared_embree_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (d == nullptr)
      throw InternalError("Embree: rtcNewDevice failed (" +
                          embree_error_name(rtcGetDeviceError(nullptr)) + ")");
    return d;
  }();
  return device;
}

void check_embree(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw InternalError(std::string("Embree: ") + what + " failed (" + embree_error_name(e) + ")");
}

void check_ray(const Vec3f& origin, const Vec3f& direction, float t_min, float t_max) {
  if (!origin.allFinite()) throw InvalidArgument("origin", "must be finite");
  if (!direction.allFinite() || direction.squaredNorm() == 0.f)
    throw InvalidArgument("direction", "must be finite and non-zero");
  // Embree's ray segments start at or after the origin.
  if (!(t_min >= 0.f) || std::isinf(t_min))
    throw InvalidArgument("t_min", "must be finite and >= 0, got " + std::to_string(t_min));
  if (std::isnan(t_max)) throw InvalidArgument("t_max", "must not be NaN");
}

void fill_ray(RTCRay& ray, const Vec3f& origin, const Vec3f& direction, float t_min, float t_max) {
  ray.org_x = origin.x();
  ray.org_y = origin.y();
  ray.org_z = origin.z();
  ray.dir_x = direction.x();
  ray.dir_y = direction.y();
  ray.dir_z = direction.z();
  ray.tnear = t_min;
  ray.tfar = t_max;
  ray.time = 0.f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
}

RTCRayHit intersect_ray(RTCScene scene, RTCIntersectContext& context, const Vec3f& origin,
                        const Vec3f& direction, float t_min, float t_max) {
  RTCRayHit rh;
  fill_ray(rh.ray, origin, direction, t_min, t_max);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  for (unsigned int& id : rh.hit.instID) id = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &context, &rh);
  return rh;
}

}  // namespace hairfab::detail
