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
// Its normal is the normalised mean of its three normals (points whose
// normals disagree, mean shorter than min_normal_agreement, are dropped).
//
// Alpha shapes of all strand points (~1M for 10k strands) would dominate
// the time, so strands are first resampled to point_spacing; the same
// points serve all three clusterings so that the intersection is by index.
//
// Each alpha shape is computed on the cluster's Delaunay triangulation
// directly (see contour_points.cpp): the same classification as CGAL's
// Alpha_shape_3 in REGULARIZED mode at find_optimal_alpha(1), without
// computing the full alpha spectrum.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "hairfab/core/strands.h"

namespace hairfab {

// Points with unit normals, both #P.
struct OrientedPoints {
  std::vector<Vec3f> points;
  std::vector<Vec3f> normals;
  std::size_t size() const { return points.size(); }
};

struct ContourOptions {
  std::size_t clusters_3d = 15;  // C_0, Chen et al.: "usually in [10, 20]"; >= 1
  std::size_t clusters_xz = 7;   // C_1, Chen et al.: [4, 10]; >= 1
  std::size_t clusters_xy = 7;   // C_2, Chen et al.: [4, 10]; >= 1
  // Strand resampling before the alpha shapes, in strand units; 0 = auto:
  // the coarser of (bounding-box diagonal / 300) and (total strand length /
  // target_points). Not in the paper (speed: the three sets of alpha shapes
  // cost ~10 us per candidate point on one core, dominated by the Delaunay
  // triangulations). >= 0.
  double point_spacing = 0.0;
  // Candidate point budget of the auto spacing (~2 s on 2 cores at 150k);
  // >= 1000.
  std::size_t target_points = 150000;
  // Multiplies each cluster's optimal alpha (1 = Xu & Harada's choice);
  // larger gives smoother, more closed cluster surfaces. > 0.
  double alpha_scale = 1.0;
  // Mean of the three unit normals must be at least this long to keep a
  // point; [0, 1].
  double min_normal_agreement = 0.3;

  void validate() const;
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

}  // namespace hairfab
