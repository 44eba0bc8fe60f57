// Fidelity of a printable mesh to the strands it was made from.
//
// - Chen et al.'s metric (section 5, "Evaluation", Fig. 10): the mean and
//   standard deviation of the distance from every input strand point to the
//   output surface (unsigned; smaller std = better fidelity).
// - The reverse one-sided distance, from the surface (its vertices, which
//   remeshing spreads evenly) to the nearest strand point: surface the
//   method invented where there is no hair.
// - The symmetric Hausdorff distance, the larger of the two maxima.
// - Coverage: the fraction of strand points inside the surface or within
//   coverage_distance of it (issue 10: a surface that cuts away the sparse
//   fringe must not score well on the mean). Inside is judged by the closest
//   feature's angle-weighted pseudo-normal, on closed meshes only (on an
//   open one only the distance counts).
// - Direction-field agreement: for strand points within direction_band of
//   the surface, the mean |cos| between the strand tangent and the mesh's
//   direction field interpolated (barycentrically) at the closest surface
//   point; 1 = the field follows the strands.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/printable/direction_field.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct FidelityOptions {
  // Strand points evaluated: every k-th so that at most this many are used;
  // 0 = all. Keeps the metric cheap on million-point hairstyles.
  std::size_t max_strand_points = 0;
  // Band for the direction agreement, as a fraction of the strands'
  // bounding-box diagonal.
  double direction_band = 0.01;
  // Coverage distance in strand units; 0 = auto: 1/250 of the strands'
  // bounding-box height, the 0.8 mm wall of a 200 mm print (make_printable
  // passes its own min_wall_mm at its print scale).
  double coverage_distance = 0.0;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("max_strand_points", s.max_strand_points,
      {.help = "evaluate at most this many strand points, every k-th (0 = all)", .flag = "max-points"});
    v("direction_band", s.direction_band,
      {.min = 0, .min_exclusive = true,
       .help = "strand points within this fraction of the bounding-box diagonal count for the direction agreement"});
    v("coverage_distance", s.coverage_distance,
      {.min = 0, .help = "strand points inside or this close to the surface are covered, strand units "
                         "(0 = 1/250 of the strands' height: 0.8 mm at 200 mm)"});
  }
  void validate(const std::string& path = "fidelity") const;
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
  // Fraction of the evaluated strand points inside or within
  // coverage_distance (strand units, as used) of the surface.
  double covered_fraction = 0;
  double coverage_distance = 0;

  // JSON keys (hairfab compare --json, the printable report): the reverse
  // distances are "*_reverse_distance"; direction_agreement is null when
  // there was nothing to measure.
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("strand_points", s.strand_points);
    v("surface_points", s.surface_points);
    v("faces", s.faces);
    v("mean_distance", s.mean_distance, {.help = "strand points to surface, strand units", .ref = "Chen et al. sec. 5"});
    v("std_distance", s.std_distance, {.ref = "Chen et al. sec. 5, Fig. 10"});
    v("max_distance", s.max_distance);
    v("mean_reverse_distance", s.mean_reverse, {.help = "surface vertices to the nearest strand point"});
    v("std_reverse_distance", s.std_reverse);
    v("max_reverse_distance", s.max_reverse);
    v("hausdorff", s.hausdorff);
    const std::optional<double> agreement =
        s.direction_agreement >= 0 ? std::optional<double>(s.direction_agreement) : std::nullopt;
    v("direction_agreement", agreement, {.help = "mean |cos| of strand tangent and direction field"});
    v("direction_samples", s.direction_samples);
    v("covered_fraction", s.covered_fraction, {.help = "strand points inside or within coverage_distance"});
    v("coverage_distance", s.coverage_distance);
  }
};

// Mesh and strands in the same frame and unit. Throws InvalidArgument for
// bad options and InvalidData for an empty or invalid mesh or strands.
FidelityMetrics measure_fidelity(const TriMesh& mesh, const Strands& strands,
                                 const FidelityOptions& options = {});
// The same with the strands' point index already built (make_printable
// builds it while the remesher runs); throws InvalidArgument when the
// index is not over these strands' points.
FidelityMetrics measure_fidelity(const TriMesh& mesh, const Strands& strands, const StrandPointIndex& index,
                                 const FidelityOptions& options = {});

}  // namespace hairfab
