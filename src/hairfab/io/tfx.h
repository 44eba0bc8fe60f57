// AMD TressFX binary strand files (.tfx). Two layouts exist, told apart by the
// leading float `version` (TressFXAsset::LoadHairData does the same):
//
// version 4.x: TressFXTFXFileHeader, 160 bytes (TressFX 4, TressFXFileFormat.h)
//   float version; uint32 numHairStrands, numVerticesPerStrand;
//   uint32 offsetVertexPosition   float4[#S * V]  xyz + w (inverse mass: 0 = pinned)
//   uint32 offsetStrandUV         float2[#S]      0 = absent
//   uint32 offsetVertexUV         float2[#S * V]  0 = absent
//   uint32 offsetStrandThickness  float[#S]       0 = absent
//   uint32 offsetVertexColor      float4[#S * V]  0 = absent
//   uint32 reserved[32]
// version 3.x: TressFXFileObject, 296 bytes (TressFX 3)
//   float version; uint32 numGuideHairStrands, numVerticesPerStrand,
//   numFollowHairsPerGuideHair; bool bothEndsImmovable (+3 padding bytes);
//   uint32 reserved1[31]; then the offsets verticesOffset (float3[#S * V]),
//   perStrandThicknessOffset (float[#S]), perStrandTexCoordOffset (float2[#S]),
//   perVertexColorOffset (float4[#S * V]), guideHairStrandOffset (uint32[#S]),
//   perVertexTexCoordOffset (float2[#S * V]); uint32 reserved2[32].
//
// Offsets are bytes from the file start; every strand has V vertices, root
// first. The format carries no unit (unit = kUnknown). Mapping to Strands:
// strand UV -> root_uv; per-strand thickness (a unitless coefficient TressFX
// multiplies with its fibre radius) -> thickness of every point of the strand;
// vertex color RGB -> colors (alpha dropped). Vertex UVs, w, follow-hair
// counts and guide indices have no place in Strands and are dropped.
#pragma once

#include <span>
#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/util/fields.h"

namespace hairfab::io {

// What parse_tfx saw in the file beyond the strands.
struct TfxFileInfo {
  int layout = 0;               // 3 (TressFXFileObject) or 4 (TressFXTFXFileHeader)
  float version = 0;            // the version field as stored
  int immovable_vertices = -1;  // leading w == 0 vertices per strand; -1 if strands differ
  bool has_vertex_uv = false;   // per-vertex UVs were present (dropped)
};

struct TfxWriteOptions {
  // Leading vertices of each strand written with w = 0, which TressFX pins
  // during simulation; its own v3 loader pins 2 (AMD's ratboy sample does too,
  // sintel.tfx pins 1). Range [0, 64].
  int immovable_vertices = 2;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("immovable_vertices", s.immovable_vertices,
      {.min = 0,
       .max = 64,
       .help = "leading vertices of each strand pinned (w = 0) for TressFX's simulation",
       .ref = "TressFX v3 loader: 2"});
  }
  // Throws InvalidArgument naming the field when it is out of range.
  void validate() const;
};

// Parses either layout into #S strands of V points each. `source` names the
// file in errors; `info`, when given, receives the layout details. Throws
// IoError (source, byte offset, what was expected) on an empty input, an
// unsupported version, an array offset inside the header or past the end,
// counts the file size cannot hold, NaN/Inf points (naming strand and point),
// non-finite attributes and bytes after the last array.
Strands parse_tfx(std::span<const char> bytes, const std::string& source,
                  TfxFileInfo* info = nullptr);

// The exact bytes of a version-4 .tfx: header, float4 positions, then strand
// UVs (if root_uv), vertex colors (if colors; alpha 1) and strand thickness
// (if thickness; the strand's value when all its points agree, else their
// mean). No unit conversion. Throws InvalidData naming the first strand whose
// point count differs from strand 0's, or when the strands have no points.
std::string serialize_tfx(const Strands& strands, const TfxWriteOptions& options = {});

}  // namespace hairfab::io
