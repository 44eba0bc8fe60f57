#include "hairfab/io/mesh_io.h"

#include <algorithm>
#include <cctype>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/obj.h"
#include "hairfab/io/ply.h"
#include "hairfab/io/ply_mesh.h"
#include "hairfab/io/ply_strands.h"
#include "hairfab/io/stl.h"
#include "hairfab/io/threemf.h"
#include "hairfab/util/atomic_file.h"

namespace hairfab::io {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

MeshFormat resolve_format(const std::filesystem::path& path, std::optional<MeshFormat> format) {
  if (format) return *format;
  if (auto f = mesh_format_from_path(path)) return *f;
  throw InvalidArgument(path.string(), "cannot tell the mesh format from the extension '" +
                                           path.extension().string() +
                                           "' (use --from/--to: ply, obj, stl, 3mf)");
}

}  // namespace

std::string_view mesh_format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::kPly: return "ply";
    case MeshFormat::kObj: return "obj";
    case MeshFormat::kStl: return "stl";
    case MeshFormat::k3mf: return "3mf";
  }
  return "?";
}

std::optional<MeshFormat> parse_mesh_format(std::string_view name) {
  std::string n = lower(std::string(name));
  if (!n.empty() && n[0] == '.') n.erase(0, 1);
  for (MeshFormat f : {MeshFormat::kPly, MeshFormat::kObj, MeshFormat::kStl, MeshFormat::k3mf})
    if (mesh_format_name(f) == n) return f;
  return std::nullopt;
}

std::optional<MeshFormat> mesh_format_from_path(const std::filesystem::path& path) {
  return parse_mesh_format(path.extension().string());
}

TriMesh read_mesh(const std::filesystem::path& path, std::optional<MeshFormat> format) {
  MeshFormat f = resolve_format(path, format);
  if (f == MeshFormat::k3mf) return read_3mf(path);
  MappedFile file(path);
  std::span<const char> bytes = file.bytes();
  switch (f) {
    case MeshFormat::kPly: return parse_ply_mesh(bytes, path.string());
    case MeshFormat::kObj: return parse_obj_mesh(bytes, path.string());
    case MeshFormat::kStl: return parse_stl(bytes, path.string());
    case MeshFormat::k3mf: break;
  }
  throw InternalError("unhandled mesh format");
}

void write_mesh(const TriMesh& mesh, const std::filesystem::path& path,
                std::optional<MeshFormat> format, const MeshWriteOptions& options) {
  MeshFormat f = resolve_format(path, format);
  // Each writer validates the mesh itself.
  switch (f) {
    case MeshFormat::kPly: return write_bytes_atomically(path, serialize_ply_mesh(mesh, options.ascii));
    case MeshFormat::kObj: return write_bytes_atomically(path, serialize_obj_mesh(mesh));
    case MeshFormat::kStl: return write_bytes_atomically(path, serialize_stl(mesh, options.ascii));
    case MeshFormat::k3mf: return write_3mf(mesh, path);
  }
}

FileContent detect_content(const std::filesystem::path& path) {
  std::string ext = lower(path.extension().string());
  if (ext == ".stl" || ext == ".3mf") return FileContent::kMesh;
  if (ext == ".ply" || ext == ".obj") {
    MappedFile file(path);
    bool faces = ext == ".ply" ? ply_has_faces(file.bytes(), path.string())
                               : obj_has_faces(file.bytes());
    return faces ? FileContent::kMesh : FileContent::kStrands;
  }
  return FileContent::kStrands;
}

}  // namespace hairfab::io
