// Mesh repair for printing: turns the output of a reconstruction (Poisson,
// iso-surfacing) into a mesh that passes check_printability, or reports
// why it could not. Built on CGAL Polygon_mesh_processing: merge duplicate
// vertices, remove degenerate faces and isolated vertices, split
// non-manifold vertices, drop open or tiny shells, remove
// self-intersections (CGAL's experimental local remeshing), orient every
// shell outward.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/core/trimesh.h"
#include "hairfab/util/fields.h"

namespace hairfab {

struct MeshRepairOptions {
  // Drop shells (connected components) whose area is below this fraction of
  // the largest shell's area. Reconstructions leave small bubbles.
  double min_shell_area_fraction = 0.01;
  // Keep only the largest shell (a single solid).
  bool keep_largest_shell_only = false;
  // Drop shells that are not closed (rather than fail).
  bool drop_open_shells = true;
  // Try to remove self-intersections.
  bool remove_self_intersections = true;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("min_shell_area_fraction", s.min_shell_area_fraction,
      {.min = 0, .max = 1, .help = "drop shells smaller than this fraction of the largest shell's area"});
    v("keep_largest_shell_only", s.keep_largest_shell_only, {.help = "keep only the largest shell"});
    v("drop_open_shells", s.drop_open_shells, {.help = "drop shells that are not closed"});
    v("remove_self_intersections", s.remove_self_intersections, {.help = "try to remove self-intersections"});
  }
  void validate(const std::string& path = "repair") const;
};

struct MeshRepairReport {
  std::size_t merged_vertices = 0;
  std::size_t removed_degenerate_faces = 0;
  std::size_t removed_shells = 0;
  std::size_t self_intersecting_pairs_before = 0;
  std::size_t self_intersecting_pairs_after = 0;
  bool reoriented = false;
  // One line per action taken, for the pipeline's report.
  std::vector<std::string> actions;

  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v("merged_vertices", s.merged_vertices);
    v("removed_degenerate_faces", s.removed_degenerate_faces);
    v("removed_shells", s.removed_shells);
    v("self_intersecting_pairs_before", s.self_intersecting_pairs_before);
    v("self_intersecting_pairs_after", s.self_intersecting_pairs_after);
    v("reoriented", s.reoriented);
    v("actions", s.actions);
  }
};

// Returns the repaired mesh (attributes dropped). Never throws on a bad
// mesh (it does what it can; check the result with check_printability);
// throws InvalidArgument for bad options and InvalidData for a mesh failing
// TriMesh::validate().
TriMesh repair_mesh(const TriMesh& mesh, const MeshRepairOptions& options = {},
                    MeshRepairReport* report = nullptr);

// The fast path for a closed, oriented 2-manifold whose only defect is a
// few self-intersecting faces (where remeshing folded a thin part): CGAL's
// local self-intersection removal (remove_self_intersections: smoothing,
// then hole re-filling) restricted to `faces` grown by `rings` rings of
// neighbours, instead of repair_mesh's global passes (polygon soup
// orientation, shells, several all-pairs intersection tests): ~0.1 s
// instead of ~2 s on 100k faces. Attributes are dropped. Returns nullopt
// when the mesh does not fit a half-edge structure or CGAL gives up; the
// caller checks the result (it may still intersect).
std::optional<TriMesh> remove_self_intersections_near(const TriMesh& mesh,
                                                      const std::vector<std::uint32_t>& faces,
                                                      int rings = 2);

}  // namespace hairfab
