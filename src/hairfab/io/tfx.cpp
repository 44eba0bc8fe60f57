#include "hairfab/io/tfx.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "hairfab/io/byte_reader.h"
#include "hairfab/util/options.h"

namespace hairfab::io {
namespace {

constexpr std::size_t kV4HeaderBytes = 160;
constexpr std::size_t kV3HeaderBytes = 296;


// One array of the file: where its offset field sits in the header, where it
// starts, how many elements of what size.
struct ArraySpec {
  const char* name;
  std::size_t field_at;
  std::uint32_t offset;  // 0 = absent
  std::uint64_t count;
  std::size_t elem_bytes;
  bool present() const { return offset != 0; }
};

std::uint32_t u32_at(std::span<const char> bytes, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

// Checks that every present array lies after the header and inside the file,
// and that nothing follows the last one. Nothing is allocated before this.
void check_arrays(const ByteReader& r, std::size_t header_bytes,
                  const std::vector<ArraySpec>& arrays) {
  std::uint64_t end = header_bytes;
  for (const ArraySpec& a : arrays) {
    if (!a.present()) continue;
    if (a.offset < header_bytes)
      r.fail_at(a.field_at,
              std::string(a.name) + " offset " + std::to_string(a.offset) + " lies inside the " +
                  std::to_string(header_bytes) + "-byte header");
    if (a.offset > r.size() || a.count > (r.size() - a.offset) / a.elem_bytes)
      r.fail_at(a.field_at,
              "truncated: " + std::string(a.name) + " at offset " + std::to_string(a.offset) +
                  " needs " + std::to_string(a.count) + " x " + std::to_string(a.elem_bytes) +
                  " bytes but the file has " + std::to_string(r.size()) + " bytes");
    end = std::max<std::uint64_t>(end, a.offset + a.count * a.elem_bytes);
  }
  if (end != r.size())
    r.fail_at(end, std::to_string(r.size() - end) + " trailing bytes after the last array");
}

std::string strand_point(std::uint64_t s, std::uint64_t k) {
  return "strand " + std::to_string(s) + " point " + std::to_string(k);
}

}  // namespace

void TfxWriteOptions::validate() const { validate_fields(*this, "tfx"); }

Strands parse_tfx(std::span<const char> bytes, const std::string& source, TfxFileInfo* info) {
  ByteReader r(bytes, source);
  if (bytes.empty()) r.fail_at(0, "empty file (expected a TressFX header)");
  const float version = r.read<float>("TressFX version");
  const int layout = std::floor(version) == 4.0f ? 4 : std::floor(version) == 3.0f ? 3 : 0;
  if (layout == 0)
    r.fail_at(0,
            "unsupported TressFX version " + std::to_string(version) +
                " (expected 3.x, TressFXFileObject, or 4.x, TressFXTFXFileHeader)");
  const std::size_t header_bytes = layout == 4 ? kV4HeaderBytes : kV3HeaderBytes;
  r.seek(0, "header");
  r.require(header_bytes, layout == 4 ? "TressFX 4 header" : "TressFX 3 header");

  const std::uint64_t S = u32_at(bytes, 4), V = u32_at(bytes, 8);
  const std::uint64_t SV = S * V;  // < 2^64
  std::vector<ArraySpec> arrays;
  bool both_ends_immovable = false;
  if (layout == 4) {
    arrays = {{"vertex positions", 12, u32_at(bytes, 12), SV, 16},
              {"strand UVs", 16, u32_at(bytes, 16), S, 8},
              {"vertex UVs", 20, u32_at(bytes, 20), SV, 8},
              {"strand thickness", 24, u32_at(bytes, 24), S, 4},
              {"vertex colors", 28, u32_at(bytes, 28), SV, 16}};
  } else {
    both_ends_immovable = bytes[16] != 0;
    arrays = {{"vertex positions", 144, u32_at(bytes, 144), SV, 12},
              {"strand thickness", 148, u32_at(bytes, 148), S, 4},
              {"strand UVs", 152, u32_at(bytes, 152), S, 8},
              {"vertex colors", 156, u32_at(bytes, 156), SV, 16},
              {"guide strand indices", 160, u32_at(bytes, 160), S, 4},
              {"vertex UVs", 164, u32_at(bytes, 164), SV, 8}};
  }
  auto find = [&](const char* name) -> const ArraySpec& {
    for (const ArraySpec& a : arrays)
      if (std::strcmp(a.name, name) == 0) return a;
    throw InternalError("tfx: no array " + std::string(name));
  };
  if (S > 0 && V == 0) r.fail_at(8, std::to_string(S) + " strands with 0 vertices per strand");
  if (SV > std::numeric_limits<std::uint32_t>::max())
    r.fail_at(
        4,
        std::to_string(S) + " strands x " + std::to_string(V) + " vertices exceed 2^32-1 points");
  const ArraySpec& positions = find("vertex positions");
  if (!positions.present() && SV > 0)
    r.fail_at(positions.field_at, "no vertex positions (offset 0)");
  check_arrays(r, header_bytes, arrays);

  Strands strands;
  strands.reserve(S, SV);
  int immovable = -2;  // -2: not seen yet
  if (positions.present()) {
    r.seek(positions.offset, "vertex positions");
    for (std::uint64_t s = 0; s < S; ++s) {
      int pinned = 0;
      bool prefix = true;
      for (std::uint64_t k = 0; k < V; ++k) {
        const std::size_t at = r.offset();
        float v[4] = {0, 0, 0, 1};
        std::memcpy(v, r.read_bytes(positions.elem_bytes, "vertex").data(), positions.elem_bytes);
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
          r.fail_at(at, strand_point(s, k) + " is not finite");
        strands.points.emplace_back(v[0], v[1], v[2]);
        if (v[3] == 0.0f) {
          if (pinned == static_cast<int>(k))
            ++pinned;
          else
            prefix = false;
        }
      }
      strands.offsets.push_back(static_cast<std::uint32_t>(strands.points.size()));
      if (!prefix || (immovable != -2 && immovable != pinned))
        immovable = -1;
      else if (immovable == -2)
        immovable = pinned;
    }
  }

  if (const ArraySpec& uv = find("strand UVs"); uv.present()) {
    r.seek(uv.offset, "strand UVs");
    strands.root_uv.reserve(S);
    for (std::uint64_t s = 0; s < S; ++s) {
      const std::size_t at = r.offset();
      const float u = r.read<float>("strand UV"), v = r.read<float>("strand UV");
      if (!std::isfinite(u) || !std::isfinite(v))
        r.fail_at(at, "UV of strand " + std::to_string(s) + " is not finite");
      strands.root_uv.emplace_back(u, v);
    }
  }
  if (const ArraySpec& th = find("strand thickness"); th.present()) {
    r.seek(th.offset, "strand thickness");
    strands.thickness.reserve(SV);
    for (std::uint64_t s = 0; s < S; ++s) {
      const std::size_t at = r.offset();
      const float t = r.read<float>("strand thickness");
      if (!std::isfinite(t) || t < 0)
        r.fail_at(at, "thickness of strand " + std::to_string(s) + " is " + std::to_string(t));
      strands.thickness.insert(strands.thickness.end(), V, t);
    }
  }
  if (const ArraySpec& col = find("vertex colors"); col.present()) {
    r.seek(col.offset, "vertex colors");
    strands.colors.reserve(SV);
    for (std::uint64_t s = 0; s < S; ++s)
      for (std::uint64_t k = 0; k < V; ++k) {
        const std::size_t at = r.offset();
        float c[4];
        std::memcpy(c, r.read_bytes(sizeof c, "vertex color").data(), sizeof c);
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
          r.fail_at(at, "color of " + strand_point(s, k) + " is not finite");
        strands.colors.emplace_back(c[0], c[1], c[2]);
      }
  }

  if (info) {
    info->layout = layout;
    info->version = version;
    info->has_vertex_uv = find("vertex UVs").present();
    // TressFX's v3 loader pins the first two vertices (and the tip when
    // bothEndsImmovable); v3 files store no w.
    info->immovable_vertices =
        layout == 3 ? (both_ends_immovable ? -1 : static_cast<int>(std::min<std::uint64_t>(V, 2)))
                    : (immovable < 0 ? -1 : immovable);
  }
  return strands;
}

std::string serialize_tfx(const Strands& strands, const TfxWriteOptions& options) {
  options.validate();
  strands.validate({.allow_empty_strands = true, .allow_single_point = true});
  const std::size_t S = strands.num_strands();
  const std::size_t V = S ? strands.strand_size(0) : 0;
  for (std::size_t s = 1; s < S; ++s)
    if (strands.strand_size(s) != V)
      throw InvalidData("TressFX needs the same point count in every strand: strand " +
                        std::to_string(s) + " has " + std::to_string(strands.strand_size(s)) +
                        " points, strand 0 has " + std::to_string(V));
  if (S > 0 && V == 0) throw InvalidData("TressFX: the strands have no points");

  const std::uint64_t pos_bytes = std::uint64_t(S) * V * 16;
  const std::uint64_t uv_bytes = strands.root_uv.empty() ? 0 : std::uint64_t(S) * 8;
  const std::uint64_t col_bytes = strands.colors.empty() ? 0 : std::uint64_t(S) * V * 16;
  const std::uint64_t th_bytes = strands.thickness.empty() ? 0 : std::uint64_t(S) * 4;
  const std::uint64_t total = kV4HeaderBytes + pos_bytes + uv_bytes + col_bytes + th_bytes;
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw InvalidData("TressFX: " + std::to_string(total) +
                      " bytes do not fit the format's 32-bit offsets");
  // Arrays in this order keep every offset 8-byte aligned (the spec asks for it).
  const auto off_pos = static_cast<std::uint32_t>(kV4HeaderBytes);
  const auto off_uv = static_cast<std::uint32_t>(uv_bytes ? off_pos + pos_bytes : 0);
  const auto off_col = static_cast<std::uint32_t>(col_bytes ? off_pos + pos_bytes + uv_bytes : 0);
  const auto off_th =
      static_cast<std::uint32_t>(th_bytes ? off_pos + pos_bytes + uv_bytes + col_bytes : 0);

  std::string out;
  out.reserve(total);
  append_pod(out, 4.0f);
  append_pod(out, static_cast<std::uint32_t>(S));
  append_pod(out, static_cast<std::uint32_t>(V));
  append_pod(out, off_pos);
  append_pod(out, off_uv);
  append_pod(out, std::uint32_t{0});  // vertex UVs: Strands has none
  append_pod(out, off_th);
  append_pod(out, off_col);
  out.append(32 * sizeof(std::uint32_t), '\0');

  for (std::size_t s = 0; s < S; ++s)
    for (std::size_t k = 0; k < V; ++k) {
      const Vec3f& p = strands.points[strands.offsets[s] + k];
      const float w = static_cast<int>(k) < options.immovable_vertices ? 0.0f : 1.0f;
      const float v[4] = {p.x(), p.y(), p.z(), w};
      append_pod_array(out, v, 4);
    }
  for (const Vec2f& uv : strands.root_uv) {
    const float v[2] = {uv.x(), uv.y()};
    append_pod_array(out, v, 2);
  }
  for (const Vec3f& c : strands.colors) {
    const float v[4] = {c.x(), c.y(), c.z(), 1.0f};
    append_pod_array(out, v, 4);
  }
  if (th_bytes)
    for (std::size_t s = 0; s < S; ++s) {
      const float* t = strands.thickness.data() + strands.offsets[s];
      bool uniform = true;
      double sum = 0;
      for (std::size_t k = 0; k < V; ++k) {
        uniform = uniform && t[k] == t[0];
        sum += t[k];
      }
      append_pod(out, uniform ? t[0] : static_cast<float>(sum / double(V)));
    }
  return out;
}

}  // namespace hairfab::io
