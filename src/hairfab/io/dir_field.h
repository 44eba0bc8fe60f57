// The `.dir` text format of Chen et al.'s printable hairstyle database: the
// per-vertex direction field of a mesh, in the mesh's vertex order.
//
//   1                  header line
//   0 <numVertices>    header line
//   x y z              one unit direction per vertex, numVertices lines
//
// Written with the shortest decimal that reads back to the same float, so
// round trips are exact. Reading checks the header, the count against the
// lines present (an absurd count fails before allocating), and that every
// line has three finite numbers.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab::io {

std::string serialize_direction_field(const std::vector<Vec3f>& directions);
// Throws IoError (path) when writing fails.
void write_direction_field(const std::vector<Vec3f>& directions, const std::filesystem::path& path);

// Throws IoError naming the source, the line and what was wrong.
std::vector<Vec3f> parse_direction_field(std::span<const char> bytes, const std::string& source);
std::vector<Vec3f> read_direction_field(const std::filesystem::path& path);

}  // namespace hairfab::io
