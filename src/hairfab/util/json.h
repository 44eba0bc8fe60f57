// JSON for every described type (util/fields.h) and for Report: the one
// serializer the CLI (--report, --json), the Python module (dicts) and the
// pipelines share. Keys are the declared field names, in declaration order.
//
// to_json: described structs become objects; enums their names; optionals
// null when unset; vectors arrays; vector<pair<string, T>> objects;
// non-finite numbers null (JSON has no NaN).
// options_from_json: sets fields of a described options struct from an
// object (nested objects or dotted keys), validating each as set_field does;
// an unknown key throws InvalidArgument naming its dotted path.
#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/util/options.h"
#include "hairfab/util/report.h"

namespace hairfab {

using Json = nlohmann::ordered_json;

Json to_json(const ReportEvent& event);
Json to_json(const Report& report);

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};

template <class T>
struct IsNamedPair : std::false_type {};
template <class T>
struct IsNamedPair<std::pair<std::string, T>> : std::true_type {};

template <class T>
Json to_json(const T& value) {
  if constexpr (Described<T>) {
    Json j = Json::object();
    auto add = [&](std::string_view name, const auto& member, const FieldInfo& = {}) {
      j[std::string(name)] = to_json(member);
    };
    T::fields(value, add);
    return j;
  } else if constexpr (IsOptional<T>::value) {
    return value ? to_json(*value) : Json(nullptr);
  } else if constexpr (std::is_same_v<T, bool> || std::is_integral_v<T> || std::is_same_v<T, std::string>) {
    return Json(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(value) ? Json(value) : Json(nullptr);
  } else if constexpr (NamedEnum<T>) {
    return Json(std::string(enum_name(value)));
  } else if constexpr (IsVector<T>::value && IsNamedPair<typename T::value_type>::value) {
    Json j = Json::object();
    for (const auto& [name, v] : value) j[name] = to_json(v);
    return j;
  } else if constexpr (IsVector<T>::value || IsNumberArray<T>::value) {
    Json j = Json::array();
    for (const auto& v : value) j.push_back(to_json(v));
    return j;
  } else {
    static_assert(sizeof(T) == 0, "to_json: no JSON form for this type");
  }
}

namespace detail {
// Flattens a JSON object into (dotted path, text) pairs for set_field.
void flatten_json(const Json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out);
}  // namespace detail

// Throws InvalidArgument for a non-object, an unknown key or a bad value.
template <Described T>
void options_from_json(T& options, const Json& j, const std::string& prefix = "") {
  if (!j.is_object()) detail::throw_field_error(prefix.empty() ? "options" : prefix, "must be a JSON object");
  std::vector<std::pair<std::string, std::string>> leaves;
  detail::flatten_json(j, "", leaves);
  for (const auto& [path, text] : leaves) set_field(options, path, text, prefix);
}

// Writes j (indented) atomically; throws IoError naming the path.
void write_json_file(const Json& j, const std::filesystem::path& path);

}  // namespace hairfab
