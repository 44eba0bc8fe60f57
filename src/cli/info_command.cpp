// hairfab info FILE: statistics of a strand file, a mesh, a COLMAP scene
// folder or an image, human-readable or as JSON.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.h"
#include "hairfab/core/mesh_topology.h"
#include "hairfab/io/colmap.h"
#include "hairfab/io/image_io.h"
#include "hairfab/strands/strand_stats.h"

namespace hairfab::cli {
namespace {

struct InfoOptions {
  StrandInput input;
  bool json = false;
  std::string kind = "auto";
};

nlohmann::ordered_json mesh_info(const TriMesh& m) {
  MeshTopology topo(m);
  std::size_t components = 0;
  topo.face_components(&components);
  auto [lo, hi] = m.bounds();
  nlohmann::ordered_json j;
  j["vertices"] = m.num_vertices();
  j["faces"] = m.num_faces();
  j["unit"] = std::string(unit_name(m.unit));
  j["bbox_min"] = {lo.x(), lo.y(), lo.z()};
  j["bbox_max"] = {hi.x(), hi.y(), hi.z()};
  j["area"] = m.area();
  j["signed_volume"] = m.signed_volume();
  j["components"] = components;
  j["boundary_loops"] = topo.boundary_loops().size();
  j["boundary_edges"] = topo.num_boundary_edges();
  j["non_manifold_edges"] = topo.non_manifold_edges().size();
  j["non_manifold_vertices"] = topo.non_manifold_vertices().size();
  j["inconsistently_oriented_edges"] = topo.num_inconsistently_oriented_edges();
  j["isolated_vertices"] = topo.num_isolated_vertices();
  j["closed_2_manifold"] = topo.is_closed_2_manifold();
  j["euler_characteristic"] = topo.euler_characteristic();
  std::vector<std::string> attrs;
  if (!m.normals.empty()) attrs.push_back("normals");
  if (!m.colors.empty()) attrs.push_back("colors");
  if (!m.directions.empty()) attrs.push_back("directions");
  if (!m.hair_mask.empty()) attrs.push_back("hair_mask");
  for (const auto& s : m.scalars) attrs.push_back(s.name);
  j["attributes"] = attrs;
  return j;
}

void print_json_table(const std::string& title, const nlohmann::ordered_json& j) {
  std::printf("%s\n", title.c_str());
  for (auto it = j.begin(); it != j.end(); ++it)
    std::printf("  %-30s %s\n", it.key().c_str(), it.value().dump().c_str());
}

int run_info(const InfoOptions& o) {
  const std::filesystem::path path = o.input.path;
  if (!std::filesystem::exists(path)) throw IoError(path.string(), "no such file or folder");
  // A COLMAP model folder, binary or text.
  if (std::filesystem::is_directory(path)) {
    Scene scene = io::read_colmap_model(path);
    nlohmann::ordered_json j;
    j["views"] = scene.views.size();
    j["points"] = scene.points.size();
    nlohmann::ordered_json views = nlohmann::ordered_json::array();
    for (const View& v : scene.views) {
      Eigen::Vector3d c = v.camera.center();
      views.push_back({{"image", v.image_name},
                       {"model", std::string(camera_model_name(v.camera.model))},
                       {"size", {v.camera.width, v.camera.height}},
                       {"focal", {v.camera.fx, v.camera.fy}},
                       {"center", {c.x(), c.y(), c.z()}}});
    }
    j["cameras"] = views;
    std::cout << (o.json ? j.dump(2) : "COLMAP scene " + path.string() + "\n" + j.dump(2)) << "\n";
    return 0;
  }
  std::string ext = path.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".exr") {
    Image img = io::read_image(path);
    nlohmann::ordered_json j = {{"width", img.width}, {"height", img.height}, {"channels", img.channels}};
    if (o.json) std::cout << j.dump(2) << "\n";
    else print_json_table("image " + path.string(), j);
    return 0;
  }
  bool mesh = o.kind == "mesh" ||
              (o.kind == "auto" && o.input.flags.from.empty() &&
               io::detect_content(path) == io::FileContent::kMesh);
  if (mesh) {
    nlohmann::ordered_json j = mesh_info(io::read_mesh(path));
    if (o.json) std::cout << j.dump(2) << "\n";
    else print_json_table("mesh " + path.string(), j);
    return 0;
  }
  Strands s = o.input.read();
  StrandStats stats = compute_strand_stats(s);
  if (o.json) {
    nlohmann::ordered_json j;
    j["file"] = path.string();
    j["unit"] = std::string(unit_name(s.unit));
    for (const auto& [name, value] : strand_stats_fields(stats)) j[name] = value;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "strands " << path.string() << "\n" << format_strand_stats(stats, s.unit);
  }
  return 0;
}

}  // namespace

Command make_info_command() {
  auto opts = std::make_shared<InfoOptions>();
  return {"info", "Print statistics of a strand file, mesh, COLMAP folder or image",
          [opts](CLI::App& app) {
            opts->input.add(app, "strand file, mesh, COLMAP model folder (binary, text) or image");
            app.add_flag("--json", opts->json, "Print JSON instead of a table");
            app.add_option("--kind", opts->kind, "What the file holds (default: detect)")
                ->check(CLI::IsMember({"auto", "strands", "mesh"}))
                ->capture_default_str();
            return [opts] { return run_info(*opts); };
          }};
}

}  // namespace hairfab::cli
