#include "hairfab/io/obj.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/point_list.h"

namespace hairfab::io {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::string_view kUnitComment = "hairfab unit=";


// s in quotes, cut to 40 characters (built piecewise: GCC 12 warns
// spuriously (-Wrestrict) about chains of string operator+).
std::string show(std::string_view s) {
  std::string out = "'";
  out.append(s.substr(0, 40));
  out += s.size() > 40 ? "...'" : "'";
  return out;
}

// Everything a pass over the file collects; `mesh` selects f or l records.
struct ObjReader {
  LineReader lines;
  bool mesh;
  std::vector<Vec3f> v, colors, vn;
  std::size_t colored = 0, vt = 0;
  LengthUnit unit = LengthUnit::kUnknown;
  // Mesh: faces and, per vertex, the first normal a corner gave it.
  std::vector<Face> faces;
  std::vector<std::uint32_t> vertex_normal;
  bool every_corner_has_normal = true;
  // Strands: referenced vertex ids, strand after strand.
  std::vector<std::uint32_t> strand_vertices;
  std::vector<std::uint32_t> offsets{0};
  std::size_t l_records = 0;
  std::size_t f_records = 0;  // counted when reading strands, to refuse a mesh as a point list

  ObjReader(std::span<const char> bytes, const std::string& source, bool is_mesh)
      : lines(bytes, source), mesh(is_mesh) {}

  float number(std::string_view tok, const char* what) const {
    float x = 0;
    auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
    if (ec == std::errc::result_out_of_range && ptr == tok.data() + tok.size()) {
      double d = lines.parse_double(tok, what);  // beyond float range: inf or 0, as strtof
      constexpr double kMax = std::numeric_limits<float>::max();
      x = d > kMax ? INFINITY : d < -kMax ? -INFINITY : static_cast<float>(d);
    } else if (ec != std::errc() || ptr != tok.data() + tok.size()) {
      lines.fail(std::string("expected a number for ") + what + ", got " + show(tok));
    }
    return x;
  }

  // 1-based or negative OBJ index into `count` items defined so far -> 0-based.
  std::uint32_t index(std::string_view tok, std::size_t count, const char* what) const {
    long long i = 0;
    auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), i);
    if (ec != std::errc() || ptr != tok.data() + tok.size())
      lines.fail(std::string("expected a ") + what + " index, got " + show(tok));
    if (i == 0) lines.fail(std::string(what) + " index 0 (OBJ indices start at 1)");
    long long resolved = i > 0 ? i - 1 : static_cast<long long>(count) + i;
    if (resolved < 0 || resolved >= static_cast<long long>(count))
      lines.fail(std::string(what) + " index " + std::to_string(i) + " is out of range (" +
                 std::to_string(count) + " defined before this line)");
    return static_cast<std::uint32_t>(resolved);
  }

  // A corner "v", "v/vt", "v//vn" or "v/vt/vn": returns v, sets n (kNone if absent).
  std::uint32_t corner(std::string_view tok, std::uint32_t& n) const {
    std::size_t s1 = tok.find('/');
    n = kNone;
    std::uint32_t vi = index(tok.substr(0, s1), v.size(), "vertex");
    if (s1 == std::string_view::npos) return vi;
    std::string_view rest = tok.substr(s1 + 1);
    std::size_t s2 = rest.find('/');
    std::string_view t = rest.substr(0, s2);
    if (!t.empty()) index(t, vt, "texture coordinate");
    if (s2 != std::string_view::npos) {
      std::string_view nn = rest.substr(s2 + 1);
      if (nn.empty() || nn.find('/') != std::string_view::npos)
        lines.fail("malformed corner " + show(tok) + ", expected v, v/vt, v//vn or v/vt/vn");
      n = index(nn, vn.size(), "normal");
    } else if (t.empty()) {
      lines.fail("malformed corner " + show(tok) + ", expected v, v/vt, v//vn or v/vt/vn");
    }
    return vi;
  }

  void vertex(Tokens& t) {
    float c[7];
    int n = 0;
    std::string_view tok;
    while (t.next(tok)) {
      if (n == 7) lines.fail("a 'v' record has more than 7 numbers");
      c[n++] = number(tok, "a vertex coordinate");
    }
    if (n < 3) lines.fail("a 'v' record needs x y z, got " + std::to_string(n) + " numbers");
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
      lines.fail("vertex " + std::to_string(v.size() + 1) + " is not finite");
    v.emplace_back(c[0], c[1], c[2]);
    if (n >= 6) {
      colors.resize(v.size(), Vec3f::Zero());
      colors.back() = Vec3f(c[3], c[4], c[5]);
      ++colored;
    }
  }

  void face(Tokens& t) {
    std::string_view tok;
    std::uint32_t first = kNone, prev = kNone;
    int k = 0;
    while (t.next(tok)) {
      std::uint32_t n;
      std::uint32_t vi = corner(tok, n);
      if (n == kNone) every_corner_has_normal = false;
      else if (vertex_normal[vi] == kNone) vertex_normal[vi] = n;
      if (k == 0) first = vi;
      else if (k >= 2) faces.push_back({first, prev, vi});
      prev = vi;
      ++k;
    }
    if (k < 3) lines.fail("a face needs at least 3 vertices, this one has " + std::to_string(k));
  }

  void polyline(Tokens& t) {
    std::string_view tok;
    std::size_t start = strand_vertices.size();
    while (t.next(tok)) {
      std::uint32_t n;
      std::uint32_t vi = corner(tok, n);
      strand_vertices.push_back(vi);
    }
    const std::size_t count = strand_vertices.size() - start;
    if (count < 2) lines.fail("an 'l' record needs at least 2 vertices, this one has " + std::to_string(count));
    // A record continuing where the previous one ended extends that strand.
    if (l_records > 0 && strand_vertices[start - 1] == strand_vertices[start]) {
      strand_vertices.erase(strand_vertices.begin() + static_cast<std::ptrdiff_t>(start));
      offsets.back() = static_cast<std::uint32_t>(strand_vertices.size());
    } else {
      offsets.push_back(static_cast<std::uint32_t>(strand_vertices.size()));
    }
    if (strand_vertices.size() > std::numeric_limits<std::uint32_t>::max() / 2)
      lines.fail("too many strand points");
    ++l_records;
  }

  void run() {
    std::string_view line, kw;
    while (lines.next(line)) {
      Tokens t{line};
      if (!t.next(kw)) continue;
      if (kw[0] == '#') {
        std::size_t at = line.find(kUnitComment);
        if (at != std::string_view::npos)
          if (auto u = parse_unit(line.substr(at + kUnitComment.size()))) unit = *u;
        continue;
      }
      if (kw == "v") {
        vertex(t);
        if (mesh) vertex_normal.push_back(kNone);
        if (v.size() > std::numeric_limits<std::uint32_t>::max() - 1) lines.fail("too many vertices");
      } else if (kw == "vn") {
        std::string_view tok;
        float c[3];
        for (float& x : c) {
          if (!t.next(tok)) lines.fail("a 'vn' record needs 3 numbers");
          x = number(tok, "a normal coordinate");
        }
        vn.emplace_back(c[0], c[1], c[2]);
      } else if (kw == "vt") {
        ++vt;
      } else if (kw == "f") {
        if (mesh)
          face(t);
        else
          ++f_records;
      } else if (kw == "l" && !mesh) {
        polyline(t);
      }
      // o, g, s, usemtl, mtllib, p, curves...: no geometry we keep.
    }
    if (colored != v.size()) colors.clear();
  }
};

template <typename T>
void append_number(std::string& out, T v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_vec(std::string& out, const char* key, const Vec3f& a) {
  out += key;
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, a[k]);
  }
}

void append_vertices(std::string& out, const std::vector<Vec3f>& v, const std::vector<Vec3f>& colors) {
  out.reserve(out.size() + v.size() * 40);
  for (std::size_t i = 0; i < v.size(); ++i) {
    append_vec(out, "v", v[i]);
    if (!colors.empty())
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, colors[i][k]);
      }
    out += '\n';
  }
}

void append_unit(std::string& out, LengthUnit unit) {
  if (unit == LengthUnit::kUnknown) return;
  out += "# ";
  out += kUnitComment;
  out += unit_name(unit);
  out += '\n';
}

}  // namespace

Strands parse_obj_strands(std::span<const char> bytes, const std::string& source,
                          std::size_t points_per_strand) {
  ObjReader r(bytes, source, /*is_mesh=*/false);
  r.run();
  Strands s;
  s.unit = r.unit;
  if (r.l_records == 0 && !r.v.empty()) {
    const std::string why = "OBJ file has " + std::to_string(r.v.size()) +
                            " vertices but no 'l' (polyline) records: no strands to read";
    if (r.f_records > 0) throw IoError(source, why + " (its 'f' records make it a mesh)");
    if (points_per_strand == 0)
      throw IoError(source, why + "; a plain point list needs a points-per-strand count");
    // A point list: consecutive vertices form the strands.
    s.offsets = point_list_offsets(r.v.size(), points_per_strand, source);
    s.points = std::move(r.v);
    s.colors = std::move(r.colors);
    return s;
  }
  s.offsets = std::move(r.offsets);
  s.points.resize(r.strand_vertices.size());
  for (std::size_t i = 0; i < s.points.size(); ++i) s.points[i] = r.v[r.strand_vertices[i]];
  if (!r.colors.empty()) {
    s.colors.resize(s.points.size());
    for (std::size_t i = 0; i < s.points.size(); ++i) s.colors[i] = r.colors[r.strand_vertices[i]];
  }
  return s;
}

std::string serialize_obj_strands(const Strands& strands) {
  strands.validate();
  for (std::size_t s = 0; s < strands.num_strands(); ++s)
    if (strands.strand_size(s) < 2)
      throw InvalidData("OBJ: strand " + std::to_string(s) + " has " +
                        std::to_string(strands.strand_size(s)) +
                        " point(s); an 'l' polyline needs at least 2");
  std::string out = "# Written by hairfab: " + std::to_string(strands.num_strands()) + " strands, " +
                    std::to_string(strands.num_points()) + " points\n";
  append_unit(out, strands.unit);
  append_vertices(out, strands.points, strands.colors);
  for (std::size_t s = 0; s < strands.num_strands(); ++s) {
    out += 'l';
    for (std::uint32_t p = strands.begin(s); p < strands.end(s); ++p) {
      out += ' ';
      append_number(out, p + 1);
    }
    out += '\n';
  }
  return out;
}

TriMesh parse_obj_mesh(std::span<const char> bytes, const std::string& source) {
  ObjReader r(bytes, source, /*is_mesh=*/true);
  r.run();
  TriMesh m;
  m.unit = r.unit;
  m.positions = std::move(r.v);
  m.colors = std::move(r.colors);
  m.faces = std::move(r.faces);
  if (!m.faces.empty() && r.every_corner_has_normal) {
    m.normals.assign(m.positions.size(), Vec3f::Zero());
    for (std::size_t i = 0; i < m.positions.size(); ++i)
      if (r.vertex_normal[i] != kNone) m.normals[i] = r.vn[r.vertex_normal[i]];
  }
  return m;
}

std::string serialize_obj_mesh(const TriMesh& mesh) {
  mesh.validate();
  std::string out = "# Written by hairfab: " + std::to_string(mesh.num_vertices()) + " vertices, " +
                    std::to_string(mesh.num_faces()) + " triangles\n";
  append_unit(out, mesh.unit);
  append_vertices(out, mesh.positions, mesh.colors);
  for (const Vec3f& n : mesh.normals) {
    append_vec(out, "vn", n);
    out += '\n';
  }
  const bool normals = !mesh.normals.empty();
  for (const Face& f : mesh.faces) {
    out += 'f';
    for (std::uint32_t i : f) {
      out += ' ';
      append_number(out, i + 1);
      if (normals) {
        out += "//";
        append_number(out, i + 1);
      }
    }
    out += '\n';
  }
  return out;
}

bool obj_has_faces(std::span<const char> bytes) {
  std::string_view text(bytes.data(), bytes.size());
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
    if (pos + 1 < text.size() && text[pos] == 'f' && (text[pos + 1] == ' ' || text[pos + 1] == '\t'))
      return true;
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  return false;
}

}  // namespace hairfab::io
