// Surface tracing on triangle meshes: walking a straight (unfolded) path of
// given arc length across faces, and following a per-vertex line field with
// second-order Runge-Kutta. This is the look-up that the mesh side of
// Echevarria et al. 2014 ("Capturing and stylizing hair for 3D fabrication",
// ACM TOG 33(4)) needs in section 6.2 and Fig. 8: "look up the color value
// along a direction t at a geodesic distance delta from the current vertex x
// on the mesh".
//
// Fig. 8 (a): x'_k = x + delta t may leave the surface and is projected back;
// Fig. 8 (b): when delta exceeds the local tessellation, the step restarts
// from the point x_e where the path leaves the one-ring, with
// ||x_e - x|| subtracted, "rolling down the original vector delta t onto the
// mesh"; the value at x_k is then interpolated barycentrically.
//
// What we chose where the paper is vague:
// - The roll-down is done one triangle at a time (the current face's edge
//   instead of the one-ring's): inside a face the path is exactly straight,
//   and at an edge the remaining direction is unfolded into the next face by
//   a rotation about the shared edge, which keeps its angle to the edge (the
//   path is a straight line in the development of the faces it crosses). No
//   projection is needed, so x_k is on the surface by construction; on a flat
//   mesh the end point is exactly x + delta t. The one-ring edge x_e of
//   Fig. 8 (b) is one of these face edges.
// - A path that runs exactly through a vertex (within 1e-7 in barycentric
//   coordinates) is snapped onto the vertex and continued by zero-length
//   crossings around the vertex's fan, each one unfolding about a fan edge,
//   until the face whose corner contains the direction is reached. On a flat
//   vertex that is the straight continuation; on a cone or saddle vertex the
//   continuation is not unique (Polthier & Schmies 1998 "straightest
//   geodesics" would split the angle evenly); we keep the angle to the last
//   edge crossed.
// - A path stops at a boundary edge, at a non-manifold edge (more than two
//   faces, or two faces of opposite orientation: MeshTopology gives them no
//   opposite half-edge), and in front of a degenerate face (no plane to
//   unfold into); the end point is then on that edge and `travelled` is
//   shorter than asked.
// - Crossings are bounded by 4 #F + 64 (a straight path crossing every face
//   several times); a trace that exhausts that budget stops with
//   StopReason::kCrossingBudget rather than hanging.
// - Field following (the x_k^+- of eq. 4): the midpoint rule (RK2, which the
//   paper found best in section 6.1) on the surface. The field is a line
//   field (sign-free): each vertex vector is flipped to agree with the
//   previous step's direction before barycentric interpolation. The midpoint
//   tangent is carried back to x_k by unfolding (parallel transport along the
//   traced half step: its angle to the path is kept), then the full step is
//   traced from x_k. The default step is the mean edge length (section 6.2:
//   "a global delta that corresponds to the average edge length").
//
// Computation is in double precision; lengths are in the mesh's unit.
// Every function is const on its inputs and thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// A point on a mesh: a face and barycentric coordinates (non-negative, sum 1)
// with respect to faces[face][0..2].
struct SurfacePoint {
  std::uint32_t face = 0;
  Vec3f bary = Vec3f(1.f, 0.f, 0.f);
};

// Why a trace ended.
enum class StopReason {
  kDistance,         // the full distance (or all steps) was travelled
  kBoundary,         // reached a boundary edge
  kNonManifoldEdge,  // reached an edge with > 2 faces or inconsistent orientation
  kDegenerateFace,   // the next face has no area (no plane to unfold into)
  kCrossingBudget,   // more than 4 #F + 64 edge crossings (see header comment)
  kFieldVanishes,    // trace_along_field: the interpolated field is ~0 in the face plane
};
const char* to_string(StopReason reason);

// 3D position of sp. Throws InvalidArgument when sp.face is out of range.
Vec3f position(const TriMesh& mesh, const SurfacePoint& sp);

// The SurfacePoint at vertex v (in the first face incident to v). Throws
// InvalidArgument when v is out of range and InvalidData when no face uses v.
SurfacePoint vertex_surface_point(const TriMesh& mesh, const MeshTopology& topology,
                                  std::uint32_t v);

// Barycentric interpolation of a per-vertex attribute at sp.
//   values  #V x channels floats, vertex-major (values[v * channels + c])
// Throws InvalidArgument on a size mismatch or a face out of range.
std::vector<float> interpolate(const TriMesh& mesh, const SurfacePoint& sp,
                               const std::vector<float>& values, std::size_t channels);
//   values  #V vectors (e.g. colors, normals)
Vec3f interpolate(const TriMesh& mesh, const SurfacePoint& sp, const std::vector<Vec3f>& values);

// Mean length of the mesh's undirected edges (each edge once); 0 for a mesh
// without faces. The default step of trace_along_field (section 6.2).
double mean_edge_length(const TriMesh& mesh);

struct SurfaceStep {
  SurfacePoint end;
  Vec3f direction = Vec3f::Zero();  // unit, in the end face's plane
  float travelled = 0.f;            // arc length walked (== distance unless stopped early)
  StopReason stop = StopReason::kDistance;
  std::uint32_t crossings = 0;  // edges crossed (zero-length crossings at vertices included)
};

// Walks `distance` (mesh units, >= 0) from `start` along `direction`
// projected onto the start face's plane, unfolding across edges (see header
// comment). topology must be MeshTopology(mesh).
// Throws InvalidArgument: start face out of range, barycentrics not finite,
// negative or not summing to 1 (to 1e-3), direction zero, non-finite or
// normal to the start face, distance negative or non-finite. Throws
// InvalidData: the start face is degenerate, topology does not match the mesh.
SurfaceStep trace_on_surface(const TriMesh& mesh, const MeshTopology& topology,
                             const SurfacePoint& start, const Vec3f& direction, float distance);

struct FieldTraceOptions {
  // Arc length per Runge-Kutta step, mesh units; 0 = mean_edge_length(mesh)
  // (computed per call: pass it explicitly when tracing from every vertex).
  double step = 0.0;
  int num_steps = 10;  // l of eq. 4 (the LIC caller sets it from sigma~_t)

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("step", s.step, {.min = 0, .help = "arc length per RK2 step in mesh units (0 = mean edge length)",
                       .ref = "Echevarria et al. 2014 sec. 6.2: delta = average edge length"});
    v("num_steps", s.num_steps, {.min = 0, .max = 100'000, .help = "number of RK2 steps (samples after x_0)",
                                 .ref = "Echevarria et al. 2014 eq. 4: l = ceil(2 sigma~_t)"});
  }
  void validate(const std::string& path = "field_trace") const;
};

struct FieldTrace {
  // points[k] = x_k, distances[k] = d_k (arc length from x_0); points[0] is
  // the start, d_0 = 0. At most num_steps + 1 entries: a step stopped early
  // (boundary, ...) is not recorded, so d_k = k step up to rounding.
  std::vector<SurfacePoint> points;
  std::vector<float> distances;
  StopReason stop = StopReason::kDistance;
};

// Follows the line field `field` (#V tangents, sign-free, need not be unit or
// exactly tangent: each is projected onto the face plane) from `start`, in
// the sense sign (+1 or -1) times the field at the start face's heaviest
// vertex, by RK2 (midpoint) steps. Throws InvalidArgument: field size is not
// #V, sign not +-1, bad options or start (as trace_on_surface); InvalidData:
// a non-finite field vector is met.
FieldTrace trace_along_field(const TriMesh& mesh, const MeshTopology& topology, const SurfacePoint& start,
                             const std::vector<Vec3f>& field, const FieldTraceOptions& options = {},
                             int sign = 1);

}  // namespace hairfab
