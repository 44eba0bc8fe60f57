// Reading and writing triangle meshes: PLY, OBJ, STL, 3MF. Format from the
// extension unless given.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab::io {

enum class MeshFormat { kPly, kObj, kStl, k3mf };

struct MeshWriteOptions {
  bool ascii = false;  // PLY/STL: ascii instead of binary

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("ascii", s.ascii, {.help = "PLY/STL: ascii instead of binary"});
  }
};

std::string_view mesh_format_name(MeshFormat format);  // ply, obj, stl, 3mf
std::optional<MeshFormat> parse_mesh_format(std::string_view name);
std::optional<MeshFormat> mesh_format_from_path(const std::filesystem::path& path);

TriMesh read_mesh(const std::filesystem::path& path, std::optional<MeshFormat> format = std::nullopt);
void write_mesh(const TriMesh& mesh, const std::filesystem::path& path,
                std::optional<MeshFormat> format = std::nullopt,
                const MeshWriteOptions& options = {});

// What a file holds, for `hairfab info` and `convert` on .ply/.obj, which
// may be either: PLY with a face element / OBJ with `f` records is a mesh.
enum class FileContent { kStrands, kMesh };
FileContent detect_content(const std::filesystem::path& path);

}  // namespace hairfab::io
