// Contour points (Chen et al. section 4.1, Algorithm 1 lines 3-11): the
// oriented points on the outer surface of a hairstyle, found from its strand
// structure rather than from point density.
//
// The (calibrated, filtered) strands I_0 and their projections I_1 (onto the
// xz plane) and I_2 (onto the xy plane) are each clustered with QuickBundles
// into C_0, C_1, C_2 clusters. For every cluster c_ij, the 3D points P_ij of
// its strands get an alpha shape (CGAL Alpha_shape_3 with the cluster's
// optimal alpha, the smallest that makes one solid component: Xu & Harada's
// automatic alpha-shape reconstruction, which Chen et al. cite as [26]); its
// boundary facets are oriented consistently outward, and boundary vertices
// get area-weighted normals of their incident boundary facets. B_i is the
// union of the cluster boundaries of I_i. A strand point that is a boundary
// point in all three B_i is an outer contour point: internal boundaries
// differ between the three clusterings and drop out of the intersection.
// Its normal is the normalised mean of its three normals. Optionally (not
// in the paper; off by default) points whose three normals disagree, mean
// shorter than min_normal_agreement, are dropped.
//
// Alpha shapes of all strand points (~1M for 10k strands) would dominate
// the time, so strands are first resampled to point_spacing; the same
// points serve all three clusterings so that the intersection is by index.
//
// Each alpha shape is computed on the cluster's Delaunay triangulation
// directly (see contour_points.cpp), without the full alpha spectrum: at a
// given alpha, the same boundary as CGAL's Alpha_shape_3 in REGULARIZED
// mode; the alpha is the smallest at which CGAL's own predicates hold
// find_optimal_alpha(1)'s criterion (all points solid, one solid
// component). CGAL's find_optimal_alpha bisects assuming the component
// count is monotone and can land higher (it agrees on 25 of the 27 random
// point sets of contour_points_test, ours is never above it).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "hairfab/core/strands.h"
#include "hairfab/geometry/poisson.h"  // OrientedPoints
#include "hairfab/util/fields.h"

namespace hairfab {

struct ContourOptions {
  std::size_t clusters_3d = 15;  // C_0, Chen et al.: "usually in [10, 20]"
  std::size_t clusters_xz = 7;   // C_1, Chen et al.: [4, 10]
  std::size_t clusters_xy = 7;   // C_2, Chen et al.: [4, 10]
  // Strand resampling before the alpha shapes, in strand units; 0 = auto:
  // the coarser of (bounding-box diagonal / 300) and (total strand length /
  // target_points). Not in the paper (speed: the three sets of alpha shapes
  // cost ~10 us per candidate point on one core, dominated by the Delaunay
  // triangulations).
  double point_spacing = 0.0;
  // Candidate point budget of the auto spacing (~2 s on 2 cores at 150k).
  std::size_t target_points = 150000;
  // Multiplies each cluster's optimal alpha (1 = Xu & Harada's choice);
  // larger gives smoother, more closed cluster surfaces.
  double alpha_scale = 1.0;
  // Mean of the three unit normals must be at least this long to keep a
  // point; 0 = keep all (Chen et al. have no such filter; see
  // docs/printable.md for what 0.3 changes).
  double min_normal_agreement = 0.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("clusters_3d", s.clusters_3d, {.min = 1, .help = "QuickBundles clusters C_0 of the 3D strands",
                                     .ref = "Chen et al. Alg. 1: usually in [10, 20]"});
    v("clusters_xz", s.clusters_xz, {.min = 1, .help = "clusters C_1 of the xz projections",
                                     .ref = "Chen et al. Alg. 1: [4, 10]"});
    v("clusters_xy", s.clusters_xy, {.min = 1, .help = "clusters C_2 of the xy projections",
                                     .ref = "Chen et al. Alg. 1: [4, 10]"});
    v("point_spacing", s.point_spacing,
      {.min = 0, .help = "strand resampling before the alpha shapes, in strand units (0 = auto)"});
    v("target_points", s.target_points, {.min = 1000, .help = "candidate point budget of the auto spacing"});
    v("alpha_scale", s.alpha_scale, {.min = 0, .min_exclusive = true,
                                     .help = "multiplies each cluster's optimal alpha",
                                     .ref = "Xu & Harada's automatic alpha (Chen et al. [26]): 1"});
    v("min_normal_agreement", s.min_normal_agreement,
      {.min = 0, .max = 1, .help = "drop contour points whose mean of three unit normals is shorter (0 = off)",
       .ref = "not in Chen et al.: off"});
  }
  void validate(const std::string& path = "contour") const;
};

struct ContourResult {
  OrientedPoints contour;                // the outer contour points P
  std::size_t candidate_points = 0;      // resampled strand points
  std::array<std::size_t, 3> boundary_points{};  // |B_0|, |B_1|, |B_2|
};

// Throws InvalidArgument for bad options and InvalidData when the strands
// are empty or too few to form any alpha shape.
ContourResult extract_contour_points(const Strands& calibrated,
                                     const ContourOptions& options = {});

namespace detail {

// Boundary of one cluster's alpha shape (exposed for the test against
// CGAL's Alpha_shape_3): indices (into `points`) of its boundary vertices,
// by ascending position in `members`, their area-weighted outward normals,
// and the alpha used (Xu & Harada's optimal alpha x alpha_scale; 0 when
// there is no shape).
struct ClusterBoundary {
  std::vector<std::uint32_t> points;
  std::vector<Vec3f> normals;
  double alpha = 0;
};
// The alpha shape boundary of the points `members` (indices into
// `points`). Empty when the points span less than 3 dimensions.
ClusterBoundary cluster_boundary(const std::vector<Vec3f>& points,
                                 const std::vector<std::uint32_t>& members, double alpha_scale);

}  // namespace detail

}  // namespace hairfab
