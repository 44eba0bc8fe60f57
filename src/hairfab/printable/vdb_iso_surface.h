// Internal (include only from .cpp files: OpenVDB headers are heavy): the
// iso-surface of an OpenVDB float grid as a TriMesh, shared by the voxel and
// SDF baselines.
#pragma once

#include <openvdb/openvdb.h>

#include "hairfab/core/trimesh.h"

namespace hairfab::detail {

// openvdb::initialize() (registers grid types: needed for I/O only, but
// cheap), once per process; both baselines call it before making grids.
void init_openvdb();

// openvdb::tools::volumeToMesh at `iso` with adaptivity 0 (uniform,
// watertight), converted by vdb_polygons_to_mesh (voxel_baseline.h).
TriMesh vdb_iso_surface(const openvdb::FloatGrid& grid, double iso, LengthUnit unit,
                        const char* what);

}  // namespace hairfab::detail
