#include "hairfab/util/json.h"

#include "hairfab/util/atomic_file.h"
#include "hairfab/util/error.h"

namespace hairfab {

namespace {

Json value_json(const ReportValue& value) {
  return std::visit(
      [](const auto& v) -> Json {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, double>)
          return std::isfinite(v) ? Json(v) : Json(nullptr);
        else return Json(v);
      },
      value);
}

std::string leaf_text(const Json& v) {
  if (v.is_null()) return "auto";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();  // numbers (shortest round trip) and booleans
}

}  // namespace

Json to_json(const ReportEvent& event) {
  Json j = Json::object();
  j["code"] = event.code;
  for (const ReportField& f : event.fields) j[f.name] = value_json(f.value);
  return j;
}

Json to_json(const Report& report) {
  Json j = Json::object();
  j["stages"] = to_json(report.stages);
  j["counters"] = to_json(report.counters);
  j["metrics"] = to_json(report.metrics);
  Json events = Json::array();
  for (const ReportEvent& e : report.events) events.push_back(to_json(e));
  j["events"] = events;
  return j;
}

namespace detail {

void flatten_json(const Json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [key, v] : j.items()) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (v.is_object()) {
      flatten_json(v, path, out);
    } else if (v.is_array()) {
      std::string text;
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i].is_structured()) throw_field_error(path, "expects numbers in its list");
        if (i) text += ',';
        text += leaf_text(v[i]);
      }
      out.emplace_back(path, text);
    } else {
      out.emplace_back(path, leaf_text(v));
    }
  }
}

}  // namespace detail

void write_json_file(const Json& j, const std::filesystem::path& path) {
  write_bytes_atomically(path, j.dump(2) + "\n");
}

}  // namespace hairfab
