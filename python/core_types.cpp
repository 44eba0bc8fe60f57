// hairfab.Strands, hairfab.TriMesh, hairfab.Camera, hairfab.View and
// hairfab.Scene (core/strands.h, core/trimesh.h, core/camera.h).
//
// Array attributes are numpy views of the C++ vectors (no copy): their base
// is the Python object, so a view keeps the Strands or TriMesh alive.
// Positions and per-point/per-vertex attributes are writable views;
// offsets and faces are read-only (editing them in place could break the
// invariants every algorithm relies on: build a new object instead).
// Assigning an attribute copies into the existing buffer when it already
// has the size, so earlier views stay valid and see the new values;
// assigning None empties it (earlier views keep the old values). Points,
// offsets, vertices and faces are fixed at construction (which copies).
#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include <pybind11/stl.h>

#include "bindings.h"
#include "hairfab/core/camera.h"
#include "hairfab/core/strands.h"
#include "hairfab/core/trimesh.h"
#include "hairfab/core/units.h"

namespace hairfab::python {
namespace {

LengthUnit unit_from(const std::string& name) {
  const auto u = parse_unit(name);
  if (!u) throw InvalidArgument("unit", "expects mm, cm, m, in or unknown, got '" + name + "'");
  return *u;
}

// A float vector attribute of exactly `rows` rows of `cols` floats (Vec3f,
// Vec2f or float), copied into `dst` in place when it already has the size.
template <class Elem>
void assign_rows(std::vector<Elem>& dst, py::handle value, std::size_t rows, std::size_t cols,
                 const std::string& what) {
  if (value.is_none()) {
    dst.clear();
    return;
  }
  static_assert(sizeof(Elem) % sizeof(float) == 0);
  const auto a = float_rows(value, cols == 1 ? 0 : cols, what);
  if (std::size_t(a.shape(0)) != rows)
    throw InvalidArgument(what, "expects " + std::to_string(rows) + " rows, got " + std::to_string(a.shape(0)));
  dst.resize(rows);  // no reallocation when the size is unchanged
  if (rows) std::memcpy(static_cast<void*>(dst.data()), a.data(), rows * cols * sizeof(float));
}

template <class Elem>
py::object optional_view(std::vector<Elem>& v, std::size_t cols, py::handle owner) {
  if (v.empty()) return py::none();
  return view_array(reinterpret_cast<float*>(v.data()), v.size(), cols, owner, true, cols == 1);
}

Strands make_strands(py::handle points, py::handle counts, py::handle offsets, py::handle thickness,
                     py::handle transparency, py::handle colors, py::handle root_uv, const std::string& unit) {
  Strands s;
  s.unit = unit_from(unit);
  assign_rows(s.points, points, points.is_none() ? 0 : float_rows(points, 3, "points").shape(0), 3, "points");
  const std::size_t n = s.points.size();
  if (!counts.is_none() && !offsets.is_none())
    throw InvalidArgument("counts", "give counts or offsets, not both");
  if (!counts.is_none()) {
    auto c = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(counts);
    if (!c || c.ndim() != 1) throw InvalidArgument("counts", "expects a 1-D array of point counts");
    s.offsets.assign(1, 0);
    std::uint64_t total = 0;
    for (py::ssize_t i = 0; i < c.shape(0); ++i) {
      if (c.at(i) < 0) throw InvalidArgument("counts", "must be >= 0, got " + std::to_string(c.at(i)));
      total += std::uint64_t(c.at(i));
      if (total > n) break;
      s.offsets.push_back(std::uint32_t(total));
    }
    if (total != n)
      throw InvalidArgument("counts", "sum to " + std::to_string(total) + ", but there are " + std::to_string(n) +
                                          " points");
  } else if (!offsets.is_none()) {
    auto o = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(offsets);
    if (!o || o.ndim() != 1 || o.shape(0) < 1) throw InvalidArgument("offsets", "expects a 1-D array of #S + 1 offsets");
    s.offsets.clear();
    for (py::ssize_t i = 0; i < o.shape(0); ++i) {
      const long long v = o.at(i);
      if (v < 0 || std::uint64_t(v) > n || (i > 0 && v < o.at(i - 1)) || (i == 0 && v != 0))
        throw InvalidArgument("offsets", "must rise from 0 to the point count " + std::to_string(n) + ", got " +
                                             std::to_string(v) + " at " + std::to_string(i));
      s.offsets.push_back(std::uint32_t(v));
    }
    if (s.offsets.back() != n)
      throw InvalidArgument("offsets", "must end at the point count " + std::to_string(n));
  } else if (n > 0) {
    s.offsets = {0, std::uint32_t(n)};  // one strand
  }
  assign_rows(s.thickness, thickness, n, 1, "thickness");
  assign_rows(s.transparency, transparency, n, 1, "transparency");
  assign_rows(s.colors, colors, n, 3, "colors");
  assign_rows(s.root_uv, root_uv, s.num_strands(), 2, "root_uv");
  return s;
}

py::array counts_of(const Strands& s) {
  py::array_t<std::uint32_t> out(py::ssize_t(s.num_strands()));
  auto* p = out.mutable_data();
  for (std::size_t i = 0; i < s.num_strands(); ++i) p[i] = std::uint32_t(s.strand_size(i));
  return out;
}

py::array vec3_array(const Eigen::Vector3d& v) {
  py::array_t<double> out(3);
  for (int i = 0; i < 3; ++i) out.mutable_data()[i] = v[i];
  return out;
}

py::array mat3_array(const Eigen::Matrix3d& m) {
  py::array_t<double> out({3, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.mutable_data()[r * 3 + c] = m(r, c);
  return out;
}

Eigen::Matrix3d mat3_from(py::handle value, const std::string& what) {
  const auto a = double_array(value, {3, 3}, what);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a.at(r, c);
  return m;
}

Eigen::Vector3d vec3_from(py::handle value, const std::string& what) {
  const auto a = double_array(value, {3}, what);
  return {a.at(0), a.at(1), a.at(2)};
}

void bind_strands_class(py::module_& m) {
  py::class_<Strands>(m, "Strands", R"(Hair strands: polylines stored contiguously (CSR layout, core/strands.h).

points   (P, 3) float32, strand after strand, root first (writable view)
offsets  (S + 1,) uint32, strand s owns points[offsets[s]:offsets[s+1]] (read-only view)
counts   (S,) points per strand (a copy)
thickness, transparency (P,) / colors (P, 3) / root_uv (S, 2): float32 views or None
unit     "mm", "cm", "m", "in" or "unknown"

Strands(points, counts=None, offsets=None, ...) copies; without counts and
offsets the points form one strand.)")
      .def(py::init(&make_strands), py::arg("points") = py::none(), py::arg("counts") = py::none(),
           py::arg("offsets") = py::none(), py::arg("thickness") = py::none(), py::arg("transparency") = py::none(),
           py::arg("colors") = py::none(), py::arg("root_uv") = py::none(), py::arg("unit") = "unknown")
      .def_static(
          "from_list",
          [](py::iterable strands, const std::string& unit) {
            Strands s;
            s.unit = unit_from(unit);
            for (py::handle item : strands) {
              const auto a = float_rows(item, 3, "strands");
              std::vector<Vec3f> pts(a.shape(0));
              if (!pts.empty()) std::memcpy(static_cast<void*>(pts.data()), a.data(), pts.size() * 3 * sizeof(float));
              s.add_strand(pts);
            }
            return s;
          },
          py::arg("strands"), py::arg("unit") = "unknown", "Strands from a list of (n_i, 3) arrays, one per strand.")
      .def_property_readonly(
          "points", [](py::object self) { auto& s = self.cast<Strands&>(); return view_array(reinterpret_cast<float*>(s.points.data()), s.points.size(), 3, self, true); })
      .def_property_readonly(
          "offsets", [](py::object self) { auto& s = self.cast<Strands&>(); return view_array(s.offsets.data(), s.offsets.size(), 1, self, false, true); })
      .def_property_readonly("counts", &counts_of)
      .def_property(
          "thickness", [](py::object self) { return optional_view(self.cast<Strands&>().thickness, 1, self); },
          [](Strands& s, py::handle v) { assign_rows(s.thickness, v, s.num_points(), 1, "thickness"); })
      .def_property(
          "transparency", [](py::object self) { return optional_view(self.cast<Strands&>().transparency, 1, self); },
          [](Strands& s, py::handle v) { assign_rows(s.transparency, v, s.num_points(), 1, "transparency"); })
      .def_property(
          "colors", [](py::object self) { return optional_view(self.cast<Strands&>().colors, 3, self); },
          [](Strands& s, py::handle v) { assign_rows(s.colors, v, s.num_points(), 3, "colors"); })
      .def_property(
          "root_uv", [](py::object self) { return optional_view(self.cast<Strands&>().root_uv, 2, self); },
          [](Strands& s, py::handle v) { assign_rows(s.root_uv, v, s.num_strands(), 2, "root_uv"); })
      .def_property(
          "unit", [](const Strands& s) { return std::string(unit_name(s.unit)); },
          [](Strands& s, const std::string& u) { s.unit = unit_from(u); })
      .def_property_readonly("num_strands", &Strands::num_strands)
      .def_property_readonly("num_points", &Strands::num_points)
      .def("__len__", &Strands::num_strands)
      .def(
          "strand",
          [](py::object self, std::int64_t i) {
            auto& s = self.cast<Strands&>();
            const auto n = std::int64_t(s.num_strands());
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("strand index out of range");
            const auto pts = s.strand(std::size_t(i));
            return view_array(reinterpret_cast<float*>(pts.data()), pts.size(), 3, self, true);
          },
          py::arg("index"), "The points of strand `index` (root first): a writable (n, 3) view.")
      .def(
          "select",
          [](const Strands& s, py::handle keep) {
            auto k = py::array_t<bool, py::array::forcecast>::ensure(keep);
            if (!k || k.ndim() != 1 || std::size_t(k.shape(0)) != s.num_strands())
              throw InvalidArgument("keep", "expects a boolean array of one entry per strand");
            std::vector<bool> v(s.num_strands());
            for (std::size_t i = 0; i < v.size(); ++i) v[i] = k.at(i);
            return s.select(v);
          },
          py::arg("keep"), "The strands where keep is True (attributes follow).")
      .def(
          "validate",
          [](const Strands& s, bool allow_empty_strands, bool allow_single_point) {
            s.validate({.allow_empty_strands = allow_empty_strands, .allow_single_point = allow_single_point});
          },
          py::arg("allow_empty_strands") = false, py::arg("allow_single_point") = true,
          "Raises InvalidData naming the first offending strand or point.")
      .def("copy", [](const Strands& s) { return Strands(s); })
      .def("__copy__", [](const Strands& s) { return Strands(s); })
      .def("__deepcopy__", [](const Strands& s, py::handle) { return Strands(s); }, py::arg("memo"))
      .def("__eq__", [](const Strands& a, const Strands& b) { return a == b; }, py::is_operator())
      .def("__repr__", [](const Strands& s) {
        return "<hairfab.Strands " + std::to_string(s.num_strands()) + " strands, " +
               std::to_string(s.num_points()) + " points, unit " + std::string(unit_name(s.unit)) + ">";
      });
}


TriMesh make_mesh(py::handle vertices, py::handle faces, py::handle normals, py::handle colors, py::handle directions,
                  py::handle hair_mask, py::handle scalars, const std::string& unit) {
  TriMesh mesh;
  mesh.unit = unit_from(unit);
  assign_rows(mesh.positions, vertices, vertices.is_none() ? 0 : float_rows(vertices, 3, "vertices").shape(0), 3,
              "vertices");
  const std::size_t n = mesh.positions.size();
  if (!faces.is_none()) {
    auto f = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces);
    if (!f || f.ndim() != 2 || f.shape(1) != 3) throw InvalidArgument("faces", "expects an (F, 3) integer array");
    mesh.faces.resize(f.shape(0));
    for (py::ssize_t i = 0; i < f.shape(0); ++i)
      for (int k = 0; k < 3; ++k) {
        const long long v = f.at(i, k);
        if (v < 0 || std::uint64_t(v) >= n)
          throw InvalidArgument("faces", "index " + std::to_string(v) + " of face " + std::to_string(i) +
                                             " is outside [0, " + std::to_string(n) + ")");
        mesh.faces[i][k] = std::uint32_t(v);
      }
  }
  assign_rows(mesh.normals, normals, n, 3, "normals");
  assign_rows(mesh.colors, colors, n, 3, "colors");
  assign_rows(mesh.directions, directions, n, 3, "directions");
  assign_rows(mesh.hair_mask, hair_mask, n, 1, "hair_mask");
  if (!scalars.is_none()) {
    for (const auto& [k, v] : scalars.cast<py::dict>()) {
      NamedScalars named{k.cast<std::string>(), {}};
      assign_rows(named.values, v, n, 1, "scalars." + named.name);
      mesh.scalars.push_back(std::move(named));
    }
  }
  return mesh;
}

void bind_mesh_class(py::module_& m) {
  py::class_<TriMesh>(m, "TriMesh", R"(An indexed triangle mesh (core/trimesh.h).

vertices    (V, 3) float32 positions (writable view)
faces       (F, 3) uint32 vertex indices, counter-clockwise seen from outside (read-only view)
normals, colors (linear RGB), directions (the hair direction field): (V, 3) float32 views or None
hair_mask   (V,) float32 view or None; scalars: dict name -> (V,) float32 (copies)
unit        "mm", "cm", "m", "in" or "unknown"

TriMesh(vertices, faces, ...) copies and raises InvalidArgument for face
indices out of range.)")
      .def(py::init(&make_mesh), py::arg("vertices") = py::none(), py::arg("faces") = py::none(),
           py::arg("normals") = py::none(), py::arg("colors") = py::none(), py::arg("directions") = py::none(),
           py::arg("hair_mask") = py::none(), py::arg("scalars") = py::none(), py::arg("unit") = "unknown")
      .def_property_readonly(
          "vertices", [](py::object self) { auto& t = self.cast<TriMesh&>(); return view_array(reinterpret_cast<float*>(t.positions.data()), t.positions.size(), 3, self, true); })
      .def_property_readonly(
          "faces", [](py::object self) { auto& t = self.cast<TriMesh&>(); return view_array(reinterpret_cast<std::uint32_t*>(t.faces.data()), t.faces.size(), 3, self, false); })
      .def_property(
          "normals", [](py::object self) { return optional_view(self.cast<TriMesh&>().normals, 3, self); },
          [](TriMesh& t, py::handle v) { assign_rows(t.normals, v, t.num_vertices(), 3, "normals"); })
      .def_property(
          "colors", [](py::object self) { return optional_view(self.cast<TriMesh&>().colors, 3, self); },
          [](TriMesh& t, py::handle v) { assign_rows(t.colors, v, t.num_vertices(), 3, "colors"); })
      .def_property(
          "directions", [](py::object self) { return optional_view(self.cast<TriMesh&>().directions, 3, self); },
          [](TriMesh& t, py::handle v) { assign_rows(t.directions, v, t.num_vertices(), 3, "directions"); })
      .def_property(
          "hair_mask", [](py::object self) { return optional_view(self.cast<TriMesh&>().hair_mask, 1, self); },
          [](TriMesh& t, py::handle v) { assign_rows(t.hair_mask, v, t.num_vertices(), 1, "hair_mask"); })
      .def_property_readonly("scalars",
                             [](const TriMesh& t) {
                               py::dict out;
                               for (const NamedScalars& s : t.scalars)
                                 out[py::str(s.name)] = py::array_t<float>(py::ssize_t(s.values.size()), s.values.data());
                               return out;
                             })
      .def_property(
          "unit", [](const TriMesh& t) { return std::string(unit_name(t.unit)); },
          [](TriMesh& t, const std::string& u) { t.unit = unit_from(u); })
      .def_property_readonly("num_vertices", &TriMesh::num_vertices)
      .def_property_readonly("num_faces", &TriMesh::num_faces)
      .def("area", &TriMesh::area, "Sum of the face areas, in unit^2.")
      .def("signed_volume", &TriMesh::signed_volume, "Enclosed volume, positive for outward faces, in unit^3.")
      .def(
          "bounds",
          [](const TriMesh& t) {
            const auto [lo, hi] = t.bounds();
            return py::make_tuple(vec3_array(lo.cast<double>()), vec3_array(hi.cast<double>()));
          },
          "(min, max) corners of the axis-aligned bounds.")
      .def("compute_vertex_normals", &TriMesh::compute_vertex_normals, "Area-weighted vertex normals into normals.")
      .def("append", &TriMesh::append, py::arg("other"),
           "Appends other's vertices and faces (attributes present in both are kept).")
      .def("validate", &TriMesh::validate, "Raises InvalidData for bad indices, sizes or non-finite positions.")
      .def("copy", [](const TriMesh& t) { return TriMesh(t); })
      .def("__copy__", [](const TriMesh& t) { return TriMesh(t); })
      .def("__deepcopy__", [](const TriMesh& t, py::handle) { return TriMesh(t); }, py::arg("memo"))
      .def("__eq__", [](const TriMesh& a, const TriMesh& b) { return a == b; }, py::is_operator())
      .def("__repr__", [](const TriMesh& t) {
        return "<hairfab.TriMesh " + std::to_string(t.num_vertices()) + " vertices, " +
               std::to_string(t.num_faces()) + " faces, unit " + std::string(unit_name(t.unit)) + ">";
      });
}

CameraModel camera_model_from(const std::string& name) {
  const auto model = parse_camera_model(name);
  if (!model)
    throw InvalidArgument("model", "expects SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL or OPENCV, got '" + name + "'");
  return *model;
}

void bind_camera_classes(py::module_& m) {
  py::class_<Camera>(m, "Camera", R"(A calibrated camera (core/camera.h, COLMAP's conventions).

Intrinsics: model ("SIMPLE_PINHOLE", "PINHOLE", "SIMPLE_RADIAL", "RADIAL",
"OPENCV"), width and height in pixels, fx, fy, cx, cy in pixels, distortion
k1, k2, p1, p2 (each model uses its own, COLMAP's formulas); K is the 3x3 matrix.
Extrinsics (world to camera, x_cam = R x_world + t): R (3, 3), t (3,),
float64 copies. The centre of the top-left pixel is (0.5, 0.5).)")
      .def(py::init([](const std::string& model, int width, int height, double fx, std::optional<double> fy, double cx,
                       double cy, double k1, py::handle R, py::handle t, double k2, double p1, double p2) {
             Camera c;
             c.model = camera_model_from(model);
             c.width = width;
             c.height = height;
             c.fx = fx;
             c.fy = fy.value_or(fx);
             c.cx = cx;
             c.cy = cy;
             c.k1 = k1;
             c.k2 = k2;
             c.p1 = p1;
             c.p2 = p2;
             if (!R.is_none()) c.rotation = mat3_from(R, "R");
             if (!t.is_none()) c.translation = vec3_from(t, "t");
             return c;
           }),
           py::arg("model") = "PINHOLE", py::arg("width") = 0, py::arg("height") = 0, py::arg("fx") = 0.0,
           py::arg("fy") = py::none(), py::arg("cx") = 0.0, py::arg("cy") = 0.0, py::arg("k1") = 0.0,
           py::arg("R") = py::none(), py::arg("t") = py::none(), py::arg("k2") = 0.0, py::arg("p1") = 0.0,
           py::arg("p2") = 0.0)
      .def_static(
          "look_at",
          [](py::handle eye, py::handle target, py::handle up, double fov, int width, int height) {
            return Camera::look_at(vec3_from(eye, "eye"), vec3_from(target, "target"), vec3_from(up, "up"), fov, width,
                                   height);
          },
          py::arg("eye"), py::arg("target"), py::arg("up") = py::make_tuple(0, 1, 0), py::arg("fov") = 30.0,
          py::arg("width") = 640, py::arg("height") = 480,
          "A pinhole camera at eye looking at target; fov is the vertical field of view in degrees.")
      .def_property(
          "model", [](const Camera& c) { return std::string(camera_model_name(c.model)); },
          [](Camera& c, const std::string& name) { c.model = camera_model_from(name); })
      .def_readwrite("width", &Camera::width)
      .def_readwrite("height", &Camera::height)
      .def_readwrite("fx", &Camera::fx)
      .def_readwrite("fy", &Camera::fy)
      .def_readwrite("cx", &Camera::cx)
      .def_readwrite("cy", &Camera::cy)
      .def_readwrite("k1", &Camera::k1)
      .def_readwrite("k2", &Camera::k2)
      .def_readwrite("p1", &Camera::p1)
      .def_readwrite("p2", &Camera::p2)
      .def_property(
          "K",
          [](const Camera& c) {
            Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
            k(0, 0) = c.fx, k(1, 1) = c.fy, k(0, 2) = c.cx, k(1, 2) = c.cy;
            return mat3_array(k);
          },
          [](Camera& c, py::handle value) {
            const Eigen::Matrix3d k = mat3_from(value, "K");
            if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1)
              throw InvalidArgument("K", "expects [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
            c.fx = k(0, 0), c.fy = k(1, 1), c.cx = k(0, 2), c.cy = k(1, 2);
          },
          "The 3x3 intrinsic matrix [[fx, 0, cx], [0, fy, cy], [0, 0, 1]].")
      .def_property(
          "R", [](const Camera& c) { return mat3_array(c.rotation); },
          [](Camera& c, py::handle v) { c.rotation = mat3_from(v, "R"); }, "World-to-camera rotation (3, 3).")
      .def_property(
          "t", [](const Camera& c) { return vec3_array(c.translation); },
          [](Camera& c, py::handle v) { c.translation = vec3_from(v, "t"); }, "World-to-camera translation (3,).")
      .def_property_readonly("center", [](const Camera& c) { return vec3_array(c.center()); },
                             "Camera centre in world coordinates, -R^T t.")
      .def(
          "project",
          [](const Camera& c, py::handle points) {
            const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
            if (!p || p.ndim() != 2 || p.shape(1) != 3) throw InvalidArgument("points", "expects an (N, 3) array");
            py::array_t<double> out({p.shape(0), py::ssize_t(2)});
            double* o = out.mutable_data();
            for (py::ssize_t i = 0; i < p.shape(0); ++i) {
              const auto px = c.project({p.at(i, 0), p.at(i, 1), p.at(i, 2)});
              o[2 * i] = px ? px->x() : std::nan("");
              o[2 * i + 1] = px ? px->y() : std::nan("");
            }
            return out;
          },
          py::arg("points"), "Pixels (N, 2) of world points (N, 3); NaN for points behind the camera.")
      .def("validate", &Camera::validate, "Raises InvalidArgument naming the field.")
      .def("__repr__", [](const Camera& c) {
        return "<hairfab.Camera " + std::string(camera_model_name(c.model)) + " " + std::to_string(c.width) + "x" +
               std::to_string(c.height) + " f=" + std::to_string(c.fx) + ">";
      });

  py::class_<View>(m, "View", "One calibrated view of a scene: camera, image_name, mask_name.")
      .def(py::init([](const Camera& camera, const std::string& image_name, const std::string& mask_name) {
             return View{camera, image_name, mask_name};
           }),
           py::arg("camera") = Camera{}, py::arg("image_name") = "", py::arg("mask_name") = "")
      .def_readwrite("camera", &View::camera)
      .def_readwrite("image_name", &View::image_name)
      .def_readwrite("mask_name", &View::mask_name)
      .def("__repr__", [](const View& v) { return "<hairfab.View " + v.image_name + ">"; });

  py::class_<Scene>(m, "Scene", "Calibrated views of one capture (a COLMAP model on disk).")
      .def(py::init([](std::vector<View> views) { return Scene{std::move(views)}; }),
           py::arg("views") = std::vector<View>{})
      .def_property(
          "views", [](const Scene& s) { return s.views; },
          [](Scene& s, std::vector<View> views) { s.views = std::move(views); }, "The views (a list of copies).")
      .def("__len__", [](const Scene& s) { return s.views.size(); })
      .def("__getitem__",
           [](const Scene& s, std::int64_t i) {
             const auto n = std::int64_t(s.views.size());
             if (i < 0) i += n;
             if (i < 0 || i >= n) throw py::index_error("view index out of range");
             return s.views[std::size_t(i)];
           })
      .def("append", [](Scene& s, const View& v) { s.views.push_back(v); }, py::arg("view"))
      .def("__repr__", [](const Scene& s) { return "<hairfab.Scene " + std::to_string(s.views.size()) + " views>"; });
}

}  // namespace

void bind_core(py::module_& m) {
  bind_strands_class(m);
  bind_mesh_class(m);
  bind_camera_classes(m);
}

}  // namespace hairfab::python
