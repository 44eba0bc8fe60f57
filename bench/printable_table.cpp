// The comparison table of docs/printable.md: every method of hairfab
// printable, and each baseline at two resolutions, on every hair file of
// ../shared/data/hair (on the head it was grown on, where the data has one)
// and on procedural hairstyles on the parametric head (five styles at 2k,
// 5k and 10k strands, a sparse 300-strand one and a 50k-strand fur).
//
// Every method gets the same input, all strands; Chen et al.'s metric is
// reported on all strands and on the strands its eq. 1 filter keeps (the
// paper's own evaluation set). Per run: printable (check_printability,
// one shell), shells, faces, mean/std of the strand-point-to-surface
// distance (mm at print size), coverage (strand points inside or within
// the 0.8 mm wall), the reverse mean (surface to strands: invented hair),
// direction agreement, seconds and stages. A summary line per method counts
// the inputs it wins: printable, one shell, faces within 10 % of the target,
// std and mean no worse than both strong baselines, coverage >= 99 %,
// reverse mean no worse than both strong baselines, direction >= 0.9.
// Prints Markdown; `--json FILE` also writes the raw rows.
//
//   build/bench/printable_table [--quick] [--only CONFIG[,...]] [--inputs NAME[,...]]
//                               [--shard K/N] [--json rows.json] > table.md
//   build/bench/printable_table --from-json rows0.json,rows1.json > table.md
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/spatial/parametric_head.h"
#include "hairfab/strands/hairstyle_generator.h"
#include "hairfab/util/log.h"

namespace {

using namespace hairfab;

struct Input {
  std::string name;
  Strands strands;
  std::optional<TriMesh> head;
  std::string head_name;
};

std::vector<Input> inputs(bool quick) {
  std::vector<Input> in;
  const std::filesystem::path dir = std::filesystem::path(HAIRFAB_SHARED_DATA);
  // Each shared hairstyle once (Bangs_100 comes in five formats), with the
  // head it was grown on: the roots lie on it (median root-vertex distance
  // under 2 % of the hairstyle's size). ratboy_mohawk and testhair1 have
  // none in the data.
  const std::pair<const char*, const char*> files[] = {{"harolongo.data", "wig_head.obj"},
                                                       {"sintel.tfx", "sintel_head.obj"},
                                                       {"ratboy_mohawk.tfx", nullptr},
                                                       {"testhair1.tfx", nullptr},
                                                       {"Bangs_100.data", "Bangs_head.ply"}};
  for (const auto& [hair, head] : files) {
    if (!std::filesystem::exists(dir / hair)) continue;
    Input i{hair, io::read_strands(dir / hair), std::nullopt, "-"};
    if (head && std::filesystem::exists(dir / head)) i.head = io::read_mesh(dir / head), i.head_name = head;
    in.push_back(std::move(i));
  }
  const ParametricHead head;
  const TriMesh head_mesh = head.mesh(64);
  const std::pair<HairStyle, const char*> styles[] = {{HairStyle::kStraight, "straight"},
                                                      {HairStyle::kWavy, "wavy"},
                                                      {HairStyle::kCurly, "curly"},
                                                      {HairStyle::kShort, "short"},
                                                      {HairStyle::kLong, "long"}};
  const std::size_t counts[] = {2'000, 5'000, 10'000, 10'000};
  auto generated = [&](HairStyle style, const char* name, std::size_t count, std::uint64_t seed) {
    HairstyleOptions o;
    o.style = style;
    o.count = count;
    o.seed = seed;
    in.push_back({std::string(name) + "-" + (count >= 1000 ? std::to_string(count / 1000) + "k" : std::to_string(count)) +
                      "-s" + std::to_string(seed),
                  generate_hairstyle(o, head), head_mesh, "parametric"});
  };
  for (const auto& [style, name] : styles)
    for (int k = 0; k < (quick ? 1 : 4); ++k) generated(style, name, counts[quick ? 2 : k], 100 + k);
  if (!quick) {
    generated(HairStyle::kWavy, "wavy", 300, 200);       // a sparse capture
    generated(HairStyle::kShort, "short", 50'000, 300);  // dense fur
  }
  return in;
}

// A configuration of the table: a method with its options.
struct Config {
  std::string name;
  PrintableOptions options;
  bool strong_baseline = false, paper_baseline = false;
};

std::vector<Config> configs() {
  std::vector<Config> c;
  PrintableOptions o;
  o.method = PrintableMethod::kChen;
  c.push_back({"chen", o});
  o.chen.scalp_offset.distance = ScalpDistance::kNormalised;
  c.push_back({"chen-normalised", o});
  o = {};
  o.method = PrintableMethod::kWrap;
  c.push_back({"wrap", o});
  for (const double divisions : {100.0, 200.0}) {
    const bool strong = divisions == 200.0;
    const std::string suffix = strong ? "-strong" : "-paper";
    o = {};
    o.method = PrintableMethod::kVoxel;
    o.voxel.grid.diagonal_divisions = divisions;
    c.push_back({"voxel" + suffix, o, strong, !strong});
    o = {};
    o.method = PrintableMethod::kSdf;
    o.sdf.grid.diagonal_divisions = divisions;
    c.push_back({"sdf" + suffix, o, strong, !strong});
  }
  return c;
}

std::string fmt(double v, const char* f = "%.3f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// One row's measurements, from its JSON (printable false when it failed).
struct Row {
  bool printable = false;
  std::size_t faces = 0;
  double mean = 0, std = 0, std_filtered = 0, covered = 0, reverse = 0, direction = -1;
};

Row row_of(const nlohmann::ordered_json& j) {
  Row r;
  r.printable = j.value("printable", false);
  if (!r.printable) return r;
  r.faces = j["faces"];
  r.mean = j["mean_mm"], r.std = j["std_mm"], r.std_filtered = j["filtered_std_mm"];
  r.covered = j["covered_fraction"], r.reverse = j["mean_reverse_mm"], r.direction = j["direction_agreement"];
  return r;
}

// Runs every config on the inputs of this shard (index % shards == shard).
// `names`: ",a,b," or empty for every input.
nlohmann::ordered_json run_rows(const std::vector<Config>& run, bool quick, int shard, int shards,
                                const std::string& names) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const std::vector<Input> all = inputs(quick);
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (int(k % std::size_t(shards)) != shard) continue;
    if (!names.empty() && names.find("," + all[k].name + ",") == std::string::npos) continue;
    const Input& input = all[k];
    const Strands filtered = chen_filter_strands(input.strands, ChenOptions{});
    for (const Config& config : run) {
      PrintableReport r;
      nlohmann::ordered_json row;
      row["index"] = k;  // the input's place in the table (shards interleave)
      row["input"] = input.name;
      row["head"] = input.head_name;
      row["strands"] = input.strands.num_strands();
      row["filtered_strands"] = filtered.num_strands();
      row["method"] = config.name;
      bool one_solid = false;
      try {
        const TriMesh mesh =
            make_printable(input.strands, input.head ? &*input.head : nullptr, config.options, &r);
        const double mm = r.mm_per_unit;
        FidelityOptions fo = config.options.fidelity;
        fo.coverage_distance = config.options.min_wall_mm / mm;
        const FidelityMetrics on_filtered = measure_fidelity(mesh, filtered, fo);
        one_solid = r.check.shells == 1;
        row["shells"] = r.check.shells;
        row["dropped_shells"] = r.run.counter("dropped_shells");
        row["faces"] = mesh.num_faces();
        row["mean_mm"] = r.fidelity->mean_distance * mm;
        row["std_mm"] = r.fidelity->std_distance * mm;
        row["filtered_mean_mm"] = on_filtered.mean_distance * mm;
        row["filtered_std_mm"] = on_filtered.std_distance * mm;
        row["covered_fraction"] = r.fidelity->covered_fraction;
        row["mean_reverse_mm"] = r.fidelity->mean_reverse * mm;
        row["direction_agreement"] = r.fidelity->direction_agreement;
        row["hausdorff_mm"] = r.fidelity->hausdorff * mm;
      } catch (const Error& e) {
        row["error"] = e.what();
      }
      row["printable"] = one_solid;
      row["seconds"] = r.total_seconds;
      for (const StageTime& stage : r.run.stages) row["stages"].push_back({stage.name, stage.seconds});
      std::fprintf(stderr, "%s / %s: %s, %.1f s%s%s\n", input.name.c_str(), config.name.c_str(),
                   one_solid ? "printable" : "FAILED", r.total_seconds, row.contains("error") ? ": " : "",
                   row.contains("error") ? std::string(row["error"]).c_str() : "");
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

// The Markdown table and the summary of rows (grouped by input, in order).
void print_table(const nlohmann::ordered_json& rows, const std::vector<Config>& run) {
  std::printf("| input | head | strands | method | printable | shells (dropped) | faces | mean mm | std mm | "
              "filtered mean mm | filtered std mm | covered %% | reverse mm | direction | seconds | stages (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, Row>> by_input;
  std::map<std::string, int> ok, won, total, chen_reproduced;
  std::map<std::string, double> seconds;
  for (const auto& j : rows) {
    const std::string input = j["input"], method = j["method"];
    if (!by_input.count(input)) order.push_back(input);
    by_input[input][method] = row_of(j);
    ++total[method];
    seconds[method] += double(j["seconds"]);
    std::string cells = "- | - | - | - | - | - | - | - | - | -", stages;
    if (j.contains("faces")) {
      cells = std::to_string(int(j["shells"])) + " (" + std::to_string(int(j["dropped_shells"])) + ") | " +
              std::to_string(int(j["faces"])) + " | " + fmt(j["mean_mm"]) + " | " + fmt(j["std_mm"]) + " | " +
              fmt(j["filtered_mean_mm"]) + " | " + fmt(j["filtered_std_mm"]) + " | " +
              fmt(100.0 * double(j["covered_fraction"]), "%.2f") + " | " + fmt(j["mean_reverse_mm"]) + " | " +
              fmt(j["direction_agreement"]);
    }
    if (j.contains("stages"))
      for (const auto& st : j["stages"])
        stages += (stages.empty() ? "" : ", ") + std::string(st[0]) + " " + fmt(st[1], "%.2f");
    if (j.value("printable", false)) ++ok[method];
    std::printf("| %s | %s | %d | %s | %s | %s | %.2f | %s |\n", input.c_str(), std::string(j["head"]).c_str(),
                int(j["strands"]), method.c_str(), j.value("printable", false) ? "yes" : "**no**", cells.c_str(),
                double(j["seconds"]), stages.c_str());
  }
  // Wins against the strong baselines; Chen's reproduction target against
  // the paper-like ones (std no worse than both, Fig. 10).
  auto no_worse = [](const Row& r, const std::vector<const Row*>& base, double Row::*field) {
    for (const Row* b : base)
      if (b && r.*field > b->*field) return false;
    return true;
  };
  const double target_faces = double(PrintableOptions{}.remeshing.target_faces);
  for (const std::string& input : order) {
    std::map<std::string, Row>& rows_of = by_input[input];
    std::vector<const Row*> strong, paper;
    for (const Config& c : run) {
      const auto it = rows_of.find(c.name);
      const Row* row = it != rows_of.end() && it->second.printable ? &it->second : nullptr;
      if (c.strong_baseline) strong.push_back(row);
      if (c.paper_baseline) paper.push_back(row);
    }
    for (const Config& c : run) {
      const auto it = rows_of.find(c.name);
      if (it == rows_of.end() || !it->second.printable) continue;
      const Row& row = it->second;
      const bool faces_ok = std::abs(double(row.faces) / target_faces - 1.0) <= 0.1;
      if (faces_ok && no_worse(row, strong, &Row::std) && no_worse(row, strong, &Row::mean) &&
          no_worse(row, strong, &Row::reverse) && row.covered >= 0.99 && row.direction >= 0.9)
        ++won[c.name];
      if (c.options.method == PrintableMethod::kChen && no_worse(row, paper, &Row::std_filtered))
        ++chen_reproduced[c.name];
    }
  }
  const int inputs_count = int(order.size());
  std::printf("\n| method | printable, one shell | inputs won | mean seconds |\n|---|---|---|---|\n");
  for (const Config& c : run)
    std::printf("| %s | %d / %d | %d / %d | %.2f |\n", c.name.c_str(), ok[c.name], total[c.name], won[c.name],
                inputs_count, total[c.name] ? seconds[c.name] / total[c.name] : 0.0);
  std::printf("\nWon: printable, one shell, faces within 10 %% of %zu, std, mean and reverse mean no worse "
              "than both strong baselines, covered >= 99 %%, direction >= 0.9.\n",
              PrintableOptions{}.remeshing.target_faces);
  for (const Config& c : run)
    if (c.options.method == PrintableMethod::kChen)
      std::printf("%s: std on the filtered strands no worse than both paper-like baselines on %d / %d inputs.\n",
                  c.name.c_str(), chen_reproduced[c.name], inputs_count);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int shard = 0, shards = 1;
  std::string json_path, only, from_json, names;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json_path = argv[++i];
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = std::string(",") + argv[++i] + ",";
    else if (!std::strcmp(argv[i], "--from-json") && i + 1 < argc) from_json = argv[++i];
    else if (!std::strcmp(argv[i], "--inputs") && i + 1 < argc) names = std::string(",") + argv[++i] + ",";
    else if (!std::strcmp(argv[i], "--shard") && i + 1 < argc &&
             std::sscanf(argv[++i], "%d/%d", &shard, &shards) == 2 && shards > 0 && shard >= 0 && shard < shards) {
    } else {
      std::fprintf(stderr,
                   "usage: printable_table [--quick] [--only CONFIG[,...]] [--inputs NAME[,...]] [--shard K/N] [--json FILE]\n"
                   "       printable_table --from-json FILE[,FILE...]   (the table of saved rows; a later\n"
                   "                                                    row replaces an earlier one of the\n"
                   "                                                    same input and method)\n");
      return 2;
    }
  }
  set_log_level(LogLevel::kError);
  std::vector<Config> run;
  for (Config& c : configs())
    if (only.empty() || only.find("," + c.name + ",") != std::string::npos) run.push_back(std::move(c));
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  if (!from_json.empty()) {
    std::stringstream files(from_json);
    for (std::string f; std::getline(files, f, ',');) {
      std::ifstream in(f);
      if (!in) {
        std::fprintf(stderr, "printable_table: cannot read %s\n", f.c_str());
        return 1;
      }
      for (auto& row : nlohmann::ordered_json::parse(in)) rows.push_back(std::move(row));
    }
  } else {
    rows = run_rows(run, quick, shard, shards, names);
  }
  // The last row of each input and method (a rerun replaces a row).
  {
    std::map<std::pair<std::string, std::string>, std::size_t> last;
    for (std::size_t i = 0; i < rows.size(); ++i) last[{rows[i]["input"], rows[i]["method"]}] = i;
    nlohmann::ordered_json kept = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (last[{rows[i]["input"], rows[i]["method"]}] == i) kept.push_back(rows[i]);
    rows = std::move(kept);
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& a, const auto& b) { return a.value("index", 0) < b.value("index", 0); });
  print_table(rows, run);
  if (!json_path.empty()) std::ofstream(json_path) << rows.dump(2) << "\n";
  return 0;
}
