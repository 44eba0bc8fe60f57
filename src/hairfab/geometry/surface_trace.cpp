// Surface tracing (Echevarria et al. 2014 section 6.2, Fig. 8); see
// surface_trace.h for what is implemented and the choices made.
//
// Inside a face the walk is linear in barycentric coordinates: with the
// gradients g_i of the barycentric functions (g_i = n x e_i / |n|^2, e_i the
// edge opposite corner i, counter-clockwise), a unit step along d changes b_i
// by g_i . d, so the exit edge is the first b_i to reach 0 (Fig. 8 (b)'s x_e)
// and no projection back onto the surface is ever needed (Fig. 8 (a)).
#include "hairfab/geometry/surface_trace.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

using Vec3d = Eigen::Vector3d;

// Barycentric coordinates this close to 0 put the point on a vertex (two
// zeros) or an edge; see "through a vertex" in the header.
constexpr double kSnap = 1e-7;
// A face whose doubled area is below this fraction of its longest squared
// edge has no usable plane.
constexpr double kDegenerate = 1e-10;

struct FaceGeometry {
  std::array<Vec3d, 3> p;
  Vec3d n = Vec3d::Zero();  // unnormalised normal (twice the area)
  bool degenerate = true;
};

FaceGeometry face_geometry(const TriMesh& mesh, std::uint32_t f) {
  FaceGeometry g;
  for (int i = 0; i < 3; ++i) g.p[i] = mesh.positions[mesh.faces[f][i]].cast<double>();
  g.n = (g.p[1] - g.p[0]).cross(g.p[2] - g.p[0]);
  const double l2 = std::max({(g.p[1] - g.p[0]).squaredNorm(), (g.p[2] - g.p[1]).squaredNorm(),
                              (g.p[0] - g.p[2]).squaredNorm()});
  g.degenerate = !(g.n.norm() > kDegenerate * l2);
  return g;
}

// Gradient of barycentric coordinate i (points from the opposite edge to corner i).
Vec3d bary_gradient(const FaceGeometry& g, int i) {
  return g.n.cross(g.p[(i + 2) % 3] - g.p[(i + 1) % 3]) / g.n.squaredNorm();
}

// Clamps tiny negatives (rounding) and renormalises to sum 1.
void clean_bary(std::array<double, 3>& b) {
  double sum = 0;
  for (double& x : b) {
    x = std::max(x, 0.0);
    sum += x;
  }
  if (sum > 0)
    for (double& x : b) x /= sum;
  else
    b = {1.0, 0.0, 0.0};
}

void check_face(const TriMesh& mesh, std::uint32_t face, const char* what) {
  if (face >= mesh.num_faces())
    throw InvalidArgument(what, "face " + std::to_string(face) + " is out of range (mesh has " +
                                    std::to_string(mesh.num_faces()) + " faces)");
}

// Validated start coordinates, cleaned to sum 1.
std::array<double, 3> start_bary(const TriMesh& mesh, const SurfacePoint& sp) {
  check_face(mesh, sp.face, "start");
  std::array<double, 3> b{};
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    b[i] = sp.bary[i];
    if (!std::isfinite(b[i]) || b[i] < -1e-5)
      throw InvalidArgument("start", "barycentric coordinate " + std::to_string(i) + " of face " +
                                         std::to_string(sp.face) + " is " + std::to_string(b[i]) +
                                         " (must be finite and >= 0)");
    sum += b[i];
  }
  if (std::abs(sum - 1.0) > 1e-3)
    throw InvalidArgument("start", "barycentric coordinates sum to " + std::to_string(sum) + ", not 1");
  clean_bary(b);
  return b;
}

Vec3d unit_normal(const TriMesh& mesh, std::uint32_t f) { return face_geometry(mesh, f).n.normalized(); }

// The face across half-edge h and its local index of the corner opposite the
// shared edge, or the reason the walk cannot cross.
struct Across {
  std::uint32_t face = MeshTopology::kInvalid;
  int k = 0;  // local index of oh in the face: faces[face][k] -> faces[face][k+1]
  StopReason stop = StopReason::kDistance;
};

Across across(const MeshTopology& topology, std::uint32_t h) {
  const std::uint32_t oh = topology.opposite(h);
  if (oh == MeshTopology::kInvalid)
    return {MeshTopology::kInvalid, 0,
            topology.edge_face_count(topology.edge(h)) == 1 ? StopReason::kBoundary
                                                            : StopReason::kNonManifoldEdge};
  return {oh / 3, int(oh % 3), StopReason::kDistance};
}

}  // namespace

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::kDistance: return "distance";
    case StopReason::kBoundary: return "boundary";
    case StopReason::kNonManifoldEdge: return "non_manifold_edge";
    case StopReason::kDegenerateFace: return "degenerate_face";
    case StopReason::kCrossingBudget: return "crossing_budget";
    case StopReason::kFieldVanishes: return "field_vanishes";
  }
  return "unknown";
}

Vec3f position(const TriMesh& mesh, const SurfacePoint& sp) {
  check_face(mesh, sp.face, "surface point");
  const Face& t = mesh.faces[sp.face];
  return sp.bary[0] * mesh.positions[t[0]] + sp.bary[1] * mesh.positions[t[1]] +
         sp.bary[2] * mesh.positions[t[2]];
}

SurfacePoint vertex_surface_point(const TriMesh& mesh, const MeshTopology& topology, std::uint32_t v) {
  if (v >= mesh.num_vertices())
    throw InvalidArgument("vertex", std::to_string(v) + " is out of range (mesh has " +
                                        std::to_string(mesh.num_vertices()) + " vertices)");
  if (topology.num_vertices() != mesh.num_vertices() || topology.num_faces() != mesh.num_faces())
    throw InvalidData("vertex_surface_point: the topology was not built from this mesh");
  const std::vector<std::uint32_t> faces = topology.vertex_faces(v);
  if (faces.empty()) throw InvalidData("vertex_surface_point: vertex " + std::to_string(v) + " is used by no face");
  SurfacePoint sp;
  sp.face = faces.front();
  sp.bary = Vec3f::Zero();
  for (int i = 0; i < 3; ++i)
    if (mesh.faces[sp.face][i] == v) sp.bary[i] = 1.f;
  return sp;
}

std::vector<float> interpolate(const TriMesh& mesh, const SurfacePoint& sp, const std::vector<float>& values,
                               std::size_t channels) {
  check_face(mesh, sp.face, "surface point");
  if (channels == 0 || values.size() != channels * mesh.num_vertices())
    throw InvalidArgument("values", "has " + std::to_string(values.size()) + " floats, expected " +
                                        std::to_string(channels) + " channels x " +
                                        std::to_string(mesh.num_vertices()) + " vertices");
  std::vector<float> out(channels, 0.f);
  for (int i = 0; i < 3; ++i) {
    const std::size_t v = mesh.faces[sp.face][i];
    for (std::size_t c = 0; c < channels; ++c) out[c] += sp.bary[i] * values[v * channels + c];
  }
  return out;
}

Vec3f interpolate(const TriMesh& mesh, const SurfacePoint& sp, const std::vector<Vec3f>& values) {
  check_face(mesh, sp.face, "surface point");
  if (values.size() != mesh.num_vertices())
    throw InvalidArgument("values", "has " + std::to_string(values.size()) + " vectors, expected " +
                                        std::to_string(mesh.num_vertices()) + " (one per vertex)");
  const Face& t = mesh.faces[sp.face];
  return sp.bary[0] * values[t[0]] + sp.bary[1] * values[t[1]] + sp.bary[2] * values[t[2]];
}

double mean_edge_length(const TriMesh& mesh) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * mesh.num_faces());
  for (const Face& t : mesh.faces)
    for (int k = 0; k < 3; ++k) edges.push_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty()) return 0.0;
  double sum = 0;
  for (const auto& [a, b] : edges)
    sum += (mesh.positions[a].cast<double>() - mesh.positions[b].cast<double>()).norm();
  return sum / double(edges.size());
}

SurfaceStep trace_on_surface(const TriMesh& mesh, const MeshTopology& topology, const SurfacePoint& start,
                             const Vec3f& direction, float distance) {
  if (topology.num_faces() != mesh.num_faces() || topology.num_vertices() != mesh.num_vertices())
    throw InvalidData("trace_on_surface: the topology was not built from this mesh");
  std::array<double, 3> b = start_bary(mesh, start);
  if (!direction.allFinite() || !(direction.norm() > 0.f))
    throw InvalidArgument("direction", "must be finite and non-zero");
  if (!std::isfinite(distance) || distance < 0.f)
    throw InvalidArgument("distance", "must be finite and >= 0, got " + std::to_string(distance));
  std::uint32_t f = start.face;
  FaceGeometry g = face_geometry(mesh, f);
  if (g.degenerate)
    throw InvalidData("trace_on_surface: start face " + std::to_string(f) + " is degenerate (no plane)");
  // The direction projected onto the start face's plane (Fig. 8 (a)'s t).
  Vec3d d = direction.cast<double>().normalized();
  const Vec3d n0 = g.n.normalized();
  d -= d.dot(n0) * n0;
  if (!(d.norm() > 1e-6))
    throw InvalidArgument("direction", "is normal to start face " + std::to_string(f) + " (no tangent part)");
  d.normalize();

  const std::uint64_t budget = 4 * std::uint64_t(mesh.num_faces()) + 64;
  double travelled = 0, remaining = distance;
  int entry = -1;  // local corner opposite the edge we entered through (never an exit)
  SurfaceStep out;
  auto finish = [&](StopReason why) {
    out.end.face = f;
    clean_bary(b);
    out.end.bary = Vec3f(float(b[0]), float(b[1]), float(b[2]));
    out.direction = d.cast<float>();
    out.travelled = why == StopReason::kDistance ? distance : float(travelled);
    out.stop = why;
    return out;
  };
  if (distance == 0.f) return finish(StopReason::kDistance);

  for (;;) {
    std::array<double, 3> db{};
    for (int i = 0; i < 3; ++i) db[i] = bary_gradient(g, i).dot(d);
    // Exit edge: the first coordinate to reach zero; at a tie (a vertex)
    // the one falling fastest. The entry edge is excluded so that rounding
    // cannot bounce the walk back across it; it is the fallback only.
    auto pick = [&](bool allow_entry) {
      int best = -1;
      double best_s = std::numeric_limits<double>::infinity();
      for (int i = 0; i < 3; ++i) {
        if ((i == entry && !allow_entry) || !(db[i] < 0)) continue;
        const double s = std::max(b[i], 0.0) / -db[i];
        if (s < best_s || (best >= 0 && s == best_s && db[i] < db[best])) best = i, best_s = s;
      }
      return std::pair{best, best_s};
    };
    auto [i, s] = pick(false);
    if (i < 0) {
      const auto fallback = pick(true);
      i = fallback.first;
      s = fallback.second;
    }
    if (i < 0) return finish(StopReason::kDegenerateFace);  // d has no in-plane part: unreachable for valid faces
    if (s >= remaining) {
      for (int j = 0; j < 3; ++j) b[j] += remaining * db[j];
      travelled = distance;
      return finish(StopReason::kDistance);
    }
    // Move to x_e on edge i (Fig. 8 (b)) and subtract the length travelled.
    for (int j = 0; j < 3; ++j) b[j] += s * db[j];
    b[i] = 0;
    clean_bary(b);
    for (int j = 0; j < 3; ++j)
      if (j != i && b[j] < kSnap) b[j] = 0;  // through a vertex: snap onto it
    clean_bary(b);
    travelled += s;
    remaining -= s;

    // Cross edge i: half-edge faces[f][i+1] -> faces[f][i+2].
    if (out.crossings >= budget) return finish(StopReason::kCrossingBudget);
    const std::uint32_t h = 3 * f + std::uint32_t((i + 1) % 3);
    const Across next = across(topology, h);
    if (next.face == MeshTopology::kInvalid) return finish(next.stop);
    const FaceGeometry gn = face_geometry(mesh, next.face);
    if (gn.degenerate) return finish(StopReason::kDegenerateFace);
    // Unfold: rotate d about the shared edge A-B so that its component along
    // the edge is kept and its component out of f becomes one into the next
    // face (the angle to the edge is preserved).
    const Vec3d A = g.p[(i + 1) % 3], B = g.p[(i + 2) % 3];
    const Vec3d e = (B - A).normalized();
    auto perp = [&](const Vec3d& v) {
      const Vec3d w = v - v.dot(e) * e;
      return Vec3d(w.normalized());
    };
    const int k = next.k, opp = (k + 2) % 3;  // faces[next][k] = B, faces[next][k+1] = A
    const Vec3d out_of_f = perp(A - g.p[i]);
    const Vec3d into_next = perp(gn.p[opp] - A);
    Vec3d dn = d.dot(e) * e + d.dot(out_of_f) * into_next;
    const Vec3d nn = gn.n.normalized();
    dn -= dn.dot(nn) * nn;
    if (!(dn.norm() > 0)) return finish(StopReason::kDegenerateFace);
    std::array<double, 3> bn{};
    bn[k] = b[(i + 2) % 3];
    bn[(k + 1) % 3] = b[(i + 1) % 3];
    bn[opp] = 0;
    f = next.face;
    g = gn;
    b = bn;
    d = dn.normalized();
    entry = opp;
    ++out.crossings;
  }
}

void FieldTraceOptions::validate(const std::string& path) const { validate_fields(*this, path); }

FieldTrace trace_along_field(const TriMesh& mesh, const MeshTopology& topology, const SurfacePoint& start,
                             const std::vector<Vec3f>& field, const FieldTraceOptions& options, int sign) {
  options.validate();
  if (field.size() != mesh.num_vertices())
    throw InvalidArgument("field", "has " + std::to_string(field.size()) + " vectors, expected " +
                                       std::to_string(mesh.num_vertices()) + " (one per vertex)");
  if (sign != 1 && sign != -1) throw InvalidArgument("sign", "must be +1 or -1, got " + std::to_string(sign));
  start_bary(mesh, start);
  const double h = options.step > 0 ? options.step : mean_edge_length(mesh);

  // The line field at sp, each vertex vector flipped to agree with ref
  // (sign-free field), interpolated barycentrically and projected onto the
  // face plane; unit, or zero where it vanishes there.
  auto field_at = [&](const SurfacePoint& sp, const Vec3d& ref) {
    const Face& t = mesh.faces[sp.face];
    Vec3d v = Vec3d::Zero();
    double scale = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec3f& fi = field[t[i]];
      if (!fi.allFinite())
        throw InvalidData("trace_along_field: field vector at vertex " + std::to_string(t[i]) + " is not finite");
      const Vec3d fd = fi.cast<double>();
      v += double(sp.bary[i]) * (fd.dot(ref) < 0 ? -fd : fd);
      scale = std::max(scale, fd.norm());
    }
    const Vec3d n = unit_normal(mesh, sp.face);
    v -= v.dot(n) * n;
    return v.norm() > 1e-6 * scale ? Vec3d(v.normalized()) : Vec3d(Vec3d::Zero());
  };

  FieldTrace out;
  SurfacePoint x = start;
  {
    const std::array<double, 3> b = start_bary(mesh, start);
    x.bary = Vec3f(float(b[0]), float(b[1]), float(b[2]));
  }
  out.points.push_back(x);
  out.distances.push_back(0.f);
  if (!(h > 0)) return out;  // a mesh whose edges all have zero length
  const int heaviest = int(std::max_element(x.bary.data(), x.bary.data() + 3) - x.bary.data());
  Vec3d ref = double(sign) * field[mesh.faces[x.face][heaviest]].cast<double>();
  double d_k = 0;
  for (int k = 1; k <= options.num_steps; ++k) {
    // RK2 (midpoint): t1 at x_k, half a step, t2 at the midpoint carried
    // back to x_k by unfolding, then the full step from x_k along it.
    const Vec3d t1 = field_at(x, ref);
    if (t1.isZero()) {
      out.stop = StopReason::kFieldVanishes;
      return out;
    }
    const SurfaceStep half = trace_on_surface(mesh, topology, x, t1.cast<float>(), float(0.5 * h));
    if (half.stop != StopReason::kDistance) {
      out.stop = half.stop;
      return out;
    }
    const Vec3d dm = half.direction.cast<double>();
    const Vec3d t2 = field_at(half.end, dm);
    if (t2.isZero()) {
      out.stop = StopReason::kFieldVanishes;
      return out;
    }
    // Parallel transport along the developed half step: the angle between
    // t2 and the path at the midpoint is the angle to t1 at x_k.
    const Vec3d nm = unit_normal(mesh, half.end.face), n0 = unit_normal(mesh, x.face);
    const double c = t2.dot(dm), s = nm.cross(dm).dot(t2);
    const Vec3d t2_at_x = c * t1 + s * n0.cross(t1);
    const SurfaceStep full = trace_on_surface(mesh, topology, x, t2_at_x.cast<float>(), float(h));
    if (full.stop != StopReason::kDistance) {
      out.stop = full.stop;
      return out;
    }
    x = full.end;
    ref = full.direction.cast<double>();
    d_k += full.travelled;
    out.points.push_back(x);
    out.distances.push_back(float(d_k));
  }
  return out;
}

}  // namespace hairfab
