// COLMAP sparse model, text format (https://colmap.github.io/format.html):
// cameras.txt, images.txt, points3D.txt in one folder. The binary format is
// io/colmap_binary.h; read_colmap_model below reads either.
//
//   cameras.txt   CAMERA_ID MODEL WIDTH HEIGHT PARAMS...   (one line per camera)
//   images.txt    IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME
//                 POINTS2D[] as (X Y POINT3D_ID) triples    (two lines per image)
//   points3D.txt  POINT3D_ID X Y Z R G B ERROR TRACK[] as (IMAGE_ID POINT2D_IDX)
//
// Lines starting with '#' and blank lines between records are skipped; the
// line right after an image line is always its POINTS2D line, even when it is
// empty (COLMAP reads it that way). (QW QX QY QZ) is the Hamilton quaternion,
// w first, of the world-to-camera rotation and T the world-to-camera
// translation: x_cam = R(q) x_world + T, exactly hairfab's Camera pose.
// Supported models are the five of core/camera.h: SIMPLE_PINHOLE (f cx cy),
// PINHOLE (fx fy cx cy), SIMPLE_RADIAL (f cx cy k), RADIAL (f cx cy k1 k2),
// OPENCV (fx fy cx cy k1 k2 p1 p2). Others (FULL_OPENCV, OPENCV_FISHEYE, ...)
// are rejected: undistort such captures first (colmap image_undistorter).
// Views come in IMAGE_ID order and points in POINT3D_ID order, not file
// order: COLMAP 3.8 writes its hash map's order, so only the ids carry
// meaning (see io/colmap_model.h). A point's track becomes (view index,
// pixel) pairs, the pixel being the POINTS2D entry POINT2D_IDX names; 2D
// points no track names are checked and dropped (core/camera.h, ScenePoint).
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

// Reads dir/cameras.txt, dir/images.txt and, when it is there,
// dir/points3D.txt (COLMAP always writes it; without it the scene has no
// points) into one View per image, each with its camera's intrinsics and the
// image's pose, and one ScenePoint per point; image_name is NAME as written
// (relative to the capture's image folder).
// Throws IoError naming the file and line: missing file, bad number, wrong
// parameter count, unsupported camera model, unknown or duplicate ids, zero
// or non-finite quaternion, invalid intrinsics (non-positive size or focal),
// a colour outside 0..255, a track naming an image or POINT2D_IDX that
// images.txt does not have.
Scene read_colmap_text(const std::filesystem::path& dir);

// The parser behind read_colmap_text, on bytes in memory; the source names
// appear in error messages. Without points3d_txt the scene has no points
// (an empty points3D.txt reads the same).
Scene parse_colmap_text(std::span<const char> cameras_txt, std::span<const char> images_txt,
                        const std::string& cameras_source = "cameras.txt",
                        const std::string& images_source = "images.txt");
Scene parse_colmap_text(std::span<const char> cameras_txt, std::span<const char> images_txt,
                        std::span<const char> points3d_txt,
                        const std::string& cameras_source = "cameras.txt",
                        const std::string& images_source = "images.txt",
                        const std::string& points3d_source = "points3D.txt");

// Writes dir/cameras.txt (one camera per view, ids 1..N), dir/images.txt
// (image ids 1..N; POINTS2D: one entry per track element naming the image)
// and dir/points3D.txt (point ids 1..M), creating dir. Numbers are written in
// shortest round-trip form, so a read gives back the same doubles (the
// rotation up to quaternion conversion, ~1e-16), and the same Scene as
// write_colmap_binary of it gives.
// Throws InvalidArgument for an invalid camera (Camera::validate), fx != fy
// on a one-focal model (SIMPLE_*, RADIAL), an image name that is empty or
// holds whitespace (COLMAP splits NAME at spaces), a non-finite point or a
// track naming a missing view; IoError when a file cannot be written.
void write_colmap_text(const Scene& scene, const std::filesystem::path& dir);

// Reads the COLMAP model in dir, whichever format it is: binary
// (read_colmap_binary) when cameras.bin and images.bin are there, else text
// (read_colmap_text). Throws IoError naming dir when it holds neither pair
// (and says so when dir/0 holds one, COLMAP's sparse/0 layout), or the
// reader's IoError.
Scene read_colmap_model(const std::filesystem::path& dir);

}  // namespace hairfab::io
