#include "json_table.h"

#include <cstdio>

namespace hairfab::cli {

void print_json_table(const Json& j, int indent) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const Json& v = it.value();
    if (v.is_null() || (v.is_array() && v.empty())) continue;
    if (v.is_object()) {
      std::printf("%*s%s\n", indent, "", it.key().c_str());
      print_json_table(v, indent + 2);
    } else {
      std::printf("%*s%-26s %s\n", indent, "", it.key().c_str(), v.dump().c_str());
    }
  }
}

}  // namespace hairfab::cli
