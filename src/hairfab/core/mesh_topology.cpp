// MeshTopology construction and queries.
//
// Build: every half-edge gets the key (min vertex, max vertex); sorting the
// 3F keys groups the half-edges of each undirected edge together (O(F log F),
// no per-vertex maps). A group of exactly two half-edges that run in opposite
// directions is a manifold, consistently oriented edge and the two become
// opposites; two running the same way are an orientation flip; a group of
// three or more is a non-manifold edge. Vertex -> face incidence is a CSR
// array filled by counting sort (O(V + F)).
//
// Degenerate faces (a repeated vertex) are kept as they are: they are what a
// printability check wants to see, and every query stays well defined.
#include "hairfab/core/mesh_topology.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>

#include "hairfab/util/check.h"
#include "hairfab/util/disjoint_sets.h"
#include "hairfab/util/error.h"

namespace hairfab {

MeshTopology::MeshTopology(const TriMesh& mesh)
    : num_vertices_(mesh.positions.size()), num_faces_(mesh.faces.size()) {
  // Half-edge ids are 32-bit with kInvalid reserved.
  if (num_faces_ > (std::size_t(kInvalid) - 1) / 3)
    throw InvalidData("mesh topology: " + std::to_string(num_faces_) +
                      " faces exceed the 32-bit half-edge index range");
  if (num_vertices_ >= kInvalid)
    throw InvalidData("mesh topology: " + std::to_string(num_vertices_) +
                      " vertices exceed the 32-bit index range");

  const std::size_t nh = 3 * num_faces_;
  face_vertices_.resize(nh);
  for (std::size_t f = 0; f < num_faces_; ++f) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t v = mesh.faces[f][k];
      if (v >= num_vertices_)
        throw InvalidData("mesh topology: face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(v) + " of " + std::to_string(num_vertices_));
      face_vertices_[3 * f + k] = v;
    }
  }

  // Group half-edges by undirected edge.
  struct Key {
    std::uint64_t key;
    std::uint32_t h;
  };
  std::vector<Key> keys(nh);
  for (std::uint32_t h = 0; h < nh; ++h) {
    std::uint64_t a = from_vertex(h), b = to_vertex(h);
    keys[h] = {std::min(a, b) << 32 | std::max(a, b), h};
  }
  std::sort(keys.begin(), keys.end(),
            [](const Key& x, const Key& y) { return x.key != y.key ? x.key < y.key : x.h < y.h; });

  opposite_.assign(nh, kInvalid);
  edge_of_.assign(nh, kInvalid);
  edge_face_count_.clear();
  edge_same_direction_.clear();
  for (std::size_t i = 0; i < nh;) {
    std::size_t j = i + 1;
    while (j < nh && keys[j].key == keys[i].key) ++j;
    const auto e = static_cast<std::uint32_t>(edge_face_count_.size());
    for (std::size_t k = i; k < j; ++k) edge_of_[keys[k].h] = e;
    edge_face_count_.push_back(static_cast<std::uint32_t>(j - i));
    std::uint32_t same = 0;
    if (j - i == 2) {
      std::uint32_t h1 = keys[i].h, h2 = keys[i + 1].h;
      if (from_vertex(h1) != from_vertex(h2)) {
        opposite_[h1] = h2;
        opposite_[h2] = h1;
      } else {
        same = 1;
      }
    }
    edge_same_direction_.push_back(same);
    i = j;
  }
  num_edges_ = edge_face_count_.size();

  // Vertex -> faces, each face listed once per distinct vertex it uses.
  vertex_face_offsets_.assign(num_vertices_ + 1, 0);
  auto for_each_distinct_corner = [&](auto&& fn) {
    for (std::uint32_t f = 0; f < num_faces_; ++f) {
      const std::uint32_t* t = &face_vertices_[3 * f];
      fn(f, t[0]);
      if (t[1] != t[0]) fn(f, t[1]);
      if (t[2] != t[0] && t[2] != t[1]) fn(f, t[2]);
    }
  };
  for_each_distinct_corner([&](std::uint32_t, std::uint32_t v) { ++vertex_face_offsets_[v + 1]; });
  for (std::size_t v = 0; v < num_vertices_; ++v)
    vertex_face_offsets_[v + 1] += vertex_face_offsets_[v];
  vertex_face_list_.resize(vertex_face_offsets_[num_vertices_]);
  std::vector<std::uint32_t> cursor(vertex_face_offsets_.begin(), vertex_face_offsets_.end() - 1);
  for_each_distinct_corner(
      [&](std::uint32_t f, std::uint32_t v) { vertex_face_list_[cursor[v]++] = f; });
}

std::uint32_t MeshTopology::from_vertex(std::uint32_t h) const {
  HAIRFAB_DCHECK(h < face_vertices_.size());
  return face_vertices_[h];
}

std::uint32_t MeshTopology::to_vertex(std::uint32_t h) const {
  HAIRFAB_DCHECK(h < face_vertices_.size());
  return face_vertices_[next(h)];
}

std::vector<std::uint32_t> MeshTopology::vertex_faces(std::uint32_t v) const {
  HAIRFAB_CHECK(v < num_vertices_);
  return {vertex_face_list_.begin() + vertex_face_offsets_[v],
          vertex_face_list_.begin() + vertex_face_offsets_[v + 1]};
}

std::vector<std::uint32_t> MeshTopology::vertex_neighbors(std::uint32_t v) const {
  HAIRFAB_CHECK(v < num_vertices_);
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = vertex_face_offsets_[v]; i < vertex_face_offsets_[v + 1]; ++i) {
    const std::uint32_t* t = &face_vertices_[3 * vertex_face_list_[i]];
    for (int k = 0; k < 3; ++k)
      if (t[k] != v) out.push_back(t[k]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::vector<std::uint32_t>> MeshTopology::boundary_loops() const {
  // Outgoing boundary half-edges per vertex (CSR by counting sort).
  const std::size_t nh = num_halfedges();
  std::vector<std::uint32_t> offsets(num_vertices_ + 1, 0);
  auto is_boundary = [&](std::uint32_t h) { return edge_face_count_[edge_of_[h]] == 1; };
  for (std::uint32_t h = 0; h < nh; ++h)
    if (is_boundary(h)) ++offsets[from_vertex(h) + 1];
  for (std::size_t v = 0; v < num_vertices_; ++v) offsets[v + 1] += offsets[v];
  std::vector<std::uint32_t> outgoing(offsets[num_vertices_]);
  std::vector<std::uint32_t> cursor(offsets.begin(), offsets.end() - 1);
  for (std::uint32_t h = 0; h < nh; ++h)
    if (is_boundary(h)) outgoing[cursor[from_vertex(h)]++] = h;

  // Walk: from each unused boundary half-edge follow to_vertex -> an unused
  // outgoing boundary half-edge there, until the start vertex comes back.
  // `scan` only moves forward, so the whole walk is O(#boundary half-edges).
  // Where orientation is inconsistent along the boundary the chain can stop
  // early; that open chain is reported as it is.
  std::vector<char> used(nh, 0);
  std::vector<std::uint32_t> scan(offsets.begin(), offsets.end() - 1);
  auto take_outgoing = [&](std::uint32_t v) -> std::uint32_t {
    while (scan[v] < offsets[v + 1] && used[outgoing[scan[v]]]) ++scan[v];
    return scan[v] < offsets[v + 1] ? outgoing[scan[v]] : kInvalid;
  };
  std::vector<std::vector<std::uint32_t>> loops;
  for (std::uint32_t h0 : outgoing) {
    if (used[h0]) continue;
    std::vector<std::uint32_t> loop;
    const std::uint32_t start = from_vertex(h0);
    std::uint32_t h = h0;
    while (true) {
      used[h] = 1;
      loop.push_back(from_vertex(h));
      std::uint32_t v = to_vertex(h);
      if (v == start) break;
      h = take_outgoing(v);
      if (h == kInvalid) {
        loop.push_back(v);  // open chain: keep its last vertex
        break;
      }
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::size_t MeshTopology::num_boundary_edges() const {
  return static_cast<std::size_t>(std::count(edge_face_count_.begin(), edge_face_count_.end(), 1u));
}

std::vector<std::uint32_t> MeshTopology::non_manifold_edges() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t e = 0; e < num_edges_; ++e)
    if (edge_face_count_[e] > 2) out.push_back(e);
  return out;
}

std::vector<std::uint32_t> MeshTopology::non_manifold_vertices() const {
  // The faces around v form one fan when they are connected through edges
  // incident to v. Edges with more than two faces connect too: such a vertex
  // is reported by non_manifold_edges(), not here.
  std::vector<std::uint32_t> out;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edge_local;  // (edge, local face)
  DisjointSets sets;
  for (std::uint32_t v = 0; v < num_vertices_; ++v) {
    const std::uint32_t begin = vertex_face_offsets_[v], end = vertex_face_offsets_[v + 1];
    const std::uint32_t n = end - begin;
    if (n < 2) continue;
    edge_local.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t f = vertex_face_list_[begin + i];
      for (std::uint32_t k = 0; k < 3; ++k) {
        if (face_vertices_[3 * f + k] != v) continue;
        edge_local.emplace_back(edge_of_[3 * f + k], i);            // v -> next
        edge_local.emplace_back(edge_of_[3 * f + (k + 2) % 3], i);  // prev -> v
      }
    }
    std::sort(edge_local.begin(), edge_local.end());
    sets.reset(n);
    std::uint32_t components = n;
    for (std::size_t i = 1; i < edge_local.size(); ++i)
      if (edge_local[i].first == edge_local[i - 1].first &&
          sets.unite(edge_local[i].second, edge_local[i - 1].second))
        --components;
    if (components > 1) out.push_back(v);
  }
  return out;
}

std::size_t MeshTopology::num_inconsistently_oriented_edges() const {
  return static_cast<std::size_t>(
      std::count(edge_same_direction_.begin(), edge_same_direction_.end(), 1u));
}

std::size_t MeshTopology::num_isolated_vertices() const {
  std::size_t n = 0;
  for (std::size_t v = 0; v < num_vertices_; ++v)
    if (vertex_face_offsets_[v] == vertex_face_offsets_[v + 1]) ++n;
  return n;
}

std::vector<std::uint32_t> MeshTopology::face_components(std::size_t* num_components) const {
  DisjointSets sets;
  sets.reset(num_faces_);
  std::vector<std::uint32_t> first_face(num_edges_, kInvalid);
  for (std::uint32_t h = 0; h < num_halfedges(); ++h) {
    std::uint32_t& first = first_face[edge_of_[h]];
    if (first == kInvalid)
      first = face(h);
    else
      sets.unite(first, face(h));
  }
  // Component ids in order of each component's first face.
  std::vector<std::uint32_t> label(num_faces_, kInvalid), out(num_faces_);
  std::uint32_t count = 0;
  for (std::uint32_t f = 0; f < num_faces_; ++f) {
    std::uint32_t root = sets.find(f);
    if (label[root] == kInvalid) label[root] = count++;
    out[f] = label[root];
  }
  if (num_components) *num_components = count;
  return out;
}

long MeshTopology::euler_characteristic() const {
  const long used_vertices = static_cast<long>(num_vertices_ - num_isolated_vertices());
  return used_vertices - static_cast<long>(num_edges_) + static_cast<long>(num_faces_);
}

}  // namespace hairfab
