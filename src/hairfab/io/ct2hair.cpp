#include "hairfab/io/ct2hair.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "hairfab/io/byte_reader.h"

namespace hairfab::io {
namespace {

constexpr std::size_t kPointFloats = 7;
constexpr std::size_t kPointBytes = kPointFloats * sizeof(float);


}  // namespace

Strands parse_ct2hair(std::span<const char> bytes, const std::string& source,
                      Ct2HairExtras* extras) {
  ByteReader r(bytes, source);
  if (bytes.empty()) r.fail_at(0, "empty file (expected an int32 strand count)");
  const auto num_strands = r.read<std::int32_t>("strand count");
  if (num_strands < 0) r.fail_at(0, "negative strand count " + std::to_string(num_strands));
  r.require_elements(static_cast<std::size_t>(num_strands), sizeof(std::int32_t), "strands");

  Strands strands;
  strands.unit = LengthUnit::kMillimeter;
  strands.offsets.reserve(static_cast<std::size_t>(num_strands) + 1);
  const std::size_t max_points = r.remaining() / kPointBytes;  // bounds every reserve
  strands.points.reserve(max_points);
  std::vector<Vec3f> vectors;
  std::vector<float> labels;
  vectors.reserve(max_points);
  if (extras) labels.reserve(max_points);
  bool all_zero = true, all_unit_range = true;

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
      float v[kPointFloats];
      std::memcpy(v, r.read_bytes(kPointBytes, "point").data(), kPointBytes);
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        r.fail_at(at,
                "strand " + std::to_string(s) + " point " + std::to_string(k) + " is not finite");
      strands.points.emplace_back(v[0], v[1], v[2]);
      for (int c = 3; c < 6; ++c) {
        all_zero = all_zero && v[c] == 0.0f;
        all_unit_range = all_unit_range && v[c] >= 0.0f && v[c] <= 1.0f;  // false for NaN
      }
      vectors.emplace_back(v[3], v[4], v[5]);
      if (extras) labels.push_back(v[6]);
    }
    strands.offsets.push_back(static_cast<std::uint32_t>(strands.points.size()));
  }
  if (!r.at_end())
    r.fail_at(r.offset(),
            std::to_string(r.remaining()) + " trailing bytes after the last of " +
                std::to_string(num_strands) + " strands");
  if (!all_zero && all_unit_range) strands.colors = vectors;
  if (extras) {
    extras->vectors = std::move(vectors);
    extras->labels = std::move(labels);
  }
  return strands;
}

std::string serialize_ct2hair(const Strands& strands) {
  strands.validate({.allow_empty_strands = true, .allow_single_point = true});
  constexpr auto kMax = static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
  if (strands.num_strands() > kMax)
    throw InvalidData("CT2Hair .bin: " + std::to_string(strands.num_strands()) +
                      " strands do not fit an int32 count");
  const double scale = unit_scale(strands.unit, LengthUnit::kMillimeter);
  std::string out;
  out.reserve(4 + 4 * strands.num_strands() + kPointBytes * strands.num_points());
  append_pod(out, static_cast<std::int32_t>(strands.num_strands()));
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    if (strands.strand_size(s) > kMax)
      throw InvalidData("CT2Hair .bin: strand " + std::to_string(s) + " has too many points");
    append_pod(out, static_cast<std::int32_t>(strands.strand_size(s)));
    for (std::uint32_t p = strands.begin(s); p < strands.end(s); ++p) {
      const Vec3f& x = strands.points[p];
      float v[kPointFloats] = {x.x(), x.y(), x.z(), 0, 0, 0, 0};
      if (scale != 1.0)  // skip when already in mm so the bytes stay bit-exact
        for (int c = 0; c < 3; ++c) v[c] = static_cast<float>(v[c] * scale);
      if (!strands.colors.empty()) {
        v[3] = strands.colors[p].x();
        v[4] = strands.colors[p].y();
        v[5] = strands.colors[p].z();
      }
      append_pod_array(out, v, kPointFloats);
    }
  }
  return out;
}

}  // namespace hairfab::io
