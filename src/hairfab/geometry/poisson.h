// Screened Poisson surface reconstruction (Kazhdan & Hoppe, ACM TOG 32(3),
// 2013; Chen et al. section 4.2) of oriented points, through Open3D's
// implementation (Kazhdan's PoissonRecon). The output is the closed
// iso-surface; low-density parts (surface the solver invented far from any
// sample) can be trimmed away by whole shells so that the result stays
// closed.
//
// Known trap (DESIGN.md): Open3D's solver runs for minutes on perfectly
// regular input (points on a grid, e.g. from a voxelised or procedural
// source) that takes seconds with slight noise, so points are jittered by a
// tiny deterministic amount first.
#pragma once

#include <string>
#include <vector>

#include "hairfab/core/strands.h"  // Vec3f
#include "hairfab/core/trimesh.h"
#include "hairfab/core/units.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// Points with unit normals, both #P.
struct OrientedPoints {
  std::vector<Vec3f> points;
  std::vector<Vec3f> normals;
  std::size_t size() const { return points.size(); }
};

struct PoissonOptions {
  // Octree depth (resolution 2^depth over the bounding cube). PoissonRecon's
  // default is 8, and it is ours: on a 10k-strand wavy hairstyle depth 9
  // gave the same fidelity (std of strand-surface distance 0.788 vs 0.789
  // cm after remeshing to 100k faces) in twice the time (4.1 vs 2.1 s).
  int depth = 8;
  // Bounding cube = scale x the points' bounding box (PoissonRecon: 1.1).
  double scale = 1.1;
  // Drop shells whose mean sample density (Open3D's per-vertex density) is
  // below this quantile of all vertex densities; 0 = keep all. [0, 1).
  double trim_density_quantile = 0.0;
  // Deterministic jitter, as a fraction of the bounding-box diagonal, that
  // breaks regular inputs (see above).
  double jitter = 1e-5;
  // Solver threads (OpenMP); 0 = hardware concurrency. 1 by default: the
  // output is then bit-identical from run to run, and libgomp's spinning
  // workers lose badly to any other busy process (measured on 2 loaded
  // cores: 3k points at depth 7 took 1.9 s on 1 thread, 17 s on 2).
  int threads = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("depth", s.depth, {.min = 5, .max = 12, .help = "Poisson octree depth",
                         .ref = "Kazhdan & Hoppe 2013; PoissonRecon default", .flag = "poisson-depth"});
    v("scale", s.scale, {.min = 1, .min_exclusive = true,
                         .help = "bounding cube / the points' bounding box", .ref = "PoissonRecon default"});
    v("trim_density_quantile", s.trim_density_quantile,
      {.min = 0, .max = 1, .help = "drop shells below this density quantile (< 1; 0 = keep all)"});
    v("jitter", s.jitter, {.min = 0, .help = "deterministic jitter / bounding-box diagonal (breaks regular input)"});
    v("threads", s.threads, {.min = 0, .help = "Poisson solver threads (0 = all cores)", .flag = "poisson-threads"});
  }
  // The declared ranges, and trim_density_quantile < 1. `path` names the
  // struct in errors ("chen.poisson.depth must be in [5, 12], got 14").
  void validate(const std::string& path = "poisson") const;
};

// Closed triangle mesh in the points' frame; unit as given. Throws
// InvalidArgument for bad options and InvalidData for fewer than 10 points,
// non-finite points or normals, or when the solver returns nothing.
TriMesh screened_poisson(const OrientedPoints& points, LengthUnit unit,
                         const PoissonOptions& options = {});

}  // namespace hairfab
