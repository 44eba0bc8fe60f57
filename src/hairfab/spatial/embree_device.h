// Internal (include only from .cpp files that use Embree directly: the ray
// caster and the hair renderer's scene): the one Embree device of the
// process, error checks, and the ray set-up both share.
#pragma once

#include <embree3/rtcore.h>

#include "hairfab/core/trimesh.h"

namespace hairfab::detail {

// One Embree device serves the whole process (a device owns Embree's thread
// pool and settings); created on first use, never released. Throws
// InternalError when Embree cannot create it (e.g. an unsupported CPU).
RTCDevice shared_embree_device();

// Throws InternalError naming `what` and Embree's error when the device
// reports one.
void check_embree(RTCDevice device, const char* what);

// Validates a ray query: InvalidArgument for a non-finite origin, a zero or
// non-finite direction, t_min < 0 or infinite, or a NaN t_max.
void check_ray(const Vec3f& origin, const Vec3f& direction, float t_min, float t_max);

// An RTCRay for origin + t direction, t in [t_min, t_max].
void fill_ray(RTCRay& ray, const Vec3f& origin, const Vec3f& direction, float t_min, float t_max);

// rtcIntersect1 of that ray in `scene` with `context`: the hit (geomID
// RTC_INVALID_GEOMETRY_ID when nothing is hit) and tfar its distance.
RTCRayHit intersect_ray(RTCScene scene, RTCIntersectContext& context, const Vec3f& origin,
                        const Vec3f& direction, float t_min, float t_max);

}  // namespace hairfab::detail
