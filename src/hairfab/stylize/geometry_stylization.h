// Geometry stylization: stage 8 of `hairfab stylize` (Echevarria et al. 2014
// section 7, eq. 9 and the wisp profiles of Fig. 11). The stylized
// high-frequency intensity becomes a displacement of the proxy along its
// normals, and the displaced mesh is kept printable.
//
// 1. Eq. 9, d(x) = phi Phi(v(x)). v is the stylized high-band intensity
//    V_high "defined in the range [-1, 1]": ours, V_high / s clamped to
//    [-1, 1], s the value_percentile-th percentile (99th) of |V_high| over
//    the active vertices (a robust maximum: one bright outlier does not
//    flatten every other wisp; the top 1 % saturate at |v| = 1). Phi is the
//    paper's gamma correction, sign-preserving: Phi(v) = sign(v) |v|^gamma
//    (gamma < 1 lifts small offsets). phi is given in mm at print size
//    (phi_mm) and converted with mm_per_unit (mm per mesh unit), so the
//    relief is the same on the print whatever the proxy's unit.
// 2. Wisp profiles (Fig. 11). From each active vertex the surface is walked
//    straight (trace_on_surface, geometry/surface_trace.h) along +O_g and
//    -O_g (the tensor's sign-free gradient) in steps of the mean edge
//    length, sampling v barycentrically, until the relative change
//        |v(x) - v0| / max(|v0|, 0.1)
//    exceeds `discontinuity`: there is a wisp boundary (b1 on one side, b2
//    on the other). The crossing is located by linear interpolation of the
//    change inside the step that crosses it, refined by 5 bisections (a
//    boundary to ~1/32 of an edge). The 0.1 floor (ours): a vertex whose
//    offset is ~0 would otherwise see a "relative" boundary in every
//    speck of noise; its displacement is small anyway. The walk also ends
//    at the mesh's border (or a non-manifold edge: the wisp is cut there)
//    and at max_wisp_half_width_px pixels, converted to mesh units by the
//    vertex's pixel_size (VertexViews::pixel_size: mesh units per pixel of
//    the best view, section 8's re-projection of pixel parameters), and at
//    1000 steps at most (ours: bounds the work where pixels are far larger
//    than edges). The relative position x = b1 / (b1 + b2) in [0, 1] (0.5
//    when both are 0)
//    gives the window w(x): box 1 (the shock filter's flat wisps, Fig. 11
//    c), sine sin(pi x) (Fig. 11 b), curve: the user's samples at evenly
//    spaced x in [0, 1], piecewise linear (Fig. 11 d). d *= w(x).
//    Inactive vertices get d = 0. A vertex with an unknown tensor
//    (VertexTensor::known() false), pixel_size <= 0 (unseen: no pixel
//    scale) or no face keeps eq. 9 alone (w = 1, no profile): the offset
//    is still the stylized intensity; only its modulation is missing.
//    The paper's optional smoothing of the modulated displacements along
//    the tangents (LIC, section 6) is not done here: the caller may run
//    the mesh LIC on the result.
// 3. Displacement along the normals, kept printable. p' = p + d n (unit
//    mesh.normals; computed when absent). The topology does not change, so
//    a closed 2-manifold stays one, but a displacement can push surfaces
//    through each other (a thin lock, the two sides of a fold) or collapse
//    faces. The input proxy is assumed free of self-intersections (checked
//    once: InvalidData otherwise; degenerate input faces are tolerated and
//    left out). First (ours) every vertex is limited to 0.45 of the free
//    distance along its displacement (an Embree ray along sign(d) n to the
//    next surface, spatial/ray_caster.h): two facing sides moving towards
//    each other can then not pass through each other, which the tests
//    below cannot always see (both sides of a thin shell pushed past each
//    other make an inverted shell with no intersecting pair). Then, per
//    round: the faces of the displaced mesh that intersect another
//    (geometry/self_intersections.h), became degenerate
//    (geometry/printability.h's degenerate_faces, which check_printability
//    uses) or turned over (normal against the input face's: a fold) mark
//    their vertices and the vertices'
//    one-ring (ours: a halved island next to a full-height neighbour
//    would just move the fold); the marked vertices' displacements are
//    halved and the test repeats, up to max_limit_rounds halvings. Faces
//    still offending after that get the marked vertices' displacement set
//    to 0, repeated until the mesh is clean: a face all of whose vertices
//    are back at their original positions is an input face, so every pass
//    zeroes at least one more vertex and the loop ends with no
//    intersection (at worst with the input mesh). The result is free of
//    self-intersections and of new degenerate faces.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/stylize/vertex_tensor.h"
#include "hairfab/util/fields.h"

namespace hairfab {

enum class WispProfile { kBox, kSine, kCurve };

template <>
struct EnumNames<WispProfile> {
  static constexpr std::array<std::pair<WispProfile, std::string_view>, 3> kNames{
      {{WispProfile::kBox, "box"}, {WispProfile::kSine, "sine"}, {WispProfile::kCurve, "curve"}}};
};

// "box", "sine" or "curve" (whose samples come from a file: read_wisp_profile).
// Throws InvalidArgument("wisp_profile", ...) for any other name.
WispProfile wisp_profile_from_name(std::string_view name);

struct GeometryStylizeOptions {
  double phi_mm = 4.0;  // eq. 9's strength, mm at print size
  double gamma = 0.6;   // Phi(v) = sign(v) |v|^gamma
  WispProfile profile = WispProfile::kBox;
  // The user profile (profile == kCurve): values at x = i / (n - 1),
  // i = 0..n-1, piecewise linear; n in [2, 100000], each finite in [0, 1].
  // Not a declared field (a list): read_wisp_profile fills it from a file.
  std::vector<float> curve;
  double discontinuity = 0.5;            // relative change that marks b1, b2
  double max_wisp_half_width_px = 20.0;  // how far the boundary search walks
  double value_percentile = 99.0;        // |V_high| percentile that maps to |v| = 1
  int max_limit_rounds = 6;              // halvings before offending vertices are zeroed

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("phi_mm", s.phi_mm,
      {.min = 0, .max = 100, .unit = "mm", .help = "strength of the shape stylization: |d| at |v| = 1, at print size",
       .ref = "Echevarria et al. 2014 eq. 9: phi = 3 to 6 (in the paper's units; here mm at print size)",
       .flag = "phi"});
    v("gamma", s.gamma,
      {.min = 0.05, .max = 5, .help = "tone mapping Phi(v) = sign(v) |v|^gamma (< 1 lifts small offsets)",
       .ref = "Echevarria et al. 2014 eq. 9: gamma = 0.5 to 0.7", .flag = "gamma"});
    v("profile", s.profile,
      {.help = "wisp profile across a wisp: box (flat), sine, or curve (samples from a file)",
       .ref = "Echevarria et al. 2014 sec. 7, Fig. 11"});
    v("discontinuity", s.discontinuity,
      {.min = 0, .max = 100, .min_exclusive = true,
       .help = "relative change |v - v0| / max(|v0|, 0.1) that marks a wisp boundary along the gradient",
       .ref = "ours: the paper checks \"the relative change in intensity\" without a value"});
    v("max_wisp_half_width_px", s.max_wisp_half_width_px,
      {.min = 0, .max = 1000, .min_exclusive = true, .unit = "px",
       .help = "farthest the wisp boundary search walks each way (pixels of the best view)",
       .ref = "ours: a few times the shock filter's r = 3 px (sec. 6.1), whose ruptures bound the wisps"});
    v("value_percentile", s.value_percentile,
      {.min = 0, .max = 100, .min_exclusive = true,
       .help = "percentile of |V_high| over active vertices that maps to |v| = 1 (a robust maximum)",
       .ref = "ours: the paper has v in [-1, 1] without saying how"});
    v("max_limit_rounds", s.max_limit_rounds,
      {.min = 0, .max = 30,
       .help = "halvings of offending vertices' displacements before they are set to 0",
       .ref = "ours: keeps the displaced mesh free of self-intersections"});
  }
  // Declared ranges, and for profile == kCurve the samples (count and
  // values). Throws InvalidArgument naming the field.
  void validate(const std::string& path = "geometry_stylize") const;
};

// The profile window w(x), x in [0, 1] (clamped): box 1, sine sin(pi x),
// curve the piecewise-linear samples. options must be valid.
float wisp_profile_value(const GeometryStylizeOptions& options, float x);

// Eq. 9 with the wisp profiles: the displacement (mesh units, along the
// outward normal) of every vertex.
//   value_offsets  #V stylized high-band intensities V_high (finite)
//   tensors        #V orientation tensors (their gradient O_g is walked)
//   pixel_size     #V mesh units per pixel (VertexViews::pixel_size; <= 0: no profile)
//   active         #V flags: 0 = not hair / not stylized, d = 0
//   mm_per_unit    mm per mesh unit at print size (> 0)
// Parallel over vertices. Throws InvalidArgument: a size mismatch, a
// non-finite value or pixel size, mm_per_unit not > 0 or not finite, bad
// options; InvalidData: an invalid mesh, topology not built from it.
std::vector<float> wisp_displacements(const TriMesh& mesh, const MeshTopology& topology,
                                      const std::vector<float>& value_offsets,
                                      const std::vector<VertexTensor>& tensors,
                                      const std::vector<float>& pixel_size, const std::vector<char>& active,
                                      double mm_per_unit, const GeometryStylizeOptions& options);

struct DisplacementResult {
  TriMesh mesh;                      // displaced (normals recomputed); other attributes kept
  std::vector<float> displacements;  // #V applied (after limiting), mesh units
  std::size_t limited_vertices = 0;  // vertices whose displacement was reduced (halved or zeroed)
  std::size_t zeroed_vertices = 0;   // of those, set to 0 after the last round
  std::size_t gap_limited_vertices = 0;  // of those, limited to 0.45 of the free distance along d n
  double max_displacement = 0;       // max |applied d|, mesh units
  double mean_abs_displacement = 0;  // mean |applied d| over all vertices
  int rounds = 0;                    // halving rounds done (0: the full displacement was clean)
  int zero_passes = 0;               // zeroing passes after the halvings
};

// Displaces every vertex by displacements[v] mesh.normals[v] and limits the
// displacement where the mesh would self-intersect or get degenerate faces
// (header comment, step 3) and, with min_wall > 0 (mesh units), where a
// wall gets thinner than min_wall (thin_faces; walls thin in the input do
// not count). Throws InvalidArgument: size mismatch, a non-finite
// displacement, bad options (only max_limit_rounds matters); InvalidData: an
// invalid mesh, non-finite normals, or an input mesh that already
// self-intersects.
DisplacementResult displace_along_normals(const TriMesh& mesh, const std::vector<float>& displacements,
                                          const GeometryStylizeOptions& options = {}, double min_wall = 0.0);

// Faces thinner than min_wall (mesh units), measured as
// check_printability measures wall thickness: one inward ray from the
// face's centroid (skipping the face itself), whose first hit is the
// opposite wall. Deep, narrow wisps (stripes that converge, e.g. at a
// crown) become fins a print cannot hold; displace_along_normals lowers the
// displacement of these faces' vertices until they are thick enough.
// Throws InvalidData for an invalid mesh or one without faces.
std::vector<char> thin_faces(const TriMesh& mesh, double min_wall);

// The user wisp profile from a text file: numbers separated by whitespace or
// newlines, '#' starts a comment to the end of the line. The values are the
// profile at evenly spaced x in [0, 1] (first at x = 0, last at x = 1),
// each finite in [0, 1] (so |d| <= phi still holds), at least 2 and at most
// 100000. Throws IoError naming the file (and the line): missing or
// unreadable file, a token that is not a number, a value out of [0, 1],
// too few or too many values.
std::vector<float> read_wisp_profile(const std::filesystem::path& path);
// The same on text already in memory; `source` names it in errors.
std::vector<float> parse_wisp_profile(std::string_view text, const std::string& source);

}  // namespace hairfab
