// Isotropic remeshing (Botsch & Kobbelt, "A remeshing approach to
// multiresolution modeling", SGP 2004; the method Chen et al. cite in
// section 4.2) via CGAL's Polygon_mesh_processing::isotropic_remeshing:
// split long / collapse short edges, flip towards valence 6, tangential
// relaxation, projection back to the input surface. The result has nearly
// equilateral triangles of a chosen edge length, so the face count can be
// set (Chen et al.: 20k-500k faces suit printing; default ~100k).
#pragma once

#include <cstddef>
#include <string>

#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct RemeshOptions {
  // Target number of faces; the edge length is derived from the surface
  // area assuming equilateral triangles (L = sqrt(4 A / (sqrt(3) F))).
  // Used when target_edge_length is 0.
  std::size_t target_faces = 100'000;
  // Target (mean) edge length in mesh units; 0 = derive from target_faces.
  // At most ~10M faces' worth (InvalidArgument otherwise).
  double target_edge_length = 0.0;
  // Remeshing iterations (CGAL default 1; Botsch & Kobbelt use ~5-10,
  // 3 is enough for a near-uniform result). The first costs most
  // (150k -> 100k faces: ~2.8 s CPU for 1, +0.6 s per further one).
  int iterations = 3;
  // Tangential relaxation steps per iteration.
  int relaxation_steps = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("target_faces", s.target_faces,
      {.min = 100, .max = 10'000'000, .help = "target face count of the remeshing",
       .ref = "Chen et al. sec. 5: 20k-500k suit printing", .flag = "faces"});
    v("target_edge_length", s.target_edge_length,
      {.min = 0, .help = "target edge length in mesh units (0 = from target_faces)"});
    v("iterations", s.iterations, {.min = 1, .max = 50, .help = "isotropic remeshing iterations",
                                   .ref = "Botsch & Kobbelt 2004", .flag = "remesh-iterations"});
    v("relaxation_steps", s.relaxation_steps, {.min = 0, .max = 50, .help = "tangential relaxation steps per iteration"});
  }
  void validate(const std::string& path = "remeshing") const;
};

// Remeshes a closed or open triangle mesh (boundary edges are kept).
// Attributes are dropped (recompute normals/direction fields afterwards).
// Throws InvalidArgument for bad options and InvalidData for an invalid or
// empty mesh or one CGAL cannot represent (non-manifold: repair first).
TriMesh remesh_isotropic(const TriMesh& mesh, const RemeshOptions& options = {});

// Edge length that gives about `faces` equilateral triangles on a surface
// of the given area.
double edge_length_for_faces(double area, std::size_t faces);

}  // namespace hairfab
