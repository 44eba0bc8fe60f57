#include "hairfab/io/ply_strands.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hairfab/io/ply.h"
#include "hairfab/io/point_list.h"

namespace hairfab::io {
namespace {

std::string row_name(const PlyElement& e, std::size_t row) {
  return "element '" + e.name + "' row " + std::to_string(row);
}

// An integer-typed scalar column as int64 (IoError for a float type).
std::vector<std::int64_t> integer_column(const PlyElement& e, const PlyProperty& p,
                                         const std::string& source) {
  if (!ply_type_is_integer(p.type))
    throw IoError(source, "property '" + p.name + "' of element '" + e.name + "' has type " +
                              std::string(ply_type_name(p.type)) + ", expected an integer type");
  return p.as<std::int64_t>();
}

// Strand sizes from the strand element's nsegs (points = nsegs + 1).
std::vector<std::uint32_t> offsets_from_nsegs(const PlyFile& ply, const PlyElement& strand,
                                              const PlyProperty& nsegs, std::size_t num_points,
                                              const std::string& source) {
  std::vector<std::int64_t> n = integer_column(strand, nsegs, source);
  std::vector<std::uint32_t> offsets;
  offsets.reserve(n.size() + 1);
  offsets.push_back(0);
  std::uint64_t total = 0;
  for (std::size_t s = 0; s < n.size(); ++s) {
    if (n[s] < 0)
      throw IoError(source, row_name(strand, s) + ": nsegs is " + std::to_string(n[s]) +
                                ", expected >= 0", ply.location(strand, s));
    total += static_cast<std::uint64_t>(n[s]) + 1;
    if (total > num_points)
      throw IoError(source,
                    row_name(strand, s) + ": the strands so far need " + std::to_string(total) +
                        " points but the vertex element has only " + std::to_string(num_points),
                    ply.location(strand, s));
    offsets.push_back(static_cast<std::uint32_t>(total));
  }
  if (total != num_points)
    throw IoError(source, "the nsegs of the " + std::to_string(n.size()) + " strands add up to " +
                              std::to_string(total) + " points, but the vertex element has " +
                              std::to_string(num_points),
                  ply.location(strand, n.size() ? n.size() - 1 : 0));
  return offsets;
}

// Without a strand element: strands are chains of edges vertex1 -> vertex2.
// Fills `order` (new point -> old vertex) and the offsets. Roots (vertices no
// edge points to) start strands in increasing vertex order, so files written
// strand after strand keep their point order.
void chains_from_edges(const PlyFile& ply, const PlyElement& edge, std::size_t num_points,
                       const std::string& source, std::vector<std::uint32_t>& order,
                       std::vector<std::uint32_t>& offsets) {
  const PlyProperty* p1 = find_ply_scalar(edge, "vertex1", source);
  const PlyProperty* p2 = find_ply_scalar(edge, "vertex2", source);
  if (!p1 || !p2)
    throw IoError(source, "element 'edge' lacks the properties 'vertex1' and 'vertex2'");
  std::vector<std::int64_t> a = integer_column(edge, *p1, source);
  std::vector<std::int64_t> b = integer_column(edge, *p2, source);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> next(num_points, kNone);
  std::vector<char> has_prev(num_points, 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto fail = [&](const std::string& why) {
      throw IoError(source, row_name(edge, i) + ": " + why, ply.location(edge, i));
    };
    if (a[i] < 0 || b[i] < 0 || static_cast<std::uint64_t>(a[i]) >= num_points ||
        static_cast<std::uint64_t>(b[i]) >= num_points)
      fail("edge (" + std::to_string(a[i]) + ", " + std::to_string(b[i]) +
           ") refers to a vertex outside [0, " + std::to_string(num_points) + ")");
    if (a[i] == b[i]) fail("edge from vertex " + std::to_string(a[i]) + " to itself");
    if (next[a[i]] != kNone)
      fail("vertex " + std::to_string(a[i]) + " starts two edges (branching strands are not supported)");
    if (has_prev[b[i]])
      fail("vertex " + std::to_string(b[i]) + " ends two edges (branching strands are not supported)");
    next[a[i]] = static_cast<std::uint32_t>(b[i]);
    has_prev[b[i]] = 1;
  }
  order.clear();
  order.reserve(num_points);
  offsets.assign(1, 0);
  for (std::size_t v = 0; v < num_points; ++v) {
    if (has_prev[v]) continue;
    for (std::uint32_t u = static_cast<std::uint32_t>(v); u != kNone; u = next[u])
      order.push_back(u);
    offsets.push_back(static_cast<std::uint32_t>(order.size()));
  }
  if (order.size() != num_points) {
    // Only cycles remain unvisited: every vertex on them has a predecessor.
    std::vector<char> seen(num_points, 0);
    for (std::uint32_t u : order) seen[u] = 1;
    std::size_t v = 0;
    while (seen[v]) ++v;
    throw IoError(source, "element 'edge': the edges through vertex " + std::to_string(v) +
                              " form a closed loop, expected open strands");
  }
}

template <typename T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  if (values.empty()) return;
  std::vector<T> out(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) out[i] = values[order[i]];
  values = std::move(out);
}

}  // namespace

Strands parse_ply_strands(std::span<const char> bytes, const std::string& source,
                          std::size_t points_per_strand) {
  const PlyFile ply = parse_ply(bytes, source);
  const PlyElement* vertex = ply.find("vertex");
  if (!vertex) throw IoError(source, "PLY strand file has no 'vertex' element");
  const PlyProperty* px = find_ply_scalar(*vertex, "x", source);
  const PlyProperty* py = find_ply_scalar(*vertex, "y", source);
  const PlyProperty* pz = find_ply_scalar(*vertex, "z", source);
  if (!px || !py || !pz) throw IoError(source, "element 'vertex' lacks one of the properties x, y, z");
  const std::size_t np = static_cast<std::size_t>(vertex->count);
  if (np > std::numeric_limits<std::uint32_t>::max())
    throw IoError(source, "element 'vertex' has " + std::to_string(np) + " points, more than 2^32 - 1");

  Strands s;
  s.unit = ply_unit(ply);
  s.points.resize(np);
  px->for_each<float>([&](std::size_t i, float v) { s.points[i].x() = v; });
  py->for_each<float>([&](std::size_t i, float v) { s.points[i].y() = v; });
  pz->for_each<float>([&](std::size_t i, float v) { s.points[i].z() = v; });
  for (std::size_t i = 0; i < np; ++i)
    if (!s.points[i].allFinite())
      throw IoError(source, row_name(*vertex, i) + ": point (" + std::to_string(s.points[i].x()) +
                                ", " + std::to_string(s.points[i].y()) + ", " +
                                std::to_string(s.points[i].z()) + ") is not finite",
                    ply.location(*vertex, i));
  const PlyProperty* red = find_ply_scalar(*vertex, "red", source);
  const PlyProperty* green = find_ply_scalar(*vertex, "green", source);
  const PlyProperty* blue = find_ply_scalar(*vertex, "blue", source);
  if (red && green && blue) {
    std::vector<float> r = ply_color_channel(ply, *vertex, *red, source);
    std::vector<float> g = ply_color_channel(ply, *vertex, *green, source);
    std::vector<float> b = ply_color_channel(ply, *vertex, *blue, source);
    s.colors.resize(np);
    for (std::size_t i = 0; i < np; ++i) s.colors[i] = Vec3f(r[i], g[i], b[i]);
  }
  float thickness_scale = 1.f;
  const PlyProperty* thick = find_ply_scalar(*vertex, "thickness", source);
  if (!thick) {
    thick = find_ply_scalar(*vertex, "radius", source);
    thickness_scale = 2.f;  // Strands::thickness is a diameter
  }
  if (thick) {
    s.thickness = thick->as<float>();
    for (std::size_t i = 0; i < np; ++i) {
      if (!(s.thickness[i] >= 0.f) || !std::isfinite(s.thickness[i]))
        throw IoError(source, row_name(*vertex, i) + ": " + thick->name + " " +
                                  std::to_string(s.thickness[i]) + " is negative or not finite",
                      ply.location(*vertex, i));
      s.thickness[i] *= thickness_scale;
    }
  }
  if (const PlyProperty* t = find_ply_scalar(*vertex, "transparency", source)) {
    s.transparency = t->as<float>();
  } else if (const PlyProperty* alpha = find_ply_scalar(*vertex, "alpha", source)) {
    // hairutil stores cyHair transparency as uchar alpha (transparency = alpha / 255).
    s.transparency = ply_color_channel(ply, *vertex, *alpha, source);
  }

  const PlyElement* strand = ply.find("strand");
  const PlyProperty* nsegs = strand ? find_ply_scalar(*strand, "nsegs", source) : nullptr;
  if (nsegs) {
    s.offsets = offsets_from_nsegs(ply, *strand, *nsegs, np, source);
    const PlyProperty* u = find_ply_scalar(*strand, "root_u", source);
    const PlyProperty* v = find_ply_scalar(*strand, "root_v", source);
    if (u && v) {
      std::vector<float> uu = u->as<float>(), vv = v->as<float>();
      s.root_uv.resize(uu.size());
      for (std::size_t i = 0; i < uu.size(); ++i) s.root_uv[i] = Vec2f(uu[i], vv[i]);
    }
  } else if (const PlyElement* edge = ply.find("edge")) {
    std::vector<std::uint32_t> order;
    chains_from_edges(ply, *edge, np, source, order, s.offsets);
    permute(s.points, order);
    permute(s.colors, order);
    permute(s.thickness, order);
    permute(s.transparency, order);
  } else if (np > 0) {
    const std::string why =
        "PLY file has vertices but neither a 'strand' element with 'nsegs' nor an "
        "'edge' element: cannot tell where strands begin";
    if (ply.find("face")) throw IoError(source, why + " (its 'face' element makes it a mesh)");
    if (points_per_strand == 0)
      throw IoError(source, why + "; a plain point list needs a points-per-strand count");
    // A point list: consecutive vertices form the strands.
    s.offsets = point_list_offsets(np, points_per_strand, source);
  }
  return s;
}

std::string serialize_ply_strands(const Strands& strands, bool ascii) {
  strands.validate({.allow_empty_strands = false, .allow_single_point = true});
  const std::size_t np = strands.num_points(), ns = strands.num_strands();

  PlyFile ply;
  ply.format = ascii ? PlyFormat::kAscii : PlyFormat::kBinaryLittleEndian;
  ply.comments.push_back("Written by hairfab (hairutil/hapPLY strand layout)");
  if (std::string c = ply_unit_comment(strands.unit); !c.empty()) ply.comments.push_back(c);

  PlyElement vertex;
  vertex.name = "vertex";
  vertex.count = np;
  for (int k = 0; k < 3; ++k)
    vertex.properties.push_back(PlyProperty::generate<float>(
        std::string(1, "xyz"[k]), np, [&](std::size_t i) { return strands.points[i][k]; }));
  if (!strands.colors.empty()) {
    static const char* kNames[3] = {"red", "green", "blue"};
    for (int k = 0; k < 3; ++k)
      vertex.properties.push_back(PlyProperty::generate<std::uint8_t>(kNames[k], np, [&](std::size_t i) {
        return static_cast<std::uint8_t>(std::lround(std::clamp(strands.colors[i][k], 0.f, 1.f) * 255.f));
      }));
  }
  if (!strands.thickness.empty())
    vertex.properties.push_back(PlyProperty::scalar<float>("thickness", strands.thickness));
  if (!strands.transparency.empty())
    vertex.properties.push_back(PlyProperty::scalar<float>("transparency", strands.transparency));
  ply.elements.push_back(std::move(vertex));

  PlyElement strand;
  strand.name = "strand";
  strand.count = ns;
  std::size_t longest = 0;
  for (std::size_t s = 0; s < ns; ++s) longest = std::max(longest, strands.strand_size(s));
  if (longest <= 65536) {
    std::vector<std::uint16_t> n(ns);
    for (std::size_t s = 0; s < ns; ++s) n[s] = static_cast<std::uint16_t>(strands.strand_size(s) - 1);
    strand.properties.push_back(PlyProperty::scalar<std::uint16_t>("nsegs", n));
  } else {
    std::vector<std::uint32_t> n(ns);
    for (std::size_t s = 0; s < ns; ++s) n[s] = static_cast<std::uint32_t>(strands.strand_size(s) - 1);
    strand.properties.push_back(PlyProperty::scalar<std::uint32_t>("nsegs", n));
  }
  if (!strands.root_uv.empty()) {
    std::vector<float> u(ns), v(ns);
    for (std::size_t s = 0; s < ns; ++s) u[s] = strands.root_uv[s].x(), v[s] = strands.root_uv[s].y();
    strand.properties.push_back(PlyProperty::scalar<float>("root_u", u));
    strand.properties.push_back(PlyProperty::scalar<float>("root_v", v));
  }
  ply.elements.push_back(std::move(strand));

  // The edge element lets MeshLab and hapPLY-based viewers draw the strands.
  PlyElement edge;
  edge.name = "edge";
  edge.count = np - ns;
  {
    std::vector<std::uint32_t> a, b;
    a.reserve(np - ns);
    b.reserve(np - ns);
    for (std::size_t s = 0; s < ns; ++s)
      for (std::uint32_t p = strands.begin(s); p + 1 < strands.end(s); ++p) a.push_back(p), b.push_back(p + 1);
    if (np <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
      std::vector<std::int32_t> ia(a.begin(), a.end()), ib(b.begin(), b.end());
      edge.properties.push_back(PlyProperty::scalar<std::int32_t>("vertex1", ia));
      edge.properties.push_back(PlyProperty::scalar<std::int32_t>("vertex2", ib));
    } else {
      edge.properties.push_back(PlyProperty::scalar<std::uint32_t>("vertex1", a));
      edge.properties.push_back(PlyProperty::scalar<std::uint32_t>("vertex2", b));
    }
  }
  ply.elements.push_back(std::move(edge));
  return serialize_ply(ply);
}

}  // namespace hairfab::io
