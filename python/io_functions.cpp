// Reading and writing every strand, mesh, camera and image format
// (io/strand_io.h, io/mesh_io.h, io/colmap.h, io/colmap_binary.h, io/image_io.h,
// io/dir_field.h).
// Paths are str or os.PathLike; the GIL is released while a file is parsed
// or written.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cstring>

#include "bindings.h"
#include "hairfab/io/colmap.h"
#include "hairfab/io/colmap_binary.h"
#include "hairfab/io/dir_field.h"
#include "hairfab/io/image_io.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"

namespace hairfab::python {
namespace {

namespace fs = std::filesystem;

std::optional<io::StrandFormat> strand_format(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  const auto f = io::parse_strand_format(*name);
  if (!f) throw InvalidArgument("format", "expects data, hair, tfx, bin, ply, obj or npy, got '" + *name + "'");
  return f;
}

std::optional<io::MeshFormat> mesh_format(const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  const auto f = io::parse_mesh_format(*name);
  if (!f) throw InvalidArgument("format", "expects ply, obj, stl or 3mf, got '" + *name + "'");
  return f;
}

}  // namespace

void bind_io(py::module_& m) {
  register_options("read_strands", {option_group<io::StrandReadOptions>()});
  register_options("write_strands", {option_group<io::StrandWriteOptions>()});
  register_options("write_mesh", {option_group<io::MeshWriteOptions>()});

  m.def(
      "strand_formats",
      [] {
        std::vector<std::string> out;
        for (io::StrandFormat f : io::all_strand_formats()) out.emplace_back(io::strand_format_name(f));
        return out;
      },
      "Names of the strand formats (the extensions): data, hair, tfx, bin, ply, obj, npy.");
  m.def(
      "mesh_formats", [] { return std::vector<std::string>{"ply", "obj", "stl", "3mf"}; },
      "Names of the mesh formats (the extensions).");

  m.def(
      "read_strands",
      [](const fs::path& path, std::optional<std::string> format, py::kwargs kwargs) {
        const auto f = strand_format(format);
        io::StrandReadOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        py::gil_scoped_release release;
        return io::read_strands(path, f, options);
      },
      py::arg("path"), py::arg("format") = py::none(),
      "Reads strands; the format comes from the extension unless given (options: "
      "hairfab.options('read_strands'), e.g. points_per_strand for point lists). Raises IoError naming the "
      "file and the byte offset or line.");
  m.def(
      "write_strands",
      [](const Strands& strands, const fs::path& path, std::optional<std::string> format, py::kwargs kwargs) {
        const auto f = strand_format(format);
        io::StrandWriteOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        py::gil_scoped_release release;
        io::write_strands(strands, path, f, options);
      },
      py::arg("strands"), py::arg("path"), py::arg("format") = py::none(),
      "Writes strands (options: hairfab.options('write_strands')). Raises InvalidData when the format cannot "
      "hold them (.npy needs equal point counts).");
  m.def(
      "read_mesh",
      [](const fs::path& path, std::optional<std::string> format) {
        const auto f = mesh_format(format);
        py::gil_scoped_release release;
        return io::read_mesh(path, f);
      },
      py::arg("path"), py::arg("format") = py::none(), "Reads a PLY, OBJ, STL or 3MF mesh.");
  m.def(
      "write_mesh",
      [](const TriMesh& mesh, const fs::path& path, std::optional<std::string> format, py::kwargs kwargs) {
        const auto f = mesh_format(format);
        io::MeshWriteOptions options;
        apply_options(options, group_json(split_kwargs(kwargs), ""), "");
        py::gil_scoped_release release;
        io::write_mesh(mesh, path, f, options);
      },
      py::arg("mesh"), py::arg("path"), py::arg("format") = py::none(),
      "Writes a mesh (options: hairfab.options('write_mesh')).");
  m.def(
      "file_content",
      [](const fs::path& path) {
        py::gil_scoped_release release;
        return io::detect_content(path) == io::FileContent::kMesh ? "mesh" : "strands";
      },
      py::arg("path"), "'mesh' or 'strands': what a .ply or .obj file holds.");

  m.def(
      "read_colmap",
      [](const fs::path& dir) {
        py::gil_scoped_release release;
        return io::read_colmap_model(dir);
      },
      py::arg("dir"),
      "Reads a COLMAP model into a Scene: binary (cameras.bin, images.bin) when there, else text "
      "(cameras.txt, images.txt); points3D too when present.");
  m.def(
      "write_colmap",
      [](const Scene& scene, const fs::path& dir) {
        py::gil_scoped_release release;
        io::write_colmap_text(scene, dir);
      },
      py::arg("scene"), py::arg("dir"), "Writes the text model cameras.txt, images.txt, points3D.txt into dir.");
  m.def(
      "read_colmap_binary",
      [](const fs::path& dir) {
        py::gil_scoped_release release;
        return io::read_colmap_binary(dir);
      },
      py::arg("dir"), "Reads a COLMAP binary model (cameras.bin, images.bin, points3D.bin) into a Scene.");
  m.def(
      "write_colmap_binary",
      [](const Scene& scene, const fs::path& dir) {
        py::gil_scoped_release release;
        io::write_colmap_binary(scene, dir);
      },
      py::arg("scene"), py::arg("dir"), "Writes the binary model cameras.bin, images.bin, points3D.bin into dir.");

  m.def(
      "read_image",
      [](const fs::path& path) {
        Image image;
        {
          py::gil_scoped_release release;
          image = io::read_image(path);
        }
        return image_to_array(std::move(image));
      },
      py::arg("path"),
      "Reads a PNG, JPEG or EXR as float32 (H, W) or (H, W, C), RGB order; 8-bit values / 255, no "
      "transfer function applied.");
  m.def(
      "write_image",
      [](py::handle image, const fs::path& path) {
        const Image im = array_to_image(image, "image");
        py::gil_scoped_release release;
        io::write_image(im, path);
      },
      py::arg("image"), py::arg("path"),
      "Writes an (H, W) or (H, W, C) array: PNG/JPEG values clamped to [0, 1] and rounded to 8 bits, EXR as "
      "float32. No transfer function: use hairfab.linear_to_srgb for a linear render.");
  m.def(
      "linear_to_srgb",
      [](py::handle image) {
        Image im = array_to_image(image, "image");
        for (float& v : im.data) v = linear_to_srgb(std::clamp(v, 0.f, 1.f));
        return image_to_array(std::move(im));
      },
      py::arg("image"), "The sRGB encoding (IEC 61966-2-1) of linear values, clamped to [0, 1] first.");

  m.def(
      "read_direction_field",
      [](const fs::path& path) {
        std::vector<Vec3f> d;
        {
          py::gil_scoped_release release;
          d = io::read_direction_field(path);
        }
        py::array_t<float> out({py::ssize_t(d.size()), py::ssize_t(3)});
        if (!d.empty()) std::memcpy(out.mutable_data(), d.data(), d.size() * sizeof(Vec3f));
        return out;
      },
      py::arg("path"), "Reads a .dir direction field (Chen et al.'s database) as (V, 3) float32.");
  m.def(
      "write_direction_field",
      [](py::handle directions, const fs::path& path) {
        const auto a = float_rows(directions, 3, "directions");
        std::vector<Vec3f> d(a.shape(0));
        if (!d.empty()) std::memcpy(static_cast<void*>(d.data()), a.data(), d.size() * sizeof(Vec3f));
        py::gil_scoped_release release;
        io::write_direction_field(d, path);
      },
      py::arg("directions"), py::arg("path"), "Writes (V, 3) directions as a .dir file.");
}

}  // namespace hairfab::python
