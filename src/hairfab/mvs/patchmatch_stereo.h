// PatchMatch multi-view stereo: the `--method ncc` baseline that Luo et al.
// 2012's orientation-based depth is compared against (same fusion after).
//
// Per reference pixel a slanted plane: a depth (camera z) and a camera-space
// unit normal (Bleyer, Rhemann, Rother 2011, "PatchMatch Stereo"). The plane
// n^T X + d = 0 (reference camera coordinates, d = -z n^T K^-1 (u, v, 1) > 0)
// maps reference pixels to a source view by the homography
//   H = K_s (R - t n^T / d) K_r^-1,   (R, t): reference -> source pose
// (Hartley & Zisserman eq. 13.2; COLMAP's patch_match_cuda ComputeHomography).
// The matching cost of a plane in one source view is 1 - NCC of the 7x7
// reference window against its bilinearly sampled image (in [0, 2]; 2 when
// the window leaves the source image or the source patch is flat); the
// views' costs are aggregated as the mean of the best k (Kang et al. 2001
// occlusion handling; COLMAP/Galliani 2015 in spirit).
//
// Schedule (Galliani et al. 2015 "Gipuma", red-black): random init, then
// `iterations` times a pass over the black and one over the red pixels of a
// checkerboard. A pixel of one colour reads only pixels of the other colour
// (its 4 neighbours and the 4 at distance 5 along the axes), which the pass
// does not write, so the rows run in parallel and the result depends only on
// the seed (per-pixel random streams from it). Per pixel and pass:
// propagation (the neighbours' planes, re-intersected with this pixel's
// ray), then random refinement (Bleyer sec. 3.2): perturbations of depth and
// normal with ranges halved at each step and with the iteration, plus one
// fully random plane.
//
// Grey values: any (linear or sRGB-encoded); NCC is invariant to gain and
// offset per window, so either works; the hairfab CLI feeds sRGB-encoded
// luma (perceptual contrast, as COLMAP's 8-bit images).
#pragma once

#include <cstdint>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/options.h"

namespace hairfab {

struct PatchMatchOptions {
  int window = 7;              // NCC window side, pixels (odd)
  int iterations = 5;          // red + black passes
  int source_views_used = 3;   // best-k aggregation
  double min_texture_std = 0.004;  // reference windows flatter than this get no depth
  int refine_steps = 3;        // random refinement steps per pixel and pass
  std::uint64_t seed = 1;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("window", s.window,
      {.min = 3, .max = 31, .unit = "px", .help = "side of the square NCC window (odd)",
       .ref = "the issue: NCC 7x7 (COLMAP's window_radius 5 is 11x11; ours: the issue's size)"});
    v("iterations", s.iterations,
      {.min = 1, .max = 50, .help = "propagation + refinement passes (each over the black and the red pixels)",
       .ref = "Bleyer et al. 2011 sec. 3.2: 3 iterations; Galliani 2015 and COLMAP: 5 (the issue: 3-5)"});
    v("source_views_used", s.source_views_used,
      {.min = 1, .max = 64, .help = "the cost is the mean of the best this many source views' 1 - NCC",
       .ref = "ours, after Kang et al. 2001 / Galliani et al. 2015 best-k: occlusions in the other views"});
    v("min_texture_std", s.min_texture_std,
      {.min = 0, .max = 1, .help = "grey standard deviation below which a reference window has no NCC (depth 0)",
       .ref = "ours: NCC is undefined on flat windows (COLMAP's kMinNccVariance idea)"});
    v("refine_steps", s.refine_steps,
      {.min = 0, .max = 20, .help = "random refinement steps per pixel and pass, ranges halved each step",
       .ref = "Bleyer et al. 2011 sec. 3.2 (halving until small); ours: the count"});
    v("seed", s.seed, {.help = "random seed: the same seed gives the same maps"});
  }
  void validate() const;
};

struct DepthNormalMap {
  Image depth;   // 1 channel: camera z; 0 = none (outside the mask, flat window)
  Image normal;  // 3 channels: camera-space unit normal facing the camera (0 where no depth)
  Image cost;    // 1 channel: the final aggregated matching cost in [0, 2] (2 where no depth)
};

// ref_grey / source greys: 1-channel images of their camera's size. ref_mask:
// 1 channel {0, 1} of that size, or empty (= all pixels). Depths are searched
// in [near, far] (camera z). Cameras must be pinhole (undistorted). Throws
// InvalidArgument on bad options, sizes, a distorted camera ("distorted
// camera: undistort first"), no sources, a null image or a bad range.
DepthNormalMap patchmatch_stereo(const Camera& ref_camera, const Image& ref_grey, const Image& ref_mask,
                                 const std::vector<Camera>& source_cameras,
                                 const std::vector<const Image*>& source_greys, double near, double far,
                                 const PatchMatchOptions& options = {});

}  // namespace hairfab
