#include "report_json.h"

#include <cstdio>

namespace hairfab::cli {

nlohmann::ordered_json to_json(const PrintabilityReport& r) {
  nlohmann::ordered_json j;
  j["printable"] = r.printable();
  j["closed"] = r.closed;
  j["edge_manifold"] = r.edge_manifold;
  j["vertex_manifold"] = r.vertex_manifold;
  j["oriented"] = r.oriented;
  j["positive_volume"] = r.positive_volume;
  j["no_self_intersections"] = r.no_self_intersections;
  j["no_degenerate_faces"] = r.no_degenerate_faces;
  j["shells"] = r.shells;
  j["volume"] = r.volume;
  j["area"] = r.area;
  j["boundary_edges"] = r.boundary_edges;
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["non_manifold_vertices"] = r.non_manifold_vertices;
  j["inconsistent_edges"] = r.inconsistent_edges;
  j["degenerate_faces"] = r.degenerate_faces;
  j["self_intersecting_pairs"] = r.self_intersecting_pairs;
  j["thickness_checked"] = r.thickness_checked;
  if (r.thickness_checked) {
    j["thick_enough"] = r.thick_enough;
    j["thin_fraction"] = r.thin_fraction;
    j["unmeasured_fraction"] = r.unmeasured_fraction;
    j["min_thickness_mm"] = r.min_thickness_mm;
    j["mm_per_unit"] = r.mm_per_unit;
  }
  j["problems"] = r.problems;
  return j;
}

nlohmann::ordered_json to_json(const FidelityMetrics& m) {
  nlohmann::ordered_json j;
  j["strand_points"] = m.strand_points;
  j["surface_points"] = m.surface_points;
  j["faces"] = m.faces;
  j["mean_distance"] = m.mean_distance;
  j["std_distance"] = m.std_distance;
  j["max_distance"] = m.max_distance;
  j["mean_reverse_distance"] = m.mean_reverse;
  j["std_reverse_distance"] = m.std_reverse;
  j["max_reverse_distance"] = m.max_reverse;
  j["hausdorff"] = m.hausdorff;
  if (m.direction_agreement >= 0) j["direction_agreement"] = m.direction_agreement;
  j["direction_samples"] = m.direction_samples;
  return j;
}

nlohmann::ordered_json to_json(const PrintableReport& r) {
  nlohmann::ordered_json j;
  j["method"] = std::string(method_name(r.method));
  j["input_strands"] = r.input_strands;
  j["input_points"] = r.input_points;
  j["used_strands"] = r.used_strands;
  j["mm_per_unit"] = r.mm_per_unit;
  if (r.chen) {
    nlohmann::ordered_json c;
    c["filtered_strands"] = r.chen->filtered_strands;
    c["contour_points"] = r.chen->contour_points;
    c["calibration_up"] = r.chen->calibration.up;
    c["calibration_front"] = r.chen->calibration.front;
    c["calibration_detected"] = r.chen->calibration.detected;
    j["chen"] = c;
  }
  j["reconstructed_faces"] = r.reconstructed_faces;
  j["repair"] = {{"merged_vertices", r.repair.merged_vertices},
                 {"removed_degenerate_faces", r.repair.removed_degenerate_faces},
                 {"removed_shells", r.repair.removed_shells},
                 {"reoriented", r.repair.reoriented},
                 {"actions", r.repair.actions}};
  j["check"] = to_json(r.check);
  if (r.fidelity) j["fidelity"] = to_json(*r.fidelity);
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, seconds] : r.stages) stages[name] = stages.value(name, 0.0) + seconds;
  j["stage_seconds"] = stages;
  j["total_seconds"] = r.total_seconds;
  j["notes"] = r.notes;
  return j;
}

void print_json_table(const nlohmann::ordered_json& j, int indent) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.value().is_object()) {
      std::printf("%*s%s\n", indent, "", it.key().c_str());
      print_json_table(it.value(), indent + 2);
    } else if (it.value().is_array() && it.value().empty()) {
      continue;
    } else {
      std::printf("%*s%-26s %s\n", indent, "", it.key().c_str(), it.value().dump().c_str());
    }
  }
}

}  // namespace hairfab::cli
