// 3MF (3D Manufacturing Format, https://3mf.io) through lib3mf 1.8 (Debian).
//
// A 3MF file is a ZIP package holding XML: a unit (millimeter unless given),
// mesh objects with shared vertices and triangles, build items placing
// objects with affine transforms, and (materials extension) colour groups
// whose colours are sRGB, 8 bits per channel (#RRGGBBAA).
//
// hairfab's TriMesh colours are linear RGB: the writer encodes them with the
// sRGB transfer function (IEC 61966-2-1) and rounds to 8 bits; the reader
// decodes back to linear. A round trip therefore keeps colours to within half
// an 8-bit sRGB step.
//
// Precision: lib3mf 1.8 prints coordinates in fixed point with 6 decimals
// ("%f"), so positions come back to within 5e-7 units (plus float rounding);
// values with at most 6 decimals come back exactly.
#pragma once

#include <filesystem>

#include "hairfab/core/trimesh.h"

namespace hairfab::io {

// Reads every build item of a 3MF file into one TriMesh: each item's mesh
// object (or, recursively, components object) is appended with its
// transform applied; a file without build items contributes its mesh
// objects as stored. Vertices stay shared as in the file.
//   unit       millimeter, centimeter, meter, inch map to LengthUnit; a
//              micrometer or foot file is converted to millimetres.
//   colors     filled when any triangle carries a colour (colour group or base
//              material display colour): per vertex, the mean in linear RGB
//              of the colours its triangle corners carry; vertices without a
//              coloured corner get the object's default colour, else white.
// Throws IoError with the path and lib3mf's message: missing file, not a ZIP,
// not a 3MF package, malformed model XML; also non-finite coordinates (naming
// the vertex) and components nested deeper than 32 levels.
TriMesh read_3mf(const std::filesystem::path& path);

// Writes `mesh` as one mesh object with one build item (identity transform).
//   unit       mesh.unit; kUnknown is written as millimeter (3MF's default).
//   colors     when present: a colour group with per-triangle-vertex colours
//              (linear -> sRGB 8-bit, clamped to [0, 1]), alpha 255.
// Normals, directions, hair mask and scalars are not stored (3MF core has no
// place for them). A mesh without faces is written as a model with no object.
// Throws InvalidData for an invalid mesh (TriMesh::validate) or a degenerate
// face (a repeated vertex: 3MF forbids it, naming the face); IoError naming
// the path when lib3mf fails or the file cannot be written. The package is
// encoded in memory first, so a lib3mf failure leaves no partial file.
void write_3mf(const TriMesh& mesh, const std::filesystem::path& path);

}  // namespace hairfab::io
