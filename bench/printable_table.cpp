// The comparison table of docs/printable.md: every method of hairfab
// printable on the real hair files of ../shared/data/hair and on 20
// procedural hairstyles (straight, wavy, curly, short, long; 4 seeds and
// sizes each). Per run: success (the output passes check_printability),
// Chen et al.'s fidelity (mean/std strand-point-to-surface distance, in mm
// at print size so that inputs of different units compare), faces, seconds
// per stage. Prints Markdown; `--json FILE` also writes the raw rows.
//
//   build/bench/printable_table [--quick] [--json rows.json] > table.md
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hairfab/spatial/parametric_head.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/util/log.h"

namespace {

using namespace hairfab;

struct Input {
  std::string name;
  Strands strands;
};

std::vector<Input> inputs(bool quick) {
  std::vector<Input> in;
  const std::filesystem::path dir = std::filesystem::path(HAIRFAB_SHARED_DATA);
  for (const char* f : {"harolongo.data", "sintel.tfx", "ratboy_mohawk.tfx", "testhair1.tfx"})
    if (std::filesystem::exists(dir / f)) in.push_back({f, io::read_strands(dir / f)});
  const ParametricHead head;
  const std::pair<HairStyle, const char*> styles[] = {{HairStyle::kStraight, "straight"},
                                                      {HairStyle::kWavy, "wavy"},
                                                      {HairStyle::kCurly, "curly"},
                                                      {HairStyle::kShort, "short"},
                                                      {HairStyle::kLong, "long"}};
  const std::size_t counts[] = {2'000, 5'000, 10'000, 10'000};
  for (const auto& [style, name] : styles)
    for (int k = 0; k < (quick ? 1 : 4); ++k) {
      HairstyleOptions o;
      o.style = style;
      o.count = counts[k];
      o.seed = 100 + k;
      in.push_back({std::string(name) + "-" + std::to_string(o.count / 1000) + "k-s" +
                        std::to_string(o.seed),
                    generate_hairstyle(o, head)});
    }
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: printable_table [--quick] [--json FILE]\n");
      return 2;
    }
  }
  set_log_level(LogLevel::kWarning);
  const PrintableMethod methods[] = {PrintableMethod::kChen, PrintableMethod::kWrap,
                                     PrintableMethod::kVoxel, PrintableMethod::kSdf};
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::map<std::string, int> ok, total;
  std::map<std::string, double> seconds;
  int chen_std_best = 0, wrap_std_best = 0, compared = 0;
  std::printf("| input | strands | method | printable | faces | mean mm | std mm | seconds | stages (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const Input& input : inputs(quick)) {
    std::map<std::string, double> std_by_method;
    for (PrintableMethod m : methods) {
      const std::string method(method_name(m));
      PrintableOptions options;
      options.method = m;
      PrintableReport r;
      nlohmann::ordered_json row;
      row["input"] = input.name;
      row["strands"] = input.strands.num_strands();
      row["method"] = method;
      std::string stages, faces = "-", mean = "-", sd = "-", status;
      try {
        const TriMesh mesh = make_printable(input.strands, nullptr, options, &r);
        status = "yes";
        ++ok[method];
        faces = std::to_string(mesh.num_faces());
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.3f", r.fidelity->mean_distance * r.mm_per_unit);
        mean = buf;
        std::snprintf(buf, sizeof buf, "%.3f", r.fidelity->std_distance * r.mm_per_unit);
        sd = buf;
        std_by_method[method] = r.fidelity->std_distance;
        row["faces"] = mesh.num_faces();
        row["mean_mm"] = r.fidelity->mean_distance * r.mm_per_unit;
        row["std_mm"] = r.fidelity->std_distance * r.mm_per_unit;
        row["hausdorff_mm"] = r.fidelity->hausdorff * r.mm_per_unit;
        row["direction_agreement"] = r.fidelity->direction_agreement;
      } catch (const Error& e) {
        status = "**no**";
        row["error"] = e.what();
        std::fprintf(stderr, "%s / %s: %s\n", input.name.c_str(), method.c_str(), e.what());
      }
      ++total[method];
      seconds[method] += r.total_seconds;
      for (const StageTime& stage : r.run.stages) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s%s %.2f", stages.empty() ? "" : ", ", stage.name.c_str(), stage.seconds);
        stages += buf;
        row["stage_seconds"][stage.name] = stage.seconds;
      }
      row["printable"] = status == "yes";
      row["seconds"] = r.total_seconds;
      rows.push_back(row);
      std::printf("| %s | %zu | %s | %s | %s | %s | %s | %.2f | %s |\n", input.name.c_str(),
                  input.strands.num_strands(), method.c_str(), status.c_str(), faces.c_str(),
                  mean.c_str(), sd.c_str(), r.total_seconds, stages.c_str());
      std::fflush(stdout);
    }
    if (std_by_method.count("voxel") && std_by_method.count("sdf")) {
      ++compared;
      const double base = std::min(std_by_method["voxel"], std_by_method["sdf"]);
      if (std_by_method.count("chen") && std_by_method["chen"] <= base) ++chen_std_best;
      if (std_by_method.count("wrap") && std_by_method["wrap"] <= base) ++wrap_std_best;
    }
  }
  std::printf("\n| method | printable | mean seconds |\n|---|---|---|\n");
  for (PrintableMethod m : methods) {
    const std::string method(method_name(m));
    std::printf("| %s | %d / %d | %.2f |\n", method.c_str(), ok[method], total[method],
                total[method] ? seconds[method] / total[method] : 0.0);
  }
  std::printf("\nFidelity std no worse than both baselines: chen on %d / %d inputs, wrap on %d / %d.\n",
              chen_std_best, compared, wrap_std_best, compared);
  if (!json_path.empty()) std::ofstream(json_path) << rows.dump(2) << "\n";
  return 0;
}
