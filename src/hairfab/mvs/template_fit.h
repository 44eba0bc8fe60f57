// Progressive template fitting (Luo et al. 2012 sec. 4, "Final geometry
// reconstruction": the partial depth maps are merged by the Poisson surface
// of all their points (Kazhdan et al. 2006) used as a template, which is
// then deformed to fit the depth maps, after Li, Adams, Guibas, Pauly,
// "Robust single-view geometry and motion reconstruction", SIGGRAPH Asia
// 2009). The seminar keeps only the two citations; the rules are ours, in
// the form of Li 2009's detail-preserving fit with a stiffness that is
// relaxed from round to round:
//
//   correspondences  each round, for each template vertex x_i and each view
//                    v whose depth map sees it (in front of the camera, its
//                    normal facing the camera, not hidden by the template
//                    itself: an Embree shadow ray), the depth map's pixels
//                    in a (2r+1)^2 window around x_i's projection lifted to
//                    3D; the one nearest to x_i, kept when closer than tau.
//                    Each view votes the offset of that point along x_i's
//                    normal; the target is t_i = x_i + n_i median_v(offset)
//                    (robust to one view's outlier; along the normal so that
//                    the template does not slide along itself and fold).
//   deformation      x = argmin  w |L (x - x_prev)|^2 + sum_i c_i |x_i - t_i|^2
//                    + eps |x - x_prev|^2 (x_prev: before the step; c_i = 1
//                    with a target, else 0), L the uniform (umbrella)
//                    Laplacian: its penalty on the displacement keeps the
//                    template's detail (Li 2009's detail-preserving
//                    regulariser, in Sorkine et al. 2004's Laplacian form),
//                    vertices without a correspondence (c_i = 0) follow
//                    their neighbours smoothly, and eps keeps the system
//                    regular on parts without any data. Uniform, not
//                    cotangent, weights: marching-cubes slivers of the
//                    Poisson mesh give cotangents of any size and sign.
//                    Eigen's sparse Cholesky (SimplicialLDLT), three
//                    right-hand sides.
//   progressive      `rounds` rounds from coarse to fine: w and tau go
//                    geometrically from their start to their end values
//                    (large stiffness and reach first: the template moves as
//                    a whole towards the data; then small: detail), each
//                    with `iterations` correspondence + solve steps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

class RayCaster;

struct TemplateFitOptions {
  bool enabled = true;
  bool raw_depths = true;
  int rounds = 4;
  int iterations = 1;
  double stiffness_start = 3000, stiffness_end = 300;
  double distance_start = 0.05, distance_end = 0.01;
  int window_px = 2;
  int min_views = 1;
  double regularization = 1e-3;
  std::int64_t max_vertices = 500'000;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("enabled", s.enabled, {.help = "deform the Poisson template onto the depth maps (off: the notemplate "
                                     "ablation; the Poisson mesh is the output)",
                             .ref = "Luo et al. 2012 sec. 4 after Li et al. 2009"});
    v("raw_depths", s.raw_depths,
      {.help = "fit the partial depth maps before fusion's consistency check (false: the fused ones)",
       .ref = "ours: on the wavy capture the fused maps (44 % coverage) pull the template off (mesh depth median "
              "14.7 mm against the Poisson template's 13.4), the raw ones improve it (12.0; docs/mvs.md)"});
    v("rounds", s.rounds, {.min = 1, .max = 20, .help = "coarse-to-fine rounds of stiffness and reach",
                           .ref = "ours: 4 (Li et al. 2009 relax the stiffness over a few rounds)"});
    v("iterations", s.iterations, {.min = 1, .max = 20, .help = "correspondence + solve steps per round",
                                   .ref = "ours: 1; 2 moved the template further into the depth maps' noise "
                                          "(twice the time, 2 % of its area turned over against 0.6 %)"});
    v("stiffness_start", s.stiffness_start,
      {.min = 0, .max = 1e8, .min_exclusive = true, .help = "weight w of |L (x - x_prev)|^2 in the first round",
       .ref = "ours: 3000, a displacement spread over about 7 edges"});
    v("stiffness_end", s.stiffness_end,
      {.min = 0, .max = 1e8, .min_exclusive = true, .help = "weight w in the last round (<= stiffness_start)",
       .ref = "ours: 300 (about 4 edges); lower crumples the template on the depth maps' noise (100 -> 1: "
              "10 % of its area turned over on the wavy capture)"});
    v("distance_start", s.distance_start,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "farthest correspondence in the first round, fraction of the template's bounding-box diagonal",
       .ref = "ours: 5 % (3 cm on the wavy capture's 61 cm template)"});
    v("distance_end", s.distance_end,
      {.min = 0, .max = 1, .min_exclusive = true,
       .help = "farthest correspondence in the last round (<= distance_start), fraction of the diagonal",
       .ref = "ours: 1 % (6 mm)"});
    v("window_px", s.window_px, {.min = 0, .max = 16, .unit = "px",
                                 .help = "correspondence search window radius around a vertex's projection",
                                 .ref = "ours: 5x5 pixels"});
    v("min_views", s.min_views, {.min = 1, .max = 64, .help = "views that must give a vertex a correspondence",
                                 .ref = "ours"});
    v("regularization", s.regularization,
      {.min = 0, .max = 1, .min_exclusive = true, .help = "eps of eps |x - x_prev|^2 (keeps parts without data in place)",
       .ref = "ours"});
    v("max_vertices", s.max_vertices,
      {.min = 1, .max = 100'000'000, .help = "refuse templates with more vertices (the Cholesky factor's memory)",
       .ref = "ours: the factor of a 216k-vertex Poisson mesh holds 35M entries (0.4 GB); 500k is about 1.5 GB"});
  }
  // The ranges, and start >= end for the stiffness and the distance.
  void validate() const;
};

// A depth map to fit: a camera and its camera-z map at the camera's size (1
// channel, 0 = no depth).
struct TemplateFitView {
  Camera camera;
  Image depth;
};

struct TemplateFitRound {
  double stiffness = 0, distance = 0;  // distance in the mesh's unit
  std::size_t matched = 0;             // vertices with a target in the round's last iteration
  double mean_move = 0;                // mean |x - x_prev| over the round, mesh unit
};

struct TemplateFitStats {
  std::vector<TemplateFitRound> rounds;
  std::size_t vertices = 0;
  std::size_t matched = 0;    // vertices with a target in the last iteration
  double mean_move = 0;       // mean |x - template| over all vertices, mesh unit
  double flipped_area = 0;    // share of the template's area whose faces turned over (a crumpled fit)
  double seconds = 0;
};

// Called with (rounds done, rounds) after each round.
using TemplateFitProgress = std::function<void(std::size_t, std::size_t)>;

// The template deformed onto the depth maps: the same faces and
// attributes, the positions moved (normals recomputed when the template had
// them). Views without a depth map (empty) are skipped. Throws
// InvalidArgument for bad options, a template above max_vertices, a depth
// map that is not its camera's size, has more than one channel or a
// non-finite or negative depth;
// InvalidData for an invalid template or one without faces.
TriMesh fit_template(const TriMesh& template_mesh, const std::vector<TemplateFitView>& views,
                     const TemplateFitOptions& options = {}, TemplateFitStats* stats = nullptr,
                     const TemplateFitProgress& progress = {});

// The mesh's camera z at every pixel centre of `camera` (0 where the ray
// misses it): the depth map of a mesh, to score it like a stereo depth map.
Image render_mesh_depth(const RayCaster& mesh, const Camera& camera);

}  // namespace hairfab
