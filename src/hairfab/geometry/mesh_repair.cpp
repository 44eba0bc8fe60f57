// Mesh repair for printing with CGAL Polygon_mesh_processing; see
// mesh_repair.h.
//
// The steps, in order (each one leaves what the next one needs):
//   1. Polygon soup: merge points at the same position, drop faces that
//      repeat a vertex, duplicate faces and unused points
//      (repair_polygon_soup), then orient_polygon_soup, which also splits
//      non-manifold edges and vertices by duplicating points (Gueziec et al.,
//      "Cutting and stitching", 2001). The soup is then a valid half-edge
//      mesh (polygon_soup_to_polygon_mesh).
//   2. Degenerate (zero-area) faces: collapsed or flipped away by CGAL's
//      remove_degenerate_faces.
//   3. Shells (connected components): drop open ones, tiny ones, or all
//      but the largest.
//   4. Self-intersections (geometry/self_intersections.h, the test
//      check_printability runs). Two closed, self-intersection-free shells that
//      cross each other (overlapping strand tubes, a bubble poking out) are
//      merged by a boolean union (corefine_and_compute_union), which is
//      exact where a local fix would only hide the overlap; whatever
//      remains goes to CGAL's experimental remove_self_intersections
//      (local smoothing and hole re-filling).
//   5. Orientation: orient_to_bound_a_volume (outer shells outward, nested
//      cavities inward) on a closed, intersection-free mesh; otherwise each
//      closed shell gets a positive signed volume.
//   6. Rounding to float (the TriMesh's precision), then steps 2 and the
//      self-intersection count again where points moved.
//
// CGAL's preconditions are compiled out in Release builds, so each step
// checks what its CGAL call requires and is skipped (with a line in the
// report) when that does not hold; CGAL exceptions are caught per step.
#include "hairfab/geometry/mesh_repair.h"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/selection.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/geometry/cgal_mesh.h"
#include "hairfab/geometry/self_intersections.h"
#include "hairfab/util/error.h"
#include "hairfab/util/options.h"

namespace hairfab {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using detail::CgalMesh;
using detail::CgalPoint;
using FaceIndex = CgalMesh::Face_index;
using VertexIndex = CgalMesh::Vertex_index;

using Polygon = std::vector<std::size_t>;

// Self-intersecting face pairs of the mesh by the library's one definition
// (geometry/self_intersections.h, the test check_printability runs), plus,
// as CGAL's PMP::self_intersections reports them, the pair (f, f) for every
// degenerate face f left: such a shell is no input for a boolean union.
std::vector<std::pair<FaceIndex, FaceIndex>> intersecting_pairs(const CgalMesh& m) {
  std::vector<Eigen::Vector3d> positions(m.number_of_vertices() + m.number_of_removed_vertices(),
                                         Eigen::Vector3d::Zero());
  for (VertexIndex v : m.vertices()) {
    const CgalPoint& p = m.point(v);
    positions[v.idx()] = Eigen::Vector3d(p.x(), p.y(), p.z());
  }
  std::vector<FaceIndex> index;
  std::vector<Face> faces;
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  for (FaceIndex f : m.faces()) {
    if (PMP::is_degenerate_triangle_face(f, m)) pairs.emplace_back(f, f);
    Face t{};
    int k = 0;
    for (VertexIndex u : CGAL::vertices_around_face(m.halfedge(f), m))
      if (k < 3) t[k++] = static_cast<std::uint32_t>(u.idx());
    index.push_back(f);
    faces.push_back(t);
  }
  for (const auto& [a, b] : self_intersections(positions, faces).pairs)
    pairs.emplace_back(index[a], index[b]);
  return pairs;
}

// Number of degenerate (collinear or repeated-point) faces.
std::size_t count_degenerate(const CgalMesh& m) {
  std::size_t n = 0;
  for (FaceIndex f : m.faces())
    if (PMP::is_degenerate_triangle_face(f, m)) ++n;
  return n;
}

// Connected components over faces sharing an edge; face -> id.
struct Shells {
  CgalMesh::Property_map<FaceIndex, std::size_t> id;
  std::size_t count = 0;
};
Shells label_shells(CgalMesh& m, const std::string& name) {
  Shells s;
  s.id = m.add_property_map<FaceIndex, std::size_t>(name, 0).first;
  s.count = PMP::connected_components(m, s.id);
  return s;
}

// A new mesh holding the given faces of m (and their vertices).
CgalMesh extract_faces(const CgalMesh& m, const std::vector<FaceIndex>& faces) {
  CgalMesh out;
  std::vector<VertexIndex> map(m.number_of_vertices() + m.number_of_removed_vertices(),
                               CgalMesh::null_vertex());
  for (FaceIndex f : faces) {
    std::array<VertexIndex, 3> v{};
    int k = 0;
    for (VertexIndex u : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (map[u.idx()] == CgalMesh::null_vertex()) map[u.idx()] = out.add_vertex(m.point(u));
      if (k < 3) v[k] = map[u.idx()];
      ++k;
    }
    if (k == 3) out.add_face(v[0], v[1], v[2]);
  }
  return out;
}

// Appends `part` to `m` (disjoint union).
void append_mesh(CgalMesh& m, const CgalMesh& part) {
  std::vector<VertexIndex> map(part.number_of_vertices() + part.number_of_removed_vertices(),
                               CgalMesh::null_vertex());
  for (VertexIndex v : part.vertices()) map[v.idx()] = m.add_vertex(part.point(v));
  for (FaceIndex f : part.faces()) {
    std::array<VertexIndex, 3> v{};
    int k = 0;
    for (VertexIndex u : CGAL::vertices_around_face(part.halfedge(f), part)) {
      if (k < 3) v[k] = map[u.idx()];
      ++k;
    }
    if (k == 3) m.add_face(v[0], v[1], v[2]);
  }
}

// Signed volume of a set of faces (divergence theorem, about the origin).
double signed_volume(const CgalMesh& m, const std::vector<FaceIndex>& faces) {
  double vol = 0.0;
  for (FaceIndex f : faces) {
    auto h = m.halfedge(f);
    const CgalPoint& a = m.point(m.source(h));
    const CgalPoint& b = m.point(m.target(h));
    const CgalPoint& c = m.point(m.target(m.next(h)));
    vol += (a.x() * (b.y() * c.z() - b.z() * c.y()) - a.y() * (b.x() * c.z() - b.z() * c.x()) +
            a.z() * (b.x() * c.y() - b.y() * c.x())) /
           6.0;
  }
  return vol;
}

struct Repairer {
  const MeshRepairOptions& opt;
  MeshRepairReport& rep;

  void act(const std::string& line) { rep.actions.push_back(line); }

  // Step 1: soup -> oriented manifold Surface_mesh.
  CgalMesh build(const TriMesh& mesh) {
    std::vector<CgalPoint> points;
    points.reserve(mesh.num_vertices());
    for (const Vec3f& p : mesh.positions) points.emplace_back(p.x(), p.y(), p.z());
    std::vector<Polygon> polygons;
    polygons.reserve(mesh.num_faces());
    for (const Face& f : mesh.faces) polygons.push_back({f[0], f[1], f[2]});

    rep.merged_vertices = PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
    if (rep.merged_vertices > 0)
      act("merged " + std::to_string(rep.merged_vertices) + " duplicate vertices");

    // Faces that repeat a vertex (given so, or after merging) have no area.
    const std::size_t before = polygons.size();
    polygons.erase(std::remove_if(polygons.begin(), polygons.end(),
                                  [](const Polygon& p) {
                                    return p[0] == p[1] || p[1] == p[2] || p[0] == p[2];
                                  }),
                   polygons.end());
    rep.removed_degenerate_faces += before - polygons.size();
    if (before != polygons.size())
      act("removed " + std::to_string(before - polygons.size()) + " faces with a repeated vertex");

    const std::size_t faces_before = polygons.size();
    PMP::repair_polygon_soup(points, polygons);  // duplicate faces, unused points
    if (polygons.size() != faces_before)
      act("removed " + std::to_string(faces_before - polygons.size()) + " duplicate faces");

    const std::size_t points_before = points.size();
    const bool oriented = PMP::orient_polygon_soup(points, polygons);
    if (points.size() != points_before)
      act("split " + std::to_string(points.size() - points_before) +
          " non-manifold vertex or edge copies");
    if (!oriented) act("non-manifold or non-orientable parts were cut apart to orient the faces");

    CgalMesh m;
    if (PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
      PMP::polygon_soup_to_polygon_mesh(points, polygons, m);
    } else {
      // Should not happen after orient_polygon_soup; add the faces one by
      // one and drop those the half-edge structure rejects.
      std::vector<VertexIndex> v;
      for (const CgalPoint& p : points) v.push_back(m.add_vertex(p));
      std::size_t dropped = 0;
      for (const Polygon& p : polygons)
        if (m.add_face(v[p[0]], v[p[1]], v[p[2]]) == CgalMesh::null_face()) ++dropped;
      PMP::remove_isolated_vertices(m);
      if (dropped > 0)
        act("dropped " + std::to_string(dropped) + " faces that do not fit a manifold mesh");
    }
    return m;
  }

  // Step 2.
  void remove_degenerates(CgalMesh& m) {
    const std::size_t n = count_degenerate(m);
    if (n == 0) return;
    try {
      PMP::remove_degenerate_faces(m);
    } catch (const std::exception& e) {
      act(std::string("removing degenerate faces failed: ") + e.what());
    }
    m.collect_garbage();
    const std::size_t left = count_degenerate(m);
    rep.removed_degenerate_faces += n - std::min(n, left);
    act("removed " + std::to_string(n - std::min(n, left)) + " zero-area faces" +
        (left > 0 ? " (" + std::to_string(left) + " could not be removed)" : ""));
  }

  // Step 3.
  void filter_shells(CgalMesh& m) {
    if (m.is_empty()) return;
    Shells s = label_shells(m, "f:hairfab_shell");
    std::vector<double> area(s.count, 0.0);
    std::vector<char> closed(s.count, 1);
    for (FaceIndex f : m.faces()) area[s.id[f]] += PMP::face_area(f, m);
    for (auto h : m.halfedges())
      if (m.is_border(h)) closed[s.id[m.face(m.opposite(h))]] = 0;

    std::vector<char> remove(s.count, 0);
    std::size_t open = 0, small = 0, others = 0;
    if (opt.drop_open_shells)
      for (std::size_t c = 0; c < s.count; ++c)
        if (!closed[c]) remove[c] = 1, ++open;
    double largest = 0.0;
    std::size_t largest_id = s.count;
    for (std::size_t c = 0; c < s.count; ++c)
      if (!remove[c] && area[c] > largest) largest = area[c], largest_id = c;
    for (std::size_t c = 0; c < s.count; ++c) {
      if (remove[c]) continue;
      if (opt.keep_largest_shell_only && c != largest_id) {
        remove[c] = 1, ++others;
      } else if (area[c] < opt.min_shell_area_fraction * largest) {
        remove[c] = 1, ++small;
      }
    }
    std::vector<std::size_t> ids;
    for (std::size_t c = 0; c < s.count; ++c)
      if (remove[c]) ids.push_back(c);
    if (!ids.empty()) {
      PMP::remove_connected_components(m, ids, s.id);
      PMP::remove_isolated_vertices(m);
      m.collect_garbage();
    }
    m.remove_property_map(s.id);
    rep.removed_shells += ids.size();
    if (open > 0) act("dropped " + std::to_string(open) + " open shells");
    if (small > 0)
      act("dropped " + std::to_string(small) + " shells smaller than " +
          std::to_string(opt.min_shell_area_fraction) + " of the largest shell's area");
    if (others > 0) act("dropped " + std::to_string(others) + " shells other than the largest");
  }

  // Step 4a: union of closed, self-intersection-free shells that cross
  // each other. Returns true when the mesh changed.
  bool union_crossing_shells(CgalMesh& m,
                             const std::vector<std::pair<FaceIndex, FaceIndex>>& pairs) {
    Shells s = label_shells(m, "f:hairfab_shell_si");
    std::vector<char> closed(s.count, 1), self(s.count, 0);
    for (auto h : m.halfedges())
      if (m.is_border(h)) closed[s.id[m.face(m.opposite(h))]] = 0;
    for (const auto& [f, g] : pairs)
      if (s.id[f] == s.id[g]) self[s.id[f]] = 1;
    // Union-find over shells that may take part in a boolean.
    std::vector<std::size_t> parent(s.count);
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    auto usable = [&](std::size_t c) { return closed[c] && !self[c]; };
    bool any = false;
    for (const auto& [f, g] : pairs) {
      const std::size_t a = s.id[f], b = s.id[g];
      if (a != b && usable(a) && usable(b) && find(a) != find(b)) {
        parent[find(a)] = find(b);
        any = true;
      }
    }
    if (!any) {
      m.remove_property_map(s.id);
      return false;
    }
    std::vector<std::vector<FaceIndex>> faces_of(s.count);
    for (FaceIndex f : m.faces()) faces_of[s.id[f]].push_back(f);
    std::vector<std::vector<std::size_t>> groups(s.count);
    for (std::size_t c = 0; c < s.count; ++c) groups[find(c)].push_back(c);

    CgalMesh out;
    std::size_t merged = 0, failed = 0;
    for (std::size_t root = 0; root < s.count; ++root) {
      const auto& g = groups[root];
      if (g.empty()) continue;
      if (g.size() == 1) {
        append_mesh(out, extract_faces(m, faces_of[g[0]]));
        continue;
      }
      // Corefinement needs outward-oriented closed solids.
      std::vector<CgalMesh> parts;
      for (std::size_t c : g) {
        parts.push_back(extract_faces(m, faces_of[c]));
        if (signed_volume(m, faces_of[c]) < 0) PMP::reverse_face_orientations(parts.back());
      }
      CgalMesh acc = std::move(parts[0]);
      std::vector<CgalMesh> left;
      for (std::size_t k = 1; k < parts.size(); ++k) {
        CgalMesh result;
        bool ok = false;
        try {
          CgalMesh a = acc, b = parts[k];  // corefinement modifies its inputs
          ok = PMP::corefine_and_compute_union(a, b, result);
        } catch (const std::exception&) {
          ok = false;
        }
        if (ok) {
          acc = std::move(result);
          ++merged;
        } else {
          left.push_back(std::move(parts[k]));
          ++failed;
        }
      }
      append_mesh(out, acc);
      for (const CgalMesh& p : left) append_mesh(out, p);
    }
    // Shells not in any group were copied above (groups of one).
    m.remove_property_map(s.id);
    m = std::move(out);
    if (merged > 0) act("merged " + std::to_string(merged) + " crossing shells by boolean union");
    if (failed > 0)
      act("boolean union failed for " + std::to_string(failed) +
          " crossing shells (left as they were)");
    return merged > 0;
  }

  // Step 4.
  void fix_self_intersections(CgalMesh& m) {
    auto pairs = intersecting_pairs(m);
    rep.self_intersecting_pairs_before = pairs.size();
    if (pairs.empty() || !opt.remove_self_intersections) {
      rep.self_intersecting_pairs_after = pairs.size();
      return;
    }
    if (union_crossing_shells(m, pairs)) pairs = intersecting_pairs(m);
    if (!pairs.empty()) {
      try {
        const bool ok = PMP::experimental::remove_self_intersections(m);
        act(std::string("CGAL local self-intersection removal ") +
            (ok ? "succeeded" : "left some intersections"));
      } catch (const std::exception& e) {
        act(std::string("CGAL self-intersection removal failed: ") + e.what());
      }
      m.collect_garbage();
      PMP::remove_isolated_vertices(m);
      m.collect_garbage();
      pairs = intersecting_pairs(m);
    }
    rep.self_intersecting_pairs_after = pairs.size();
    act("self-intersecting face pairs: " + std::to_string(rep.self_intersecting_pairs_before) +
        " before, " + std::to_string(rep.self_intersecting_pairs_after) + " after");
  }

  // Step 5.
  void orient(CgalMesh& m) {
    if (m.is_empty()) return;
    // Each face's first two vertices, to tell afterwards whether it flipped.
    std::vector<std::pair<VertexIndex, VertexIndex>> before;
    before.reserve(m.number_of_faces());
    for (FaceIndex f : m.faces())
      before.emplace_back(m.source(m.halfedge(f)), m.target(m.halfedge(f)));

    if (CGAL::is_closed(m) && rep.self_intersecting_pairs_after == 0) {
      PMP::orient_to_bound_a_volume(m);
    } else {
      Shells s = label_shells(m, "f:hairfab_shell_orient");
      std::vector<std::vector<FaceIndex>> faces_of(s.count);
      std::vector<char> closed(s.count, 1);
      for (FaceIndex f : m.faces()) faces_of[s.id[f]].push_back(f);
      for (auto h : m.halfedges())
        if (m.is_border(h)) closed[s.id[m.face(m.opposite(h))]] = 0;
      for (std::size_t c = 0; c < s.count; ++c)
        if (closed[c] && signed_volume(m, faces_of[c]) < 0)
          PMP::reverse_face_orientations(faces_of[c], m);
      m.remove_property_map(s.id);
    }

    std::size_t flipped = 0, k = 0;
    for (FaceIndex f : m.faces()) {
      const auto& [a, b] = before[k++];
      // Same orientation iff the directed edge a -> b is still in f.
      bool same = false;
      for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m))
        if (m.source(h) == a) same = m.target(h) == b;
      if (!same) ++flipped;
    }
    rep.reoriented = flipped > 0;
    if (flipped > 0) act("reoriented " + std::to_string(flipped) + " faces outward");
  }

  // Step 6: the TriMesh stores floats. Points constructed in double (union
  // intersections, CGAL's local repair) are rounded now, and what rounding
  // breaks (slivers losing their area, rarely a new crossing) is repaired or
  // at least counted on the geometry that is returned.
  void round_to_float(CgalMesh& m) {
    if (detail::round_points_to_float(m) == 0) return;
    remove_degenerates(m);
    rep.self_intersecting_pairs_after = intersecting_pairs(m).size();
  }
};

}  // namespace

void MeshRepairOptions::validate(const std::string& path) const { validate_fields(*this, path); }

TriMesh repair_mesh(const TriMesh& mesh, const MeshRepairOptions& options,
                    MeshRepairReport* report) {
  options.validate();
  mesh.validate();
  MeshRepairReport rep;
  Repairer r{options, rep};
  CgalMesh m = r.build(mesh);
  r.remove_degenerates(m);
  r.filter_shells(m);
  r.fix_self_intersections(m);
  r.orient(m);
  r.round_to_float(m);
  if (m.is_empty()) r.act("the repaired mesh is empty");
  TriMesh out = detail::from_cgal(std::move(m), mesh.unit);
  if (report) *report = std::move(rep);
  return out;
}

std::optional<TriMesh> remove_self_intersections_near(const TriMesh& mesh,
                                                      const std::vector<std::uint32_t>& faces,
                                                      int rings) {
  mesh.validate();
  std::size_t skipped = 0;
  CgalMesh m = detail::to_cgal(mesh, &skipped);  // face i -> Face_index(i)
  if (skipped > 0 || faces.empty()) return std::nullopt;
  std::vector<FaceIndex> selection;
  auto selected = m.add_property_map<FaceIndex, bool>("f:hairfab_selected", false).first;
  for (const std::uint32_t f : faces) {
    if (f >= m.number_of_faces()) return std::nullopt;
    const FaceIndex fi(f);
    if (!selected[fi]) selected[fi] = true, selection.push_back(fi);
  }
  std::vector<FaceIndex> grown;
  CGAL::expand_face_selection(selection, m, std::max(0, rings), selected,
                              std::back_inserter(grown));
  selection.insert(selection.end(), grown.begin(), grown.end());
  m.remove_property_map(selected);
  try {
    if (!PMP::experimental::remove_self_intersections(selection, m)) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  m.collect_garbage();
  PMP::remove_isolated_vertices(m);
  detail::round_points_to_float(m);
  return detail::from_cgal(std::move(m), mesh.unit);
}

}  // namespace hairfab
