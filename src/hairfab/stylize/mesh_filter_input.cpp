// Validation and preparation shared by the mesh LIC and shock filter; see
// mesh_filter_input.h.
#include "hairfab/stylize/mesh_filter_input.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "hairfab/util/error.h"

namespace hairfab::detail {
namespace {

// As surface_trace's test: a face whose doubled area is below this fraction
// of its longest squared edge has no plane to walk in.
bool degenerate(const TriMesh& mesh, std::uint32_t f) {
  const Face& t = mesh.faces[f];
  const Eigen::Vector3d p0 = mesh.positions[t[0]].cast<double>(), p1 = mesh.positions[t[1]].cast<double>(),
                        p2 = mesh.positions[t[2]].cast<double>();
  const double l2 = std::max({(p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm()});
  return !((p1 - p0).cross(p2 - p0).norm() > 1e-10 * l2);
}

std::string count_message(std::size_t got, std::size_t expected, const char* unit) {
  return "has " + std::to_string(got) + " entries, expected " + std::to_string(expected) + " (" + unit + ")";
}

}  // namespace

PreparedMeshField prepare_mesh_field(const MeshFilterField& field, const std::vector<float>& values,
                                     std::size_t channels, const char* what) {
  const std::string w = what;
  const TriMesh& mesh = field.mesh;
  const std::size_t nv = mesh.num_vertices();
  if (field.topology.num_vertices() != nv || field.topology.num_faces() != mesh.num_faces())
    throw InvalidData(w + ": the topology was not built from this mesh");
  if (channels == 0) throw InvalidArgument(w + ".channels", "must be >= 1");
  if (values.size() != nv * channels)
    throw InvalidArgument(w + ".values", "has " + std::to_string(values.size()) + " floats, expected " +
                                             std::to_string(channels) + " channels x " + std::to_string(nv) +
                                             " vertices");
  if (field.tensors.size() != nv)
    throw InvalidArgument(w + ".tensors", count_message(field.tensors.size(), nv, "one per vertex"));
  if (field.pixel_size.size() != nv)
    throw InvalidArgument(w + ".pixel_size", count_message(field.pixel_size.size(), nv, "one per vertex"));
  if (field.active && field.active->size() != nv)
    throw InvalidArgument(w + ".active", count_message(field.active->size(), nv, "one per vertex"));
  if (!std::isfinite(field.step) || field.step < 0)
    throw InvalidArgument(w + ".step", "must be finite and >= 0 (0 = mean edge length), got " +
                                           std::to_string(field.step));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InvalidArgument(w + ".values", "vertex " + std::to_string(i / channels) + " channel " +
                                               std::to_string(i % channels) + " is not finite");
  for (std::size_t v = 0; v < nv; ++v) {
    const VertexTensor& t = field.tensors[v];
    if (!t.gradient.allFinite() || !t.tangent.allFinite() || !std::isfinite(t.gradient_magnitude) ||
        !std::isfinite(t.tangent_magnitude) || t.gradient_magnitude < 0 || t.tangent_magnitude < 0)
      throw InvalidArgument(w + ".tensors", "vertex " + std::to_string(v) +
                                                " has a non-finite direction or a negative or non-finite magnitude");
    if (!std::isfinite(field.pixel_size[v]) || field.pixel_size[v] < 0)
      throw InvalidArgument(w + ".pixel_size", "vertex " + std::to_string(v) + " is " +
                                                   std::to_string(field.pixel_size[v]) + " (must be finite, >= 0)");
  }

  PreparedMeshField p;
  p.active = field.active;
  p.step = field.step > 0 ? field.step : mean_edge_length(mesh);
  SurfacePoint none;
  none.face = MeshTopology::kInvalid;
  p.start.assign(nv, none);
  // The first non-degenerate face of each vertex, in one pass over the faces
  // (topology.vertex_faces would allocate per vertex).
  for (std::uint32_t f = 0; f < mesh.num_faces(); ++f) {
    bool checked = false, bad = false;
    for (int i = 0; i < 3; ++i) {
      SurfacePoint& s = p.start[mesh.faces[f][i]];
      if (s.face != MeshTopology::kInvalid) continue;
      if (!checked) bad = degenerate(mesh, f), checked = true;
      if (bad) break;
      s.face = f;
      s.bary = Vec3f::Zero();
      s.bary[i] = 1.f;
    }
  }
  return p;
}

bool filters_vertex(const MeshFilterField& field, const PreparedMeshField& prepared, std::size_t v) {
  return prepared.is_active(v) && field.tensors[v].known() && field.pixel_size[v] > 0 &&
         prepared.start[v].face != MeshTopology::kInvalid && prepared.step > 0;
}

bool reads_inactive(const MeshFilterField& field, const PreparedMeshField& prepared, const SurfacePoint& sp) {
  if (!prepared.active) return false;
  const Face& t = field.mesh.faces[sp.face];
  for (int i = 0; i < 3; ++i)
    if (sp.bary[i] > 1e-6f && !(*prepared.active)[t[i]]) return true;
  return false;
}

}  // namespace hairfab::detail
