// The evaluation table of docs/stylize.md: Echevarria et al. 2014's
// stylization against the two plain colorizations of its Fig. 6 (single best
// view; foreshortening-weighted average of all views), on synthetic ring8
// captures (the paper's eight views: front, back and sides at two
// elevations) of generated hairstyles on the parametric head and of the
// shared sintel and harolongo hair on their heads. The proxy is what
// `hairfab printable --method wrap --merge-head` makes of the strands; its
// direction field (the strands' own tangents around each vertex, Chen et al.
// sec. 5) is the ground truth of the flow metric. Metrics:
// stylize/stylize_metrics.h. Printable: check_printability at print size and,
// when installed, PrusaSlicer's own manifold verdict on the written STL.
//
//   build/bench/stylize_table [--quick] [--res 648x432] [--inputs NAME,...] [--set PATH=VALUE ...]
//                             [--json rows.json] > table.md
// (--set: a StylizeMeshOptions field, as `hairfab stylize --set`.)
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hairfab/core/mesh_topology.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/render/capture_rig.h"
#include "hairfab/render/hair_scene.h"
#include "hairfab/render/synthetic_capture.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/stylize/stylize_mesh.h"
#include "hairfab/stylize/stylize_metrics.h"
#include "hairfab/testing/external_clients.h"
#include "hairfab/util/log.h"
#include "hairfab/util/options.h"
#include "hairfab/util/timer.h"

namespace {

using namespace hairfab;

struct Input {
  std::string name;
  Strands strands;
  std::optional<TriMesh> head;
};

std::vector<Input> inputs(bool quick, const std::vector<std::string>& only) {
  std::vector<Input> in;
  auto wanted = [&](const std::string& name) {
    return only.empty() || std::find(only.begin(), only.end(), name) != only.end();
  };
  const ParametricHead head;
  const TriMesh head_mesh = head.mesh(64);
  const std::pair<HairStyle, const char*> styles[] = {
      {HairStyle::kStraight, "straight-10k"}, {HairStyle::kWavy, "wavy-10k"}, {HairStyle::kCurly, "curly-10k"}};
  for (const auto& [style, name] : styles) {
    if (!wanted(name)) continue;
    HairstyleOptions o;
    o.style = style;
    o.count = quick ? 3'000 : 10'000;
    std::string label = name;
    if (quick) label.replace(label.find("10k"), 3, "3k");
    in.push_back({label, generate_hairstyle(o, head), head_mesh});
  }
  const std::filesystem::path dir = std::filesystem::path(HAIRFAB_SHARED_DATA);
  const std::pair<const char*, const char*> files[] = {{"sintel.tfx", "sintel_head.obj"},
                                                       {"harolongo.data", "wig_head.obj"}};
  for (const auto& [hair, head_file] : files) {
    if (quick || !wanted(hair) || !std::filesystem::exists(dir / hair)) continue;
    Input i{hair, io::read_strands(dir / hair), std::nullopt};
    if (std::filesystem::exists(dir / head_file)) i.head = io::read_mesh(dir / head_file);
    in.push_back(std::move(i));
  }
  return in;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = std::min(s.find(',', start), s.size());
    if (comma > start) out.push_back(s.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int width = 648, height = 432;
  std::string json_path;
  std::vector<std::string> only;
  StylizeMeshOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--res" && i + 1 < argc) std::sscanf(argv[++i], "%dx%d", &width, &height);
    else if (a == "--inputs" && i + 1 < argc) only = split(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--set" && i + 1 < argc) {
      const std::string item = argv[++i];
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "--set expects PATH=VALUE, got %s\n", item.c_str());
        return 2;
      }
      set_field(options, item.substr(0, eq), item.substr(eq + 1));
    }
    else {
      std::fprintf(stderr, "usage: stylize_table [--quick] [--res WxH] [--inputs NAME,...] [--set PATH=VALUE] [--json FILE]\n");
      return 2;
    }
  }
  set_log_level(LogLevel::kWarning);
  const bool prusa = testing::program_available("prusa-slicer");
  nlohmann::json rows = nlohmann::json::array();
  std::printf("| input | hair vertices | views | flow error (deg): stylized / average / best view | "
              "seam jump: stylized / average / best view | gradient energy: stylized / average / best view | "
              "printable | PrusaSlicer manifold | proxy s | stylize s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (Input& input : inputs(quick, only)) try {
    std::fprintf(stderr, "%s: capture ...\n", input.name.c_str());
    const HairScene scene(input.strands, input.head ? &*input.head : nullptr);
    const auto [lo, hi] = scene.bounds();
    CaptureRigOptions rig_options;
    rig_options.width = width, rig_options.height = height;
    const Scene rig = make_capture_rig(CaptureRig::kRing8, lo.cast<double>(), hi.cast<double>(), rig_options);
    std::vector<Camera> cameras;
    for (const View& v : rig.views) cameras.push_back(v.camera);
    std::vector<Image> photos(cameras.size()), masks(cameras.size());
    render_synthetic_capture(scene, rig, {}, [&](std::size_t j, const SyntheticView& view) {
      Image srgb = view.color;  // as a PNG stores it
      for (float& x : srgb.data) x = linear_to_srgb(std::clamp(x, 0.f, 1.f));
      photos[j] = std::move(srgb);
      masks[j] = view.mask;
    });
    std::fprintf(stderr, "%s: proxy ...\n", input.name.c_str());
    Timer proxy_timer;
    PrintableOptions po;
    po.method = PrintableMethod::kWrap;
    // The head joins the proxy when it is a closed solid (sintel's is open:
    // the hair alone is the proxy then, all of it hair).
    po.merge_head = input.head && MeshTopology(*input.head).is_closed() &&
                    MeshTopology(*input.head).is_edge_manifold();
    po.measure = false;
    const TriMesh proxy = make_printable(input.strands, input.head ? &*input.head : nullptr, po);
    const double proxy_seconds = proxy_timer.seconds();
    std::fprintf(stderr, "%s: stylize (%zu vertices) ...\n", input.name.c_str(), proxy.num_vertices());
    const StylizeMeshResult r = stylize_mesh(proxy, cameras, photos, masks, options);
    TriMesh plain_mesh = proxy;
    plain_mesh.compute_vertex_normals();
    const StylizeMetrics stylized =
        measure_stylization(plain_mesh, r.mesh.colors, proxy.directions, r.views, r.tensors, r.hair);
    const StylizeMetrics average =
        measure_stylization(plain_mesh, plain_vertex_colors(r.views, photos, PlainColoring::kAverage),
                            proxy.directions, r.views, r.tensors, r.hair);
    const StylizeMetrics best =
        measure_stylization(plain_mesh, plain_vertex_colors(r.views, photos, PlainColoring::kBestView),
                            proxy.directions, r.views, r.tensors, r.hair);
    std::string manifold = "not installed";
    if (prusa) {
      const std::filesystem::path stl = std::filesystem::temp_directory_path() / ("stylize_table_" + input.name + ".stl");
      io::write_mesh(r.mesh, stl);
      const std::optional<bool> m = testing::prusa_slicer_manifold(stl.string());
      manifold = m ? (*m ? "yes" : "no") : "failed";
      std::filesystem::remove(stl);
    }
    const bool printable = r.report.check.printable();
    std::printf("| %s | %lld | %zu | %.1f / %.1f / %.1f | %.2f / %.2f / %.2f | %.2e / %.2e / %.2e | %s | %s | %.1f | %.1f |\n",
                input.name.c_str(), static_cast<long long>(r.report.run.counter("hair_vertices")), cameras.size(),
                stylized.flow_error_deg, average.flow_error_deg, best.flow_error_deg, stylized.seam_jump,
                average.seam_jump, best.seam_jump, stylized.gradient_energy, average.gradient_energy,
                best.gradient_energy, printable ? "yes" : "no", manifold.c_str(), proxy_seconds,
                r.report.total_seconds);
    std::fflush(stdout);
    nlohmann::json row;
    row["input"] = input.name;
    row["stylized"] = {{"flow_error_deg", stylized.flow_error_deg}, {"seam_jump", stylized.seam_jump},
                       {"gradient_energy", stylized.gradient_energy}};
    row["average"] = {{"flow_error_deg", average.flow_error_deg}, {"seam_jump", average.seam_jump},
                      {"gradient_energy", average.gradient_energy}};
    row["best_view"] = {{"flow_error_deg", best.flow_error_deg}, {"seam_jump", best.seam_jump},
                        {"gradient_energy", best.gradient_energy}};
    row["printable"] = printable;
    row["prusa_manifold"] = manifold;
    row["stages"] = nlohmann::json::array();
    for (const StageTime& s : r.report.run.stages) row["stages"].push_back({{"name", s.name}, {"seconds", s.seconds}});
    row["stylize_seconds"] = r.report.total_seconds;
    rows.push_back(row);
  } catch (const std::exception& e) {
    std::printf("| %s | failed: %s | | | | | | | | |\n", input.name.c_str(), e.what());
    std::fflush(stdout);
  }
  if (!json_path.empty()) std::ofstream(json_path) << rows.dump(2) << "\n";
  return 0;
}
