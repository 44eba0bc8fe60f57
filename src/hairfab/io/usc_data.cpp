#include "hairfab/io/usc_data.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"

namespace hairfab::io {
namespace {

constexpr std::size_t kPointBytes = 3 * sizeof(float);


}  // namespace

Strands parse_usc_data(std::span<const char> bytes, const std::string& source) {
  ByteReader r(bytes, source);
  if (bytes.empty()) r.fail_at(0, "empty file (expected an int32 strand count)");

  const std::size_t count_at = r.offset();
  const auto num_strands = r.read<std::int32_t>("strand count");
  if (num_strands < 0) r.fail_at(count_at, "negative strand count " + std::to_string(num_strands));
  // Every strand needs at least its int32 point count.
  r.require_elements(static_cast<std::size_t>(num_strands), sizeof(std::int32_t), "strands");

  Strands strands;
  strands.unit = LengthUnit::kCentimeter;
  strands.offsets.reserve(static_cast<std::size_t>(num_strands) + 1);
  // Points need at least 12 bytes each, so this bound never over-allocates.
  strands.points.reserve(r.remaining() / kPointBytes);

  for (std::int32_t s = 0; s < num_strands; ++s) {
    const std::size_t n_at = r.offset();
    const auto n = r.read<std::int32_t>("point count of a strand");
    if (n < 0)
      r.fail_at(n_at,
              "strand " + std::to_string(s) + ": negative point count " + std::to_string(n));
    r.require_elements(static_cast<std::size_t>(n), kPointBytes,
                       "points of strand " + std::to_string(s));
    if (strands.points.size() + static_cast<std::size_t>(n) >
        std::numeric_limits<std::uint32_t>::max())
      r.fail_at(n_at, "more than 2^32-1 points in total");
    for (std::int32_t k = 0; k < n; ++k) {
      const std::size_t at = r.offset();
      float xyz[3];
      std::memcpy(xyz, r.read_bytes(kPointBytes, "point").data(), kPointBytes);
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        r.fail_at(at,
                "strand " + std::to_string(s) + " point " + std::to_string(k) + " is not finite");
      strands.points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    strands.offsets.push_back(static_cast<std::uint32_t>(strands.points.size()));
  }
  if (!r.at_end())
    r.fail_at(r.offset(),
            std::to_string(r.remaining()) + " trailing bytes after the last of " +
                std::to_string(num_strands) + " strands");
  return strands;
}

std::string serialize_usc_data(const Strands& strands) {
  strands.validate({.allow_empty_strands = true, .allow_single_point = true});
  constexpr auto kMax = static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
  if (strands.num_strands() > kMax)
    throw InvalidData("USC .data: " + std::to_string(strands.num_strands()) +
                      " strands do not fit an int32 count");
  const double scale = unit_scale(strands.unit, LengthUnit::kCentimeter);
  std::string out;
  out.reserve(4 + 4 * strands.num_strands() + kPointBytes * strands.num_points());
  append_pod(out, static_cast<std::int32_t>(strands.num_strands()));
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    const auto pts = strands.strand(s);
    if (pts.size() > kMax)
      throw InvalidData("USC .data: strand " + std::to_string(s) + " has too many points");
    append_pod(out, static_cast<std::int32_t>(pts.size()));
    for (const Vec3f& p : pts) {
      float xyz[3] = {p.x(), p.y(), p.z()};
      if (scale != 1.0)  // skip when already in cm so the bytes stay bit-exact
        for (float& v : xyz) v = static_cast<float>(v * scale);
      append_pod_array(out, xyz, 3);
    }
  }
  return out;
}

}  // namespace hairfab::io
