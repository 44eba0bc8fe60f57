#include "hairfab/mvs/hair_points_ply.h"

#include <string>

#include "hairfab/io/byte_reader.h"
#include "hairfab/io/ply.h"
#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab {

void write_hair_points(const std::vector<HairPoint>& points, LengthUnit unit, const std::filesystem::path& path) {
  io::PlyFile ply;
  ply.comments.push_back("hairfab mvs oriented hair points (Luo et al. 2012)");
  if (unit != LengthUnit::kUnknown) ply.comments.push_back(io::ply_unit_comment(unit));
  io::PlyElement vertex;
  vertex.name = "vertex";
  vertex.count = points.size();
  const std::size_t n = points.size();
  auto add = [&](const char* name, auto get) {
    vertex.properties.push_back(io::PlyProperty::generate<float>(name, n, get));
  };
  add("x", [&](std::size_t i) { return points[i].position.x(); });
  add("y", [&](std::size_t i) { return points[i].position.y(); });
  add("z", [&](std::size_t i) { return points[i].position.z(); });
  add("nx", [&](std::size_t i) { return points[i].normal.x(); });
  add("ny", [&](std::size_t i) { return points[i].normal.y(); });
  add("nz", [&](std::size_t i) { return points[i].normal.z(); });
  add("dx", [&](std::size_t i) { return points[i].direction.x(); });
  add("dy", [&](std::size_t i) { return points[i].direction.y(); });
  add("dz", [&](std::size_t i) { return points[i].direction.z(); });
  add("confidence", [&](std::size_t i) { return points[i].confidence; });
  vertex.properties.push_back(
      io::PlyProperty::generate<std::int32_t>("view", n, [&](std::size_t i) { return std::int32_t(points[i].view); }));
  ply.elements.push_back(std::move(vertex));
  write_bytes_atomically(path, io::serialize_ply(ply));
}

std::vector<HairPoint> read_hair_points(const std::filesystem::path& path) {
  const std::vector<char> bytes = io::read_file_bytes(path);
  const io::PlyFile ply = io::parse_ply(bytes, path.string());
  const io::PlyElement* v = ply.find("vertex");
  if (!v) throw IoError(path.string(), "no vertex element");
  auto column = [&](const char* name) {
    const io::PlyProperty* p = v->find(name);
    if (!p || p->is_list) throw IoError(path.string(), std::string("no vertex property '") + name + "'");
    return p->as<float>();
  };
  const auto x = column("x"), y = column("y"), z = column("z"), nx = column("nx"), ny = column("ny"),
             nz = column("nz"), dx = column("dx"), dy = column("dy"), dz = column("dz"), c = column("confidence"),
             view = column("view");
  std::vector<HairPoint> out(v->count);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {{x[i], y[i], z[i]}, {nx[i], ny[i], nz[i]}, {dx[i], dy[i], dz[i]}, c[i], int(view[i])};
  return out;
}

}  // namespace hairfab
