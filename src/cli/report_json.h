// JSON forms of the library's reports (hairfab check --json, hairfab
// printable --report, hairfab compare --json). Keys are the reports' field
// names.
#pragma once

#include <nlohmann/json.hpp>

#include "hairfab/geometry/printability.h"
#include "hairfab/printable/make_printable.h"
#include "hairfab/printable/metrics.h"

namespace hairfab::cli {

nlohmann::ordered_json to_json(const PrintabilityReport& report);
nlohmann::ordered_json to_json(const FidelityMetrics& metrics);
nlohmann::ordered_json to_json(const PrintableReport& report);

// Prints "key value" lines of a flat JSON object (nested objects indented).
void print_json_table(const nlohmann::ordered_json& j, int indent = 2);

}  // namespace hairfab::cli
