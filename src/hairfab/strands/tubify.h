// Strands to a triangle mesh of tubes: the naive printable baseline of Chen
// et al., "3D printed hair" (Fig. 2b: every strand thickened into a tube).
//
// Per strand point a ring of `sides` vertices in the plane normal to the
// point tangent (the bisector of the adjacent segments, so joints are
// mitred), oriented by a rotation-minimising (parallel-transport) frame so
// rings do not twist (Bishop, "There is more than one way to frame a curve",
// 1975). Each end gets a cap: one centre vertex and a fan. Each tube is a
// closed, 2-manifold, outward-oriented shell with
//   vertices = points * sides + 2,   faces = 2 * sides * (points - 1) + 2 * sides.
// Tubes of different strands are separate shells (they may intersect; a
// union needs a mesh boolean). Strands with fewer than 2 points or with
// non-finite points are skipped.
#pragma once

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"

namespace hairfab {

struct TubifyOptions {
  int sides = 6;     // vertices per ring, in [3, 256]
  float radius = 0;  // tube radius in strand units; 0 = half the per-point thickness (a diameter)
  float min_radius = 0;    // lower bound on every ring radius in strand units, >= 0
  bool colors = true;      // copy strand colors to the vertices when present
  bool directions = true;  // store the unit strand tangent per vertex (TriMesh::directions)
  std::size_t max_vertices = 100000000;  // the mesh may not exceed this (memory), >= 1

  void validate() const;
};

// Vertices are laid out strand after strand: the rings root to tip, then the
// root cap centre, then the tip cap centre. Throws InvalidArgument("radius")
// when radius is 0 and the strands have no thickness, and
// InvalidArgument("max_vertices") when the mesh would exceed it.
TriMesh tubify(const Strands& strands, const TubifyOptions& options = {});

}  // namespace hairfab
