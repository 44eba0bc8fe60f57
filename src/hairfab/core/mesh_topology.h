// MeshTopology: half-edge connectivity of a TriMesh, built on demand.
//
// Half-edge h = 3 f + k runs from faces[f][k] to faces[f][(k+1)%3]. The
// structure tolerates non-manifold input (it is what printability checks
// inspect): an undirected edge with more than two faces, or two faces with
// the same orientation, has no opposite half-edge and is reported.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "hairfab/core/trimesh.h"

namespace hairfab {

class MeshTopology {
 public:
  static constexpr std::uint32_t kInvalid = std::numeric_limits<std::uint32_t>::max();

  explicit MeshTopology(const TriMesh& mesh);

  std::size_t num_vertices() const { return num_vertices_; }
  std::size_t num_faces() const { return num_faces_; }
  std::size_t num_halfedges() const { return 3 * num_faces_; }
  // Undirected edges (distinct vertex pairs used by faces).
  std::size_t num_edges() const { return num_edges_; }

  std::uint32_t from_vertex(std::uint32_t h) const;
  std::uint32_t to_vertex(std::uint32_t h) const;
  std::uint32_t face(std::uint32_t h) const { return h / 3; }
  std::uint32_t next(std::uint32_t h) const { return h - h % 3 + (h % 3 + 1) % 3; }
  // Opposite half-edge, or kInvalid on a boundary or non-manifold edge.
  std::uint32_t opposite(std::uint32_t h) const { return opposite_[h]; }
  // Undirected edge index of half-edge h, in [0, num_edges()).
  std::uint32_t edge(std::uint32_t h) const { return edge_of_[h]; }
  // Number of faces incident to undirected edge e.
  std::uint32_t edge_face_count(std::uint32_t e) const { return edge_face_count_[e]; }

  // Vertices adjacent to v (sorted, unique). Isolated vertices have none.
  std::vector<std::uint32_t> vertex_neighbors(std::uint32_t v) const;
  // Faces incident to v.
  std::vector<std::uint32_t> vertex_faces(std::uint32_t v) const;

  // Boundary loops: each a cyclic list of vertices along half-edges with one
  // incident face. Empty for a closed mesh.
  std::vector<std::vector<std::uint32_t>> boundary_loops() const;

  // Edges with one incident face.
  std::size_t num_boundary_edges() const;
  // Edges with more than two incident faces.
  std::vector<std::uint32_t> non_manifold_edges() const;
  // Vertices whose incident faces do not form a single fan (bow-tie vertices).
  std::vector<std::uint32_t> non_manifold_vertices() const;
  // Edges shared by two faces that traverse it in the same direction.
  std::size_t num_inconsistently_oriented_edges() const;
  // Vertices used by no face.
  std::size_t num_isolated_vertices() const;

  bool is_closed() const { return num_boundary_edges() == 0; }
  bool is_edge_manifold() const { return non_manifold_edges().empty(); }
  bool is_vertex_manifold() const { return non_manifold_vertices().empty(); }
  bool is_oriented() const { return num_inconsistently_oriented_edges() == 0; }
  // Closed, edge- and vertex-manifold, consistently oriented.
  bool is_closed_2_manifold() const {
    return is_closed() && is_edge_manifold() && is_vertex_manifold() && is_oriented();
  }

  // Connected components over faces sharing an edge: face -> component id.
  std::vector<std::uint32_t> face_components(std::size_t* num_components = nullptr) const;
  // Euler characteristic V - E + F over vertices used by faces.
  long euler_characteristic() const;

 private:
  std::size_t num_vertices_ = 0, num_faces_ = 0, num_edges_ = 0;
  std::vector<std::uint32_t> face_vertices_;  // 3 * F, flattened faces
  std::vector<std::uint32_t> opposite_;       // 3 * F
  std::vector<std::uint32_t> edge_of_;        // 3 * F
  std::vector<std::uint32_t> edge_face_count_;
  std::vector<std::uint32_t> edge_same_direction_;  // pairs traversed the same way
  std::vector<std::uint32_t> vertex_face_offsets_, vertex_face_list_;  // CSR vertex -> faces
};

}  // namespace hairfab
