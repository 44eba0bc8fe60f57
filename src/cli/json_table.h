// Plain-text display of a JSON report (hairfab check and compare without
// --json): one "key value" line per field.
#pragma once

#include "hairfab/util/json.h"

namespace hairfab::cli {

// Prints "key value" lines of a JSON object, nested objects indented under
// their key; nulls (values that were not measured) and empty arrays are
// left out.
void print_json_table(const Json& j, int indent = 2);

}  // namespace hairfab::cli
