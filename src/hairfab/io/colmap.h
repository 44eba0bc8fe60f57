// COLMAP sparse model, text format (https://colmap.github.io/format.html):
// cameras.txt, images.txt, points3D.txt in one folder.
//
//   cameras.txt  CAMERA_ID MODEL WIDTH HEIGHT PARAMS...   (one line per camera)
//   images.txt   IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME
//                POINTS2D[] as (X Y POINT3D_ID) triples    (two lines per image)
//
// Lines starting with '#' and blank lines between records are skipped; the
// line right after an image line is always its POINTS2D line, even when it is
// empty (COLMAP reads it that way). (QW QX QY QZ) is the Hamilton quaternion,
// w first, of the world-to-camera rotation and T the world-to-camera
// translation: x_cam = R(q) x_world + T, exactly hairfab's Camera pose.
// Supported models are the three of core/camera.h: SIMPLE_PINHOLE (f cx cy),
// PINHOLE (fx fy cx cy), SIMPLE_RADIAL (f cx cy k). Others (RADIAL, OPENCV,
// ...) are rejected: undistort such captures first (colmap image_undistorter).
// points3D.txt is not read (hairfab has no use for the sparse points).
// Pixel conventions match: both put the centre of the top-left pixel at
// (0.5, 0.5).
//
// Not stored: View::mask_name (COLMAP has no mask field); it reads back empty.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "hairfab/core/camera.h"

namespace hairfab::io {

// Reads dir/cameras.txt and dir/images.txt into one View per image, in file
// order, each with its camera's intrinsics and the image's pose; image_name
// is NAME as written (relative to the capture's image folder).
// Throws IoError naming the file and line: missing file, bad number, wrong
// parameter count, unsupported camera model, unknown or duplicate ids, zero
// or non-finite quaternion, invalid intrinsics (non-positive size or focal).
Scene read_colmap_text(const std::filesystem::path& dir);

// The parser behind read_colmap_text, on bytes in memory; the source names
// appear in error messages.
Scene parse_colmap_text(std::span<const char> cameras_txt, std::span<const char> images_txt,
                        const std::string& cameras_source = "cameras.txt",
                        const std::string& images_source = "images.txt");

// Writes dir/cameras.txt (one camera per view, ids 1..N), dir/images.txt
// (image ids 1..N, empty POINTS2D lines) and an empty points3D.txt, creating
// dir. Numbers are written in shortest round-trip form, so a read gives back
// the same doubles (the rotation up to quaternion conversion, ~1e-16).
// Throws InvalidArgument for an invalid camera (Camera::validate), fx != fy
// on a SIMPLE_* model, or an image name that is empty or holds whitespace
// (COLMAP splits NAME at spaces); IoError when a file cannot be written.
void write_colmap_text(const Scene& scene, const std::filesystem::path& dir);

}  // namespace hairfab::io
