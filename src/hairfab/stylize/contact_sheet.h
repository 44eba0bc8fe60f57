// The preview of `hairfab stylize --preview`: a contact sheet with, per row,
// one input photo beside the stylized mesh rendered from the same camera
// (render/mesh_renderer.h), so the colors and the flow can be compared view
// by view.
#pragma once

#include <span>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"

namespace hairfab {

struct ContactSheetOptions {
  int max_views = 8;         // views shown, evenly spaced through the list
  int tile_height = 240;     // pixels per tile; photos are resampled to it
};

// Linear RGB image of (photo | mesh render) pairs, one pair per row, two
// beyond four views. photos: as stored
// (sRGB-encoded values, decoded here), one per camera. Throws
// InvalidArgument when the counts differ or there are no views.
Image stylize_contact_sheet(const TriMesh& mesh, std::span<const Camera> cameras, std::span<const Image> photos,
                            const ContactSheetOptions& options = {});

}  // namespace hairfab
