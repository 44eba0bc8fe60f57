// OUT/points.ply of `hairfab mvs`: the fused oriented hair points as a
// binary PLY vertex element with x y z, nx ny nz (surface normal), dx dy dz
// (unit 3D strand direction, sign arbitrary), confidence (of the direction)
// and view (the reference image's index) — what MeshLab, CloudCompare and
// Open3D read as a point cloud with normals.
#pragma once

#include <filesystem>
#include <vector>

#include "hairfab/core/units.h"
#include "hairfab/mvs/depth_fusion.h"

namespace hairfab {

void write_hair_points(const std::vector<HairPoint>& points, LengthUnit unit, const std::filesystem::path& path);
// Reads what write_hair_points writes (tests, Python). Throws IoError.
std::vector<HairPoint> read_hair_points(const std::filesystem::path& path);

}  // namespace hairfab
