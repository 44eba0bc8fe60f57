#include "hairfab/io/ply_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "hairfab/io/ply.h"

namespace hairfab::io {
namespace {

// Vertex properties with a meaning of their own (never stored as scalars).
const std::set<std::string, std::less<>>& reserved_names() {
  static const std::set<std::string, std::less<>> kNames = {
      "x",  "y",  "z",  "nx",   "ny",    "nz",   "red", "green", "blue", "alpha",
      "dx", "dy", "dz", "tx",   "ty",    "tz",   "hair_mask"};
  return kNames;
}

// Three scalar properties, or nullopt when any is absent.
std::optional<std::array<const PlyProperty*, 3>> find_triple(const PlyElement& e, const char* a,
                                                             const char* b, const char* c,
                                                             const std::string& source) {
  const PlyProperty* pa = find_ply_scalar(e, a, source);
  const PlyProperty* pb = find_ply_scalar(e, b, source);
  const PlyProperty* pc = find_ply_scalar(e, c, source);
  if (!pa || !pb || !pc) return std::nullopt;
  return std::array<const PlyProperty*, 3>{pa, pb, pc};
}

std::vector<Vec3f> interleave(const std::array<const PlyProperty*, 3>& p) {
  std::vector<Vec3f> out(p[0]->num_values());
  for (int k = 0; k < 3; ++k) p[k]->for_each<float>([&](std::size_t i, float v) { out[i][k] = v; });
  return out;
}

// Fan-triangulates the face lists, checking every index against #V.
template <typename Index>
void triangulate(const PlyFile& ply, const PlyElement& face, const PlyProperty& list,
                 std::size_t num_vertices, const std::string& source, std::vector<Face>& out) {
  const std::size_t rows = static_cast<std::size_t>(face.count);
  const std::size_t items = list.num_values();
  // Every row with n >= 3 corners gives n - 2 triangles: at most items - 2 rows.
  out.reserve(items > 2 * rows ? items - 2 * rows : 0);
  const unsigned char* data = list.values.data();
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint64_t first = list.list_begin(r), n = list.list_size(r);
    auto fail = [&](const std::string& why) {
      throw IoError(source, "element '" + face.name + "' row " + std::to_string(r) + ": " + why,
                    ply.location(face, r));
    };
    if (n < 3) fail("a face needs at least 3 vertices, this one has " + std::to_string(n));
    std::uint32_t corner[2] = {0, 0};
    for (std::uint64_t k = 0; k < n; ++k) {
      Index v;
      std::memcpy(&v, data + (first + k) * sizeof(Index), sizeof(Index));
      if constexpr (std::is_signed_v<Index>)
        if (v < 0) fail("vertex index " + std::to_string(v) + " is negative");
      if (static_cast<std::uint64_t>(v) >= num_vertices)
        fail("vertex index " + std::to_string(v) + " is out of range (the mesh has " +
             std::to_string(num_vertices) + " vertices)");
      const auto idx = static_cast<std::uint32_t>(v);
      if (k == 0) corner[0] = idx;
      else if (k >= 2) out.push_back({corner[0], corner[1], idx});
      corner[1] = idx;
    }
  }
}

}  // namespace

TriMesh parse_ply_mesh(std::span<const char> bytes, const std::string& source) {
  const PlyFile ply = parse_ply(bytes, source);
  const PlyElement* vertex = ply.find("vertex");
  if (!vertex) throw IoError(source, "PLY mesh has no 'vertex' element");
  auto xyz = find_triple(*vertex, "x", "y", "z", source);
  if (!xyz) throw IoError(source, "element 'vertex' lacks one of the properties x, y, z");
  const std::size_t nv = static_cast<std::size_t>(vertex->count);
  if (nv > std::numeric_limits<std::uint32_t>::max())
    throw IoError(source, "element 'vertex' has " + std::to_string(nv) + " rows, more than 2^32 - 1");

  TriMesh m;
  m.unit = ply_unit(ply);
  m.positions = interleave(*xyz);
  for (std::size_t i = 0; i < nv; ++i)
    if (!m.positions[i].allFinite())
      throw IoError(source, "element 'vertex' row " + std::to_string(i) + ": position (" +
                                std::to_string(m.positions[i].x()) + ", " +
                                std::to_string(m.positions[i].y()) + ", " +
                                std::to_string(m.positions[i].z()) + ") is not finite",
                    ply.location(*vertex, i));
  if (auto n = find_triple(*vertex, "nx", "ny", "nz", source)) m.normals = interleave(*n);
  if (auto c = find_triple(*vertex, "red", "green", "blue", source)) {
    std::vector<float> r = ply_color_channel(ply, *vertex, *(*c)[0], source);
    std::vector<float> g = ply_color_channel(ply, *vertex, *(*c)[1], source);
    std::vector<float> b = ply_color_channel(ply, *vertex, *(*c)[2], source);
    m.colors.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) m.colors[i] = Vec3f(r[i], g[i], b[i]);
  }
  if (auto d = find_triple(*vertex, "dx", "dy", "dz", source)) m.directions = interleave(*d);
  else if (auto t = find_triple(*vertex, "tx", "ty", "tz", source)) m.directions = interleave(*t);
  if (const PlyProperty* h = find_ply_scalar(*vertex, "hair_mask", source)) m.hair_mask = h->as<float>();
  for (const PlyProperty& p : vertex->properties) {
    if (p.is_list || reserved_names().count(p.name)) continue;
    m.scalars.push_back({p.name, p.as<float>()});
  }

  const PlyElement* face = ply.find("face");
  if (face && face->count > 0) {
    const PlyProperty* list = face->find("vertex_indices");
    if (!list) list = face->find("vertex_index");
    if (!list || !list->is_list)
      throw IoError(source, "element 'face' has no list property 'vertex_indices' (or 'vertex_index')");
    if (!ply_type_is_integer(list->type))
      throw IoError(source, "face indices have type " + std::string(ply_type_name(list->type)) +
                                ", expected an integer type");
    visit_ply_type(list->type, [&](auto tag) {
      using T = decltype(tag);
      if constexpr (std::is_integral_v<T>) triangulate<T>(ply, *face, *list, nv, source, m.faces);
    });
  }
  return m;
}

std::string serialize_ply_mesh(const TriMesh& mesh, bool ascii) {
  mesh.validate();
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::set<std::string, std::less<>> names;
  for (const NamedScalars& s : mesh.scalars) {
    bool word = !s.name.empty() &&
                s.name.find_first_of(" \t\r\n") == std::string::npos && s.name.find('\0') == std::string::npos;
    if (!word) throw InvalidData("PLY: mesh property name '" + s.name + "' is not a single word");
    if (reserved_names().count(s.name))
      throw InvalidData("PLY: mesh property name '" + s.name + "' collides with a standard vertex property");
    if (!names.insert(s.name).second)
      throw InvalidData("PLY: mesh property name '" + s.name + "' appears twice");
  }

  PlyFile ply;
  ply.format = ascii ? PlyFormat::kAscii : PlyFormat::kBinaryLittleEndian;
  ply.comments.push_back("Written by hairfab");
  if (std::string c = ply_unit_comment(mesh.unit); !c.empty()) ply.comments.push_back(c);

  PlyElement vertex;
  vertex.name = "vertex";
  vertex.count = nv;
  auto add_vec3 = [&](const std::vector<Vec3f>& v, const char* a, const char* b, const char* c) {
    const char* names3[3] = {a, b, c};
    for (int k = 0; k < 3; ++k)
      vertex.properties.push_back(
          PlyProperty::generate<float>(names3[k], nv, [&](std::size_t i) { return v[i][k]; }));
  };
  add_vec3(mesh.positions, "x", "y", "z");
  if (!mesh.normals.empty()) add_vec3(mesh.normals, "nx", "ny", "nz");
  if (!mesh.colors.empty()) {
    const char* names3[3] = {"red", "green", "blue"};
    for (int k = 0; k < 3; ++k)
      vertex.properties.push_back(PlyProperty::generate<std::uint8_t>(names3[k], nv, [&](std::size_t i) {
        const float v = mesh.colors[i][k];
        return static_cast<std::uint8_t>(std::lround((v >= 0.f ? std::min(v, 1.f) : 0.f) * 255.f));
      }));
  }
  if (!mesh.directions.empty()) add_vec3(mesh.directions, "dx", "dy", "dz");
  if (!mesh.hair_mask.empty()) vertex.properties.push_back(PlyProperty::scalar<float>("hair_mask", mesh.hair_mask));
  for (const NamedScalars& s : mesh.scalars)
    vertex.properties.push_back(PlyProperty::scalar<float>(s.name, s.values));
  ply.elements.push_back(std::move(vertex));

  PlyElement face;
  face.name = "face";
  face.count = nf;
  auto corner = [&](std::size_t i) { return mesh.faces[i / 3][i % 3]; };
  PlyProperty list =
      nv <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())
          // int indices, as MeshLab, Blender and trimesh write them.
          ? PlyProperty::generate<std::int32_t>("vertex_indices", 3 * nf,
                                                [&](std::size_t i) { return static_cast<std::int32_t>(corner(i)); })
          : PlyProperty::generate<std::uint32_t>("vertex_indices", 3 * nf, corner);
  list.is_list = true;
  list.count_type = PlyType::kUint8;
  list.uniform_size = 3;
  face.properties.push_back(std::move(list));
  ply.elements.push_back(std::move(face));
  return serialize_ply(ply);
}

bool ply_has_faces(std::span<const char> bytes, const std::string& source) {
  const PlyFile header = parse_ply_header(bytes, source);
  const PlyElement* face = header.find("face");
  return face && face->count > 0;
}

}  // namespace hairfab::io
