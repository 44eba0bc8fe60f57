// `hairfab stylize`: multi-view stylization of hair color and geometry on a
// proxy mesh, Echevarria et al. 2014 ("Capturing and stylizing hair for 3D
// fabrication", ACM TOG 33(4)) sections 5-7, on irregular triangle meshes.
//
// Stages, in this order (each one file pair; the report's stage names):
//   hair_region with hair_mask_from_views: hair = inside the best view's
//               mask (on the views without masks)
//   views       which views see each vertex, foreshortening omega, the best
//               view, the pixel size on the mesh (vertex_views.h; sec. 5.1)
//   bands       each photo in HSV (chroma-disc form), DoG-split into low and
//               high bands (color_init.h; sec. 5)
//   colors      low band = omega-weighted average over the views (eq. 1),
//               high band from the best view, contrast equalization (eq. 2)
//               and the global boost (color_init.h; secs. 5.1-5.3)
//   view_resize the views for the tensors and the coupled 2D filter, shrunk
//               to tensor_max_width (the tensor field is low-frequency,
//               sec. 6.3), cameras and pixel parameters scaled alike
//   per iteration i = 1..iterations (sec. 6.4, Fig. 10: coupled mesh-view):
//     view_tensors  the structure tensor of every (current) view, sigma_d = 4
//     transfer      back-projected onto the vertices' tangent planes and
//                   combined, eqs. 5-7 (tensor_transfer.h)
//     gathering     eq. 8: discrepancy beta against the mesh colors' own
//                   tensor, tau = 0.02 (gathering.h)
//     lic           line integral convolution on the mesh along the
//                   tangents, eqs. 3-4, samples weighted by 1 - beta
//                   (mesh_lic.h; sec. 6.2)
//     shock         shock filter on the mesh (mesh_shock.h; sec. 6.1)
//     view_stylize  the 2D filter on every view (stylize_image.h), so the
//                   next iteration's tensors follow the stylized colors
//   antialias   a last LIC pass, sigma = antialias_sigma_px (sec. 6.4)
//   fill        vertices no view sees take their neighbours' colors
//   geometry    d = phi Phi(v) with the wisp profile, smoothed along the
//               tangents, displaced along the normals and limited where it
//               would break printability (geometry_stylization.h; sec. 7)
//   output      low + high -> RGB (linear) per vertex, blended with the
//               unstylized colors by `blend` (Fig. 17's blends of styles)
//   check       check_printability at print size
//
// Only hair vertices (mesh.hair_mask > 0.5; all vertices when the mesh has
// no hair mask) are stylized and displaced; the others (the head) get the
// plain initialization (low + high). Pixel parameters (sigma_t, sigma_g, r,
// sigma_d) are in the photos' pixels, as the paper's (for 2592 x 1728
// photos), and reach the mesh through each vertex's pixel size in its best
// view (sec. 8: "transferred to the mesh domain ... via re-projection").
//
// Events (codes are stable):
//   views.unseen {vertices, hair_vertices}  vertices no view sees (colored
//                                            from their neighbours; counted)
//   views.no_hair {view}                     a view that sees no hair vertex
//                                            (its mask is empty or it looks
//                                            elsewhere); the others are used
//   geometry.limited {vertices}              displacements reduced to keep the
//                                            mesh free of self-intersections
//   fill.uncolored {vertices}                vertices with no seen vertex in
//                                            their component (mid gray)
// Counters: vertices, hair_vertices, views, masks, unseen_vertices,
// unseen_hair_vertices, gathered_vertices (summed over iterations),
// limited_vertices (displacements lowered: self-intersections, folds,
// degenerate faces, walls thinner than the print's 0.8 mm). Metrics: mean_abs_displacement_mm,
// max_displacement_mm, mean_beta (after the last gathering).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hairfab/core/camera.h"
#include "hairfab/core/image.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/geometry/printability.h"
#include "hairfab/orient/structure_tensor.h"
#include "hairfab/stylize/color_init.h"
#include "hairfab/stylize/gathering.h"
#include "hairfab/stylize/geometry_stylization.h"
#include "hairfab/stylize/line_integral_convolution.h"
#include "hairfab/stylize/shock_filter.h"
#include "hairfab/stylize/vertex_views.h"
#include "hairfab/util/fields.h"
#include "hairfab/util/report.h"

namespace hairfab {

struct StylizeMeshOptions {
  VertexViewsOptions views;
  ColorBandOptions bands;
  StructureTensorOptions tensor;        // of each view (sigma_d = 4 px)
  GatheringOptions gathering;  // with the mesh colors' own tensor (eq. 8's O'_g)
  LicOptions lic;
  ShockOptions shock;
  int iterations = 2;
  double antialias_sigma_px = 1.5;
  // Coupled mesh-view stylization (sec. 6.4): the views are stylized with
  // the 2D filter too, and each iteration's tensors come from them.
  bool couple_views = true;
  // The view tensors and the coupled 2D filter run on the views shrunk to
  // at most this width, their pixel parameters scaled alike (0 = full
  // size). The colors are always sampled at full size.
  int tensor_max_width = 1296;
  bool geometry = true;
  GeometryStylizeOptions displacement;
  // Smoothing of the displacements along the tangents (sec. 7 "to reduce
  // aliasing"), px; 0 = none.
  double displacement_smoothing_px = 2.0;
  double print_height_mm = 200.0;
  // Fig. 17 "blends of styles": 1 = stylized, 0 = the plain initialization.
  double blend = 1.0;
  // The hair masks shrink by this many pixels before use: pixels at a mask's
  // border mix hair and backdrop (the photo's antialiased coverage), and
  // sparse tips are mostly backdrop there.
  int mask_erosion_px = 2;
  // Hair region: the vertices inside the masks of the views that see them
  // (the best view's mask decides), instead of mesh.hair_mask.
  bool hair_mask_from_views = false;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("views", s.views);
    v("bands", s.bands);
    v("tensor", s.tensor);
    v("gathering", s.gathering);
    v("lic", s.lic);
    v("shock", s.shock);
    v("iterations", s.iterations, {.min = 1, .max = 20, .help = "coupled mesh-view stylization iterations",
                                   .ref = "Echevarria et al. 2014 sec. 6.4: two to three", .flag = "iterations"});
    v("antialias_sigma_px", s.antialias_sigma_px,
      {.min = 0, .max = 20, .unit = "px", .help = "final antialiasing LIC along the tangents (0 = none)",
       .ref = "Echevarria et al. 2014 sec. 6.4 (its form: ours, after Kyprianidis & Kang 2011)"});
    v("couple_views", s.couple_views,
      {.help = "stylize the views too and take each iteration's tensors from them (off: the photos' tensors)",
       .ref = "Echevarria et al. 2014 sec. 6.4, Fig. 10"});
    v("tensor_max_width", s.tensor_max_width,
      {.min = 0, .max = 100'000, .unit = "px",
       .help = "views shrink to this width for the tensors and the coupled 2D filter (0 = full size)",
       .ref = "ours: the tensor field is low-frequency (Echevarria et al. 2014 sec. 6.3); half the paper's 2592 px"});
    v("geometry", s.geometry, {.help = "displace the hair along its normals (this flag: colors only)",
                               .ref = "Echevarria et al. 2014 sec. 7", .flag = "no-geometry"});
    v("displacement", s.displacement);
    v("displacement_smoothing_px", s.displacement_smoothing_px,
      {.min = 0, .max = 50, .unit = "px", .help = "LIC of the displacements along the tangents (0 = none)",
       .ref = "Echevarria et al. 2014 sec. 7 'to reduce aliasing' (the size: ours)"});
    v("print_height_mm", s.print_height_mm,
      {.min = 0, .min_exclusive = true, .unit = "mm", .help = "print height of the proxy (y extent)",
       .ref = "as hairfab printable", .flag = "height"});
    v("blend", s.blend, {.min = 0, .max = 1, .help = "blend of styles: 1 = stylized, 0 = plain initialization",
                         .ref = "Echevarria et al. 2014 Fig. 17", .flag = "blend"});
    v("mask_erosion_px", s.mask_erosion_px,
      {.min = 0, .max = 50, .unit = "px", .help = "shrink the hair masks by this many pixels (mixed border pixels)",
       .ref = "ours: the border pixels mix hair and backdrop"});
    v("hair_mask_from_views", s.hair_mask_from_views,
      {.help = "hair = vertices inside their best view's hair mask (instead of the mesh's hair_mask)",
       .flag = "hair-mask-from-views"});
  }
  void validate() const;
};

struct StylizeMeshReport {
  Report run;
  PrintabilityReport check;  // of the output, at print size
  double mm_per_unit = 0;
  double total_seconds = 0;
  StylizeMeshOptions options;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("mm_per_unit", s.mm_per_unit);
    v("check", s.check);
    Report::run_fields(s.run, v);
    v("total_seconds", s.total_seconds, {.unit = "s"});
    v("options", s.options);
  }
};

// What the pipeline computed besides the mesh: for evaluation and previews.
struct StylizeMeshResult {
  TriMesh mesh;                        // colored (linear RGB), displaced, hair_mask kept
  std::vector<char> hair;              // #V: the hair region used
  VertexViews views;                   // stage 1
  std::vector<Eigen::Vector3f> plain;  // #V: linear RGB of the plain initialization (low + high)
  std::vector<VertexTensor> tensors;   // #V: the last combined view tensor
  StylizeMeshReport report;
};

// The photos are RGB as stored (sRGB-encoded values in [0, 1], as
// io::read_image gives an 8-bit PNG); masks: empty, or one per camera, each
// empty (no mask) or 1 channel of the camera's size.
// Throws InvalidArgument: bad options, no cameras, image/mask counts or
// sizes that do not match the cameras, NaN pixels; InvalidData: a proxy that
// is not closed and 2-manifold (naming the defect counts), without faces,
// that no view sees at all, or whose hair no view sees.
StylizeMeshResult stylize_mesh(const TriMesh& proxy, std::span<const Camera> cameras,
                               std::span<const Image> images, std::span<const Image> masks = {},
                               const StylizeMeshOptions& options = {});

}  // namespace hairfab
