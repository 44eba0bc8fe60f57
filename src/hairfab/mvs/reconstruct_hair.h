// `hairfab mvs`: multi-view hair capture with orientation fields (Luo, Li,
// Paris, Weise, Pauly, Rusinkiewicz, CVPR 2012; docs/mvs.md). From a
// calibrated capture (photos, hair masks, pinhole cameras):
//
//   1. orientation pyramids of every photo (orient/orientation_field.h), or
//      given ones (the oracle run feeds the capture's truth maps);
//   2. the masks' visual hull (visual_hull.h): depth ranges and the centre;
//   3. view groups (view_groups.h): T-clusters, else baseline neighbours;
//   4. per usable group a partial depth map of its reference
//      (partial_depth.h: orientation plane sweep, structure-aware
//      aggregation, alpha-expansion, sub-pixel refinement), or with
//      method = ncc the PatchMatch NCC baseline (patchmatch_stereo.h);
//   5. fusion into oriented points (depth_fusion.h), the screened Poisson
//      template of them (geometry/poisson.h) and its progressive fit to the
//      depth maps (template_fit.h, Luo sec. 4 after Li et al. 2009): the
//      fitted template is the output mesh.
//
// Report: stages orientation, hull, groups, depth (per reference), fusion,
// mesh, template; counters views, references, skipped_groups, points,
// template.vertices, template.matched (vertices with a correspondence in the
// last step); metrics template.mean_move (mean vertex move, the capture's
// unit), template.flipped_area (share of the template's area turned over);
// events
//   group.skipped   (reference, reason: no_neighbours | narrow_span | empty_mask | flat)
//   group.depth     (reference, near, far, pixels, seconds) per depth map
//   template.round  (round, stiffness, distance, matched, mean_move) per fitting round
//   template.skipped (vertices, max_vertices): the Poisson template is too large to fit
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/core/units.h"
#include "hairfab/geometry/poisson.h"
#include "hairfab/mvs/depth_fusion.h"
#include "hairfab/mvs/grow_strands.h"
#include "hairfab/mvs/partial_depth.h"
#include "hairfab/mvs/patchmatch_stereo.h"
#include "hairfab/mvs/template_fit.h"
#include "hairfab/mvs/view_groups.h"
#include "hairfab/mvs/visual_hull.h"
#include "hairfab/orient/orientation_field.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/report.h"

namespace hairfab {

enum class MvsMethod { kLuo, kNcc };

template <>
struct EnumNames<MvsMethod> {
  static constexpr std::array<std::pair<MvsMethod, std::string_view>, 2> kNames{
      {{MvsMethod::kLuo, "luo"}, {MvsMethod::kNcc, "ncc"}}};
};

struct MvsOptions {
  MvsMethod method = MvsMethod::kLuo;
  double scale = 1.0;
  double near = 0, far = 0;  // 0, 0: from the visual hull
  std::int64_t max_pixels = 4'000'000;
  bool mesh = true;
  OrientationFieldOptions orientation;
  VisualHullOptions hull;
  ViewGroupOptions groups;
  PartialDepthOptions depth;
  PatchMatchOptions patchmatch;
  FusionOptions fusion;
  PoissonOptions poisson;
  TemplateFitOptions template_fit;  // "template.*" (a C++ keyword as a member name)
  GrowStrandsOptions strands;  // --grow-strands (grow_strands.h)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("method", s.method, {.help = "luo (orientation stereo) or ncc (PatchMatch NCC baseline)", .flag = "method"});
    v("scale", s.scale, {.min = 0, .max = 1, .min_exclusive = true,
                         .help = "work on the photos shrunk by this factor", .flag = "scale"});
    v("near", s.near, {.min = 0, .help = "nearest depth of every sweep (0 with far = 0: the visual hull's)"});
    v("far", s.far, {.min = 0, .help = "farthest depth of every sweep"});
    v("max_pixels", s.max_pixels, {.min = 1, .help = "refuse photos larger than this after scaling (memory cap)",
                                   .ref = "ours: 4 Mpx, about 2.5 GB of cost volume at 128 labels"});
    v("mesh", s.mesh, {.help = "the mesh: the screened Poisson template of the points, fitted to the depth maps"});
    v("orientation", s.orientation);
    v("hull", s.hull);
    v("groups", s.groups);
    v("depth", s.depth);
    v("patchmatch", s.patchmatch);
    v("fusion", s.fusion);
    v("poisson", s.poisson);
    v("template", s.template_fit);
    v("strands", s.strands);
  }
  void validate() const;
};

struct MvsInput {
  Scene scene;
  std::vector<Image> images;        // per view, as stored (sRGB values), or empty with given orientations
  std::vector<Image> masks;         // per view, 1 channel {0, 1}; required
  std::vector<Image> orientations;  // optional: (angle, confidence, valid) per view, full size (the oracle)
  LengthUnit unit = LengthUnit::kUnknown;
};

struct MvsGroupResult {
  ViewGroup group;
  double near = 0, far = 0;
  std::size_t pixels = 0;
  double seconds = 0;
};

struct MvsResult {
  Scene scene;                        // the cameras at working size
  std::vector<Image> orientations;    // level 0 per view: (angle, confidence, valid)
  std::vector<Image> depths;          // per view: camera z of the fused points (0 = none); empty for non-references
  std::vector<Image> raw_depths;      // per view: the partial depth map before fusion's consistency check
  std::vector<Image> costs;           // per view: matching cost at the depth, or empty
  std::vector<MvsGroupResult> groups;
  std::vector<HairPoint> points;
  FusionStats fusion;
  TriMesh mesh;                       // the fitted template (the Poisson one when template.enabled is off)
  TriMesh poisson;                    // the Poisson template before fitting; empty when the fit did not run
  Report report;
};

// A capture folder (io/capture_folder.h) as mvs input: every view needs a
// mask (InvalidArgument otherwise); the unit is cm when the folder holds
// `hairfab capture`'s strands.data (the generator's unit), else unknown.
// `views` (optional) keeps only those view indices, in that order
// (InvalidArgument for an index out of range); `oracle` (optional) reads
// that capture's truth orientation maps as the orientations. Throws IoError
// as read_capture_folder.
MvsInput read_mvs_capture(const std::filesystem::path& dir, const std::filesystem::path& masks_dir = {},
                          const std::vector<int>& views = {}, const std::filesystem::path& oracle = {});

// Progress: called with (stage, done, total) as work finishes.
using MvsProgress = std::function<void(const std::string&, std::size_t, std::size_t)>;

// Throws InvalidArgument for bad options or input (fewer than 2 views,
// image/mask counts or sizes that differ from the cameras, distorted
// cameras, photos above max_pixels), InvalidData when no group is usable or
// the masks select no hair.
MvsResult reconstruct_hair(const MvsInput& input, const MvsOptions& options = {}, const MvsProgress& progress = {});

}  // namespace hairfab
