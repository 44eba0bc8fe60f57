// Fidelity of a printable mesh to the strands it was made from.
//
// - Chen et al.'s metric (section 5, "Evaluation", Fig. 10): the mean and
//   standard deviation of the distance from every input strand point to the
//   output surface (unsigned; smaller std = better fidelity).
// - The reverse one-sided distance, from the surface (its vertices, which
//   remeshing spreads evenly) to the nearest strand point: surface the
//   method invented where there is no hair.
// - The symmetric Hausdorff distance, the larger of the two maxima.
// - Direction-field agreement: for strand points within direction_band of
//   the surface, the mean |cos| between the strand tangent and the mesh's
//   direction field interpolated (barycentrically) at the closest surface
//   point; 1 = the field follows the strands.
#pragma once

#include <cstddef>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"

namespace hairfab {

struct FidelityOptions {
  // Strand points evaluated: every k-th so that at most this many are used;
  // 0 = all. Keeps the metric cheap on million-point hairstyles.
  std::size_t max_strand_points = 0;
  // Band for the direction agreement, as a fraction of the strands'
  // bounding-box diagonal; > 0.
  double direction_band = 0.01;

  void validate() const;
};

struct FidelityMetrics {
  std::size_t strand_points = 0;   // evaluated
  std::size_t surface_points = 0;  // mesh vertices
  std::size_t faces = 0;
  // Strand points -> surface (Chen et al.), in the strands' unit.
  double mean_distance = 0, std_distance = 0, max_distance = 0;
  // Surface vertices -> nearest strand point.
  double mean_reverse = 0, std_reverse = 0, max_reverse = 0;
  double hausdorff = 0;
  // Mean |cos| (see above); negative when the mesh has no direction field
  // or no strand point lies within the band.
  double direction_agreement = -1;
  std::size_t direction_samples = 0;
};

// Mesh and strands in the same frame and unit. Throws InvalidArgument for
// bad options and InvalidData for an empty or invalid mesh or strands.
FidelityMetrics measure_fidelity(const TriMesh& mesh, const Strands& strands,
                                 const FidelityOptions& options = {});

}  // namespace hairfab
