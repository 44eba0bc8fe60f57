// COLMAP sparse model, binary format: cameras.bin, images.bin, points3D.bin
// in one folder, what COLMAP writes by default. The same model as the text
// format (io/colmap.h, whose conventions hold here too: poses, pixel centres,
// the five supported camera models, views in IMAGE_ID order and points in
// POINT3D_ID order); text and binary of one model read to the same Scene.
//
// Layout, as COLMAP's ReadCamerasBinary / ReadImagesBinary /
// ReadPoints3DBinary (src/colmap/scene/reconstruction_io_binary.cc; 3.8:
// src/base/reconstruction.cc) read it, all little-endian, no padding:
//   cameras.bin   uint64 num_cameras, then per camera
//                   uint32 camera_id, int32 model_id, uint64 width, uint64 height,
//                   double params[n]   (n fixed by the model, COLMAP's order)
//   images.bin    uint64 num_images, then per image
//                   uint32 image_id, double qw qx qy qz tx ty tz, uint32 camera_id,
//                   name bytes ending in NUL, uint64 num_points2D, then per point
//                   double x, double y, uint64 point3D_id (2^64 - 1: none)
//   points3D.bin  uint64 num_points3D, then per point
//                   uint64 point3D_id, double x y z, uint8 r g b, double error,
//                   uint64 track_length, then per element
//                   uint32 image_id, uint32 point2D_idx
// model_id is COLMAP's CameraModelId (SIMPLE_PINHOLE 0, PINHOLE 1,
// SIMPLE_RADIAL 2, RADIAL 3, OPENCV 4, OPENCV_FISHEYE 5, FULL_OPENCV 6, ...).
// COLMAP versions with rigs and frames add rigs.bin and frames.bin beside
// these; hairfab reads neither (one camera per image, its own pose, which
// images.bin still holds).
//
// Safety: every count is checked against the bytes left (each record's
// smallest size) before anything is allocated or looped over, a name must
// end in NUL within the file, and bytes after the last record are an error
// (they mean a wrong count). Errors are IoError naming the file, the byte
// offset and the field.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "hairfab/core/camera.h"

namespace hairfab::io {

// Reads dir/cameras.bin, dir/images.bin and, when it is there,
// dir/points3D.bin (COLMAP always writes it; without it the scene has no
// points). Throws IoError naming the file, offset and field: missing or
// truncated file, a count larger than the file can hold, an unsupported or
// unknown model id, a size outside 1..65536, non-finite numbers, a zero
// quaternion, invalid intrinsics, unknown or duplicate ids, a name without
// NUL, a track naming an image or point2D_idx images.bin does not have,
// trailing bytes.
Scene read_colmap_binary(const std::filesystem::path& dir);

// The parser behind read_colmap_binary, on bytes in memory; the source names
// appear in error messages. Without points3d_bin the scene has no points;
// given, it must be a whole points3D.bin (at least its count).
Scene parse_colmap_binary(std::span<const char> cameras_bin, std::span<const char> images_bin,
                          const std::string& cameras_source = "cameras.bin",
                          const std::string& images_source = "images.bin");
Scene parse_colmap_binary(std::span<const char> cameras_bin, std::span<const char> images_bin,
                          std::span<const char> points3d_bin,
                          const std::string& cameras_source = "cameras.bin",
                          const std::string& images_source = "images.bin",
                          const std::string& points3d_source = "points3D.bin");

// Writes dir/cameras.bin, dir/images.bin and dir/points3D.bin, creating dir,
// with the ids and 2D points write_colmap_text gives (camera and image ids
// 1..N, point ids 1..M, one 2D point per track element); doubles are stored
// as they are, so a read gives back the same Scene (rotation to ~1e-16).
// Throws InvalidArgument as write_colmap_text, except that names may hold
// spaces here (not NUL); IoError when a file cannot be written.
void write_colmap_binary(const Scene& scene, const std::filesystem::path& dir);

}  // namespace hairfab::io
