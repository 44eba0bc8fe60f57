#include "hairfab/io/stl.h"

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "hairfab/io/byte_reader.h"

namespace hairfab::io {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kHeader = 84, kRecord = 50;

// Merges corners with identical coordinates (open addressing on the float
// bits; -0 and +0 hash alike because the key is taken after adding +0).
class VertexWelder {
 public:
  explicit VertexWelder(std::size_t expected) { rehash(std::bit_ceil(std::max<std::size_t>(64, 2 * expected))); }

  std::uint32_t add(const Vec3f& p) {
    const Key k = key(p);
    std::size_t h = hash(k) & mask_;
    while (table_[h] != kNone) {
      if (keys_[table_[h]] == k) return table_[h];
      h = (h + 1) & mask_;
    }
    const auto id = static_cast<std::uint32_t>(positions.size());
    table_[h] = id;
    keys_.push_back(k);
    positions.push_back(p);
    if (2 * positions.size() > table_.size()) rehash(2 * table_.size());
    return id;
  }

  std::vector<Vec3f> positions;

 private:
  using Key = std::array<std::uint32_t, 3>;
  static Key key(const Vec3f& p) {
    return {std::bit_cast<std::uint32_t>(p.x() + 0.f), std::bit_cast<std::uint32_t>(p.y() + 0.f),
            std::bit_cast<std::uint32_t>(p.z() + 0.f)};
  }
  static std::size_t hash(const Key& k) {
    std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
    h ^= (k[1] + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= (k[2] + 0x165667B19E3779F9ull) * 0x85EBCA77C2B2AE63ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  void rehash(std::size_t size) {
    table_.assign(size, kNone);
    mask_ = size - 1;
    for (std::uint32_t id = 0; id < keys_.size(); ++id) {
      std::size_t h = hash(keys_[id]) & mask_;
      while (table_[h] != kNone) h = (h + 1) & mask_;
      table_[h] = id;
    }
  }
  std::vector<std::uint32_t> table_;
  std::vector<Key> keys_;
  std::size_t mask_ = 0;
};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// First word is "solid" (case-insensitive, after leading whitespace).
bool starts_with_solid(std::span<const char> bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  if (bytes.size() - i < 5) return false;
  if (!iequals(std::string_view(bytes.data() + i, 5), "solid")) return false;
  return bytes.size() - i == 5 || std::isspace(static_cast<unsigned char>(bytes[i + 5]));
}

// No control bytes other than whitespace in the first kilobyte.
bool looks_like_text(std::span<const char> bytes) {
  for (std::size_t i = 0; i < std::min<std::size_t>(bytes.size(), 1024); ++i) {
    unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c < 32 && c != '\n' && c != '\r' && c != '\t') return false;
  }
  return true;
}

TriMesh parse_binary(std::span<const char> bytes, const std::string& source) {
  ByteReader in(bytes, source);
  in.skip(80, "the STL header");
  const std::uint32_t n = in.read<std::uint32_t>("the triangle count");
  in.require_elements(n, kRecord, "triangles");
  TriMesh m;
  m.faces.resize(n);
  VertexWelder weld(static_cast<std::size_t>(n) / 2 + 1);  // closed meshes: #V ~ #F / 2
  for (std::uint32_t f = 0; f < n; ++f) {
    const std::size_t at = in.offset();
    float c[12];
    std::memcpy(c, in.read_bytes(kRecord, "a triangle").data(), sizeof c);
    for (int k = 0; k < 3; ++k) {
      Vec3f p(c[3 + 3 * k], c[4 + 3 * k], c[5 + 3 * k]);
      if (!p.allFinite())
        throw IoError(source, "triangle " + std::to_string(f) + " corner " + std::to_string(k) +
                                  " is not finite",
                      {.byte_offset = at, .line = std::nullopt});
      m.faces[f][k] = weld.add(p);
    }
  }
  m.positions = std::move(weld.positions);
  return m;
}


TriMesh parse_ascii(std::span<const char> bytes, const std::string& source) {
  LineReader lines(bytes, source);
  enum class State { kOutside, kSolid, kFacet, kLoop, kLoopDone };
  State state = State::kOutside;
  bool any_solid = false;
  TriMesh m;
  VertexWelder weld(bytes.size() / 200 + 1);  // ~7 lines of ~30 bytes per facet
  std::vector<std::uint32_t> loop;
  std::string_view line, kw, tok;
  auto expect = [&](bool ok, const char* what) {
    if (ok) return;
    std::string msg = "expected ";
    msg += what;
    msg += ", got ";
    if (kw.empty()) {
      msg += "end of file";
    } else {
      msg += '\'';
      msg.append(kw.substr(0, 40));
      msg += '\'';
    }
    lines.fail(msg);
  };
  while (lines.next(line)) {
    Tokens t{line};
    if (!t.next(kw)) continue;
    if (iequals(kw, "solid")) {
      expect(state == State::kOutside, "'endsolid' before a new 'solid'");
      state = State::kSolid;
      any_solid = true;
    } else if (iequals(kw, "endsolid")) {
      expect(state == State::kSolid, "'endfacet' before 'endsolid'");
      state = State::kOutside;
    } else if (iequals(kw, "facet")) {
      expect(state == State::kSolid, "'facet' only inside a solid");
      state = State::kFacet;
      loop.clear();
    } else if (iequals(kw, "outer")) {
      expect(state == State::kFacet && t.next(tok) && iequals(tok, "loop"), "'outer loop' inside a facet");
      state = State::kLoop;
    } else if (iequals(kw, "vertex")) {
      expect(state == State::kLoop, "'vertex' only inside 'outer loop'");
      float c[3];
      for (float& x : c) {
        if (!t.next(tok)) lines.fail("a 'vertex' record needs 3 numbers");
        auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
        if (ec == std::errc::result_out_of_range && ptr == tok.data() + tok.size()) {
          double d = lines.parse_double(tok, "a vertex coordinate");
          x = std::abs(d) > std::numeric_limits<float>::max() ? INFINITY : static_cast<float>(d);
        } else if (ec != std::errc() || ptr != tok.data() + tok.size()) {
          lines.fail("expected a number for a vertex coordinate, got '" + std::string(tok.substr(0, 40)) + "'");
        }
      }
      Vec3f p(c[0], c[1], c[2]);
      if (!p.allFinite()) lines.fail("vertex is not finite");
      if (loop.size() > 1000) lines.fail("a facet with more than 1000 vertices");
      loop.push_back(weld.add(p));
    } else if (iequals(kw, "endloop")) {
      expect(state == State::kLoop, "'endloop' after 'outer loop'");
      if (loop.size() < 3) lines.fail("a facet needs at least 3 vertices, this one has " + std::to_string(loop.size()));
      for (std::size_t k = 2; k < loop.size(); ++k) m.faces.push_back({loop[0], loop[k - 1], loop[k]});
      state = State::kLoopDone;
    } else if (iequals(kw, "endfacet")) {
      expect(state == State::kLoopDone, "'endfacet' after 'endloop'");
      state = State::kSolid;
    } else {
      expect(false, "an STL keyword (solid, facet, outer loop, vertex, endloop, endfacet, endsolid)");
    }
  }
  kw = {};
  if (!any_solid) lines.fail("no 'solid' record");
  expect(state == State::kOutside, "'endsolid'");
  m.positions = std::move(weld.positions);
  return m;
}

template <typename T>
void append_number(std::string& out, T v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

Vec3f unit_normal(const TriMesh& m, std::size_t f) {
  Vec3f n = m.face_normal(f);
  const float len = n.norm();
  return len > 0 && std::isfinite(len) ? Vec3f(n / len) : Vec3f::Zero();
}

}  // namespace

TriMesh parse_stl(std::span<const char> bytes, const std::string& source) {
  if (bytes.size() >= kHeader) {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == kHeader + kRecord * static_cast<std::uint64_t>(n)) return parse_binary(bytes, source);
  }
  if (starts_with_solid(bytes) && looks_like_text(bytes)) return parse_ascii(bytes, source);
  if (bytes.size() < kHeader)
    throw IoError(source, "not an STL file: " + std::to_string(bytes.size()) +
                              " bytes, shorter than a binary header (84), and no ascii 'solid'",
                  {.byte_offset = 0, .line = std::nullopt});
  std::uint32_t n;
  std::memcpy(&n, bytes.data() + 80, 4);
  throw IoError(source,
                "binary STL: the header promises " + std::to_string(n) + " triangles (" +
                    std::to_string(kHeader + kRecord * static_cast<std::uint64_t>(n)) +
                    " bytes) but the file has " + std::to_string(bytes.size()) + " bytes",
                {.byte_offset = 80, .line = std::nullopt});
}

std::string serialize_stl(const TriMesh& mesh, bool ascii) {
  mesh.validate();
  const std::size_t nf = mesh.num_faces();
  std::string out;
  if (ascii) {
    out = "solid hairfab\n";
    for (std::size_t f = 0; f < nf; ++f) {
      Vec3f n = unit_normal(mesh, f);
      out += "facet normal";
      for (int k = 0; k < 3; ++k) (out += ' '), append_number(out, n[k]);
      out += "\n  outer loop\n";
      for (std::uint32_t i : mesh.faces[f]) {
        out += "    vertex";
        for (int k = 0; k < 3; ++k) (out += ' '), append_number(out, mesh.positions[i][k]);
        out += '\n';
      }
      out += "  endloop\nendfacet\n";
    }
    out += "endsolid hairfab\n";
    return out;
  }
  if (nf > std::numeric_limits<std::uint32_t>::max())
    throw InvalidData("STL: " + std::to_string(nf) + " faces do not fit a binary STL (at most 2^32 - 1)");
  // The header must not begin with "solid", or naive readers take it for ascii.
  std::string header = "binary STL written by hairfab";
  header.resize(80, ' ');
  out.reserve(kHeader + kRecord * nf);
  out += header;
  append_pod(out, static_cast<std::uint32_t>(nf));
  for (std::size_t f = 0; f < nf; ++f) {
    float rec[12];
    Vec3f n = unit_normal(mesh, f);
    for (int k = 0; k < 3; ++k) rec[k] = n[k];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = mesh.positions[mesh.faces[f][c]][k];
    append_pod_array(out, rec, 12);
    append_pod(out, std::uint16_t{0});
  }
  return out;
}

}  // namespace hairfab::io
