#include "hairfab/io/cyhair.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "hairfab/io/byte_reader.h"
#include "hairfab/util/check.h"

namespace hairfab::io {
namespace {

constexpr std::size_t kHeaderBytes = 128;
constexpr std::size_t kInfoBytes = 88;
constexpr std::uint32_t kSegmentsBit = 1, kPointsBit = 2, kThicknessBit = 4, kTransparencyBit = 8,
                        kColorsBit = 16;
constexpr std::uint32_t kKnownBits = 31;
// cyHairFile's defaults for a file that sets nothing (cyHairFile::Initialize).
constexpr float kLibThickness = 1.0f, kLibTransparency = 0.0f, kLibColor = 1.0f;
// Byte offsets of header fields, for error messages.
constexpr std::size_t kHairCountAt = 4, kArraysAt = 12, kSegmentsAt = 16, kThicknessAt = 20,
                      kTransparencyAt = 24, kColorAt = 28;


bool finite3(const float* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// "strand s point k" of global point index p (error path only).
std::string point_name(const Strands& s, std::size_t p) {
  auto it = std::upper_bound(s.offsets.begin(), s.offsets.end(), static_cast<std::uint32_t>(p));
  const std::size_t strand = static_cast<std::size_t>(it - s.offsets.begin()) - 1;
  return "strand " + std::to_string(strand) + " point " + std::to_string(p - s.offsets[strand]);
}

}  // namespace

Strands parse_cyhair(std::span<const char> bytes, const std::string& source) {
  ByteReader r(bytes, source);
  if (bytes.empty()) r.fail_at(0, "empty file (expected a 128-byte cyHair header)");
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), "HAIR", 4) != 0)
    r.fail_at(0, "not a cyHair file: expected the signature \"HAIR\"");
  r.require(kHeaderBytes, "cyHair header");
  r.skip(4, "signature");
  const auto num_hairs = r.read<std::uint32_t>("hair count");
  const auto num_points = r.read<std::uint32_t>("point count");
  const auto arrays = r.read<std::uint32_t>("array flags");
  const auto d_segments = r.read<std::uint32_t>("default segment count");
  const auto d_thickness = r.read<float>("default thickness");
  const auto d_transparency = r.read<float>("default transparency");
  float d_color[3];
  for (float& c : d_color) c = r.read<float>("default color");
  r.skip(kInfoBytes, "info");

  if (arrays & ~kKnownBits)
    r.fail_at(
        kArraysAt, "unknown bits in the array flags 0x" + [&] {
          char buf[16];
          std::snprintf(buf, sizeof buf, "%x", arrays);
          return std::string(buf);
        }() + " (known: segments 1, points 2, thickness 4, transparency 8, colors 16)");
  if (!(arrays & kPointsBit) && num_points > 0)
    r.fail_at(
        kArraysAt,
        "no point array (bit 1 of the array flags) for " + std::to_string(num_points) + " points");

  // The whole payload is known from the header: check it against the file
  // size before allocating anything.
  const std::uint64_t S = num_hairs, P = num_points;
  std::uint64_t need = 0;
  if (arrays & kSegmentsBit) need += 2 * S;
  if (arrays & kPointsBit) need += 12 * P;
  if (arrays & kThicknessBit) need += 4 * P;
  if (arrays & kTransparencyBit) need += 4 * P;
  if (arrays & kColorsBit) need += 12 * P;
  if (need > r.remaining())
    r.fail_at(kHairCountAt,
            "truncated: the header promises " + std::to_string(S) + " hairs and " +
                std::to_string(P) + " points (" + std::to_string(need) +
                " bytes of arrays) but only " + std::to_string(r.remaining()) +
                " bytes follow the header");
  if (need < r.remaining())
    r.fail_at(kHeaderBytes + need,
            std::to_string(r.remaining() - need) +
                " trailing bytes after the arrays the header declares");

  Strands strands;
  strands.offsets.reserve(S + 1);
  if (arrays & kSegmentsBit) {
    const std::size_t at = r.offset();
    std::uint64_t total = 0;
    for (std::uint64_t s = 0; s < S; ++s) {
      total += std::uint64_t(r.read<std::uint16_t>("segment count")) + 1;
      // total <= 65537 * 2^32 fits; offsets are 32-bit, so stop early.
      if (total > P)
        r.fail_at(at,
                "the segment counts add up to more than the " + std::to_string(P) +
                    " points of the header (exceeded at hair " + std::to_string(s) + ")");
      strands.offsets.push_back(static_cast<std::uint32_t>(total));
    }
    if (total != P)
      r.fail_at(at,
              "the segment counts add up to " + std::to_string(total) +
                  " points but the header says " + std::to_string(P));
  } else {
    const std::uint64_t per_hair = std::uint64_t(d_segments) + 1;
    if (per_hair * S != P)  // <= 2^64 - 2^32: no overflow
      r.fail_at(kSegmentsAt,
              "no segments array and " + std::to_string(S) + " hairs of " +
                  std::to_string(d_segments) + " default segments do not make " +
                  std::to_string(P) + " points");
    for (std::uint64_t s = 1; s <= S; ++s)
      strands.offsets.push_back(static_cast<std::uint32_t>(s * per_hair));
  }

  if (arrays & kPointsBit) {
    strands.points.reserve(P);
    for (std::uint64_t p = 0; p < P; ++p) {
      const std::size_t at = r.offset();
      float xyz[3];
      std::memcpy(xyz, r.read_bytes(sizeof xyz, "point").data(), sizeof xyz);
      if (!finite3(xyz)) r.fail_at(at, point_name(strands, p) + " is not finite");
      strands.points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  }

  auto read_scalars = [&](std::vector<float>& out, const char* what, bool non_negative) {
    const std::size_t at = r.offset();
    r.read_array(out, P, what);
    for (std::size_t p = 0; p < out.size(); ++p)
      if (!std::isfinite(out[p]) || (non_negative && out[p] < 0))
        r.fail_at(
            at + 4 * p,
            std::string(what) + " of " + point_name(strands, p) + " is " + std::to_string(out[p]));
  };
  if (arrays & kThicknessBit) {
    read_scalars(strands.thickness, "thickness", true);
  } else if (d_thickness != kLibThickness) {
    if (!std::isfinite(d_thickness) || d_thickness < 0)
      r.fail_at(kThicknessAt,
              "default thickness " + std::to_string(d_thickness) + " is negative or not finite");
    strands.thickness.assign(P, d_thickness);
  }
  if (arrays & kTransparencyBit) {
    read_scalars(strands.transparency, "transparency", false);
  } else if (d_transparency != kLibTransparency) {
    if (!std::isfinite(d_transparency))
      r.fail_at(kTransparencyAt, "default transparency is not finite");
    strands.transparency.assign(P, d_transparency);
  }
  if (arrays & kColorsBit) {
    strands.colors.reserve(P);
    for (std::uint64_t p = 0; p < P; ++p) {
      const std::size_t at = r.offset();
      float rgb[3];
      std::memcpy(rgb, r.read_bytes(sizeof rgb, "color").data(), sizeof rgb);
      if (!finite3(rgb)) r.fail_at(at, "color of " + point_name(strands, p) + " is not finite");
      strands.colors.emplace_back(rgb[0], rgb[1], rgb[2]);
    }
  } else if (d_color[0] != kLibColor || d_color[1] != kLibColor || d_color[2] != kLibColor) {
    if (!finite3(d_color)) r.fail_at(kColorAt, "default color is not finite");
    strands.colors.assign(P, Vec3f(d_color[0], d_color[1], d_color[2]));
  }
  HAIRFAB_DCHECK(r.at_end());
  return strands;
}

std::string serialize_cyhair(const Strands& strands) {
  strands.validate({.allow_empty_strands = true, .allow_single_point = true});
  const std::size_t S = strands.num_strands(), P = strands.num_points();
  for (std::size_t s = 0; s < S; ++s) {
    const std::size_t n = strands.strand_size(s);
    if (n == 0)
      throw InvalidData("cyHair: strand " + std::to_string(s) +
                        " has no points (the format stores points - 1 segments per hair)");
    if (n > 65536)
      throw InvalidData("cyHair: strand " + std::to_string(s) + " has " + std::to_string(n) +
                        " points, more than the 65536 a uint16 segment count allows");
  }
  if (S > UINT32_MAX) throw InvalidData("cyHair: too many strands for a uint32 count");

  std::uint32_t arrays = kSegmentsBit | kPointsBit;
  if (!strands.thickness.empty()) arrays |= kThicknessBit;
  if (!strands.transparency.empty()) arrays |= kTransparencyBit;
  if (!strands.colors.empty()) arrays |= kColorsBit;

  std::string out;
  out.reserve(kHeaderBytes + 2 * S + 32 * P);
  out.append("HAIR", 4);
  append_pod(out, static_cast<std::uint32_t>(S));
  append_pod(out, static_cast<std::uint32_t>(P));
  append_pod(out, arrays);
  append_pod(out, std::uint32_t{0});  // default segments: unused, every hair has its count
  append_pod(out, kLibThickness);
  append_pod(out, kLibTransparency);
  for (int c = 0; c < 3; ++c) append_pod(out, kLibColor);
  out.append(kInfoBytes, '\0');

  for (std::size_t s = 0; s < S; ++s)
    append_pod(out, static_cast<std::uint16_t>(strands.strand_size(s) - 1));
  for (const Vec3f& p : strands.points) {
    const float xyz[3] = {p.x(), p.y(), p.z()};
    append_pod_array(out, xyz, 3);
  }
  append_pod_array(out, strands.thickness.data(), strands.thickness.size());
  append_pod_array(out, strands.transparency.data(), strands.transparency.size());
  for (const Vec3f& c : strands.colors) {
    const float rgb[3] = {c.x(), c.y(), c.z()};
    append_pod_array(out, rgb, 3);
  }
  return out;
}

}  // namespace hairfab::io
