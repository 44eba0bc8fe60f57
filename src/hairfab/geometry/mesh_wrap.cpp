#include "hairfab/geometry/mesh_wrap.h"

#include <CGAL/alpha_wrap_3.h>

#include <cmath>
#include <vector>

#include "hairfab/geometry/cgal_mesh.h"
#include "hairfab/util/error.h"

namespace hairfab {

TriMesh wrap_mesh(const TriMesh& mesh, double alpha, double offset) {
  if (!(alpha > 0) || !std::isfinite(alpha)) throw InvalidArgument("alpha", "must be finite and > 0");
  if (!(offset > 0) || !std::isfinite(offset))
    throw InvalidArgument("offset", "must be finite and > 0");
  mesh.validate();
  if (mesh.num_faces() == 0) throw InvalidData("wrap_mesh: the mesh has no faces");
  const auto [lo, hi] = mesh.bounds();
  const double extent = double((hi - lo).maxCoeff());
  // The wrap's cost grows with (extent / alpha)^2: refuse parameters that
  // would run for hours rather than start them.
  if (alpha < extent / 5000 || offset < extent / 20000)
    throw InvalidArgument("alpha", "alpha " + std::to_string(alpha) + " / offset " +
                                       std::to_string(offset) + " are too small for a mesh of extent " +
                                       std::to_string(extent));
  std::vector<detail::CgalPoint> points;
  points.reserve(mesh.num_vertices());
  for (const Vec3f& p : mesh.positions) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(mesh.num_faces());
  for (const Face& f : mesh.faces) faces.push_back({f[0], f[1], f[2]});
  detail::CgalMesh wrap;
  CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  TriMesh out = detail::from_cgal(std::move(wrap), mesh.unit);
  // CGAL orients the wrap to bound a volume; make sure the outer shell
  // faces outward in TriMesh's convention.
  if (out.signed_volume() < 0)
    for (Face& f : out.faces) std::swap(f[1], f[2]);
  return out;
}

}  // namespace hairfab
