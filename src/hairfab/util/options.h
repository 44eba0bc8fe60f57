// What every described options struct (util/fields.h) gets from its one
// declaration: validation with dotted paths, setting a field from text by
// its path (the CLI's flags and --set, Python keywords), and the defaults,
// ranges and units as text for --help and the docs.
#pragma once

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "hairfab/util/error.h"
#include "hairfab/util/fields.h"

namespace hairfab {

// A field seen from outside: what --help, the docs and Python list.
struct FieldDescription {
  std::string path;           // "chen.poisson.depth"
  std::string type;           // "int", "float", "bool", "string", "enum", "float[3]"
  std::string default_value;  // as text ("8", "auto", "chen")
  std::string range;          // "[5, 12]", "> 0", "chen, wrap, voxel or sdf", "" when any
  FieldInfo info;
  bool optional = false;      // std::optional: unset means "auto"
};

namespace detail {

std::string format_number(double value);
// The shortest text that reads back as the same float ("0.15", not the
// double 0.150000006 that %.10g of the float gives).
std::string format_float(float value);
std::string range_text(const FieldInfo& info, bool integral);
[[noreturn]] void throw_field_error(const std::string& path, const std::string& reason);
// Parses a whole token; nullopt on junk ("3x", "", "nan" for integers).
std::optional<double> parse_double(std::string_view text);
std::optional<long long> parse_integer(std::string_view text);
std::optional<bool> parse_bool(std::string_view text);

template <class T>
std::string scalar_text(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    if constexpr (std::is_same_v<T, float>) return format_float(value);
    else return format_number(static_cast<double>(value));
  } else if constexpr (NamedEnum<T>) {
    return std::string(enum_name(value));
  } else if constexpr (std::is_same_v<T, std::string>) {
    return value;
  } else {  // number array
    std::string s;
    for (std::size_t i = 0; i < kNumberArraySize<T>; ++i) {
      if (i) s += ',';
      s += scalar_text(value[i]);
    }
    return s;
  }
}

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_integral_v<T>) return "int";
  else if constexpr (std::is_floating_point_v<T>) return "float";
  else if constexpr (NamedEnum<T>) return "enum";
  else if constexpr (std::is_same_v<T, std::string>) return "string";
  else return "float[" + std::to_string(kNumberArraySize<T>) + "]";
}

// Whether a value satisfies its declaration (the conditions check_scalar
// reports on).
template <class T>
bool scalar_in_range(const T& value, const FieldInfo& info) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    const double x = static_cast<double>(value);
    if (std::is_floating_point_v<T> && (std::isnan(x) || (!info.allow_infinite && std::isinf(x))))
      return false;
    const bool below = info.min && (info.min_exclusive ? !(x > *info.min) : x < *info.min);
    const bool above = info.max && (info.max_exclusive ? !(x < *info.max) : x > *info.max);
    return !below && !above;
  } else if constexpr (IsNumberArray<T>::value) {
    for (const auto& x : value)
      if (!scalar_in_range(x, info)) return false;
  }
  return true;
}

// Visits every field without building its path: validate_fields' fast pass
// (options are validated per BSDF construction, i.e. per ray hit).
struct FieldsInRange {
  bool ok = true;
  template <class M>
  void operator()(std::string_view, const M& member, const FieldInfo& info = {}) {
    if constexpr (Described<M>) {
      M::fields(member, *this);
    } else if constexpr (IsOptional<M>::value) {
      ok = ok && (!member || scalar_in_range(*member, info));
    } else {
      ok = ok && scalar_in_range(member, info);
    }
  }
};

template <class T>
void check_scalar(const std::string& path, const T& value, const FieldInfo& info) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    const double x = static_cast<double>(value);
    if (std::is_floating_point_v<T> && std::isnan(x)) throw_field_error(path, "must be a number, got nan");
    if (std::is_floating_point_v<T> && !info.allow_infinite && std::isinf(x))
      throw_field_error(path, "must be finite, got " + scalar_text(value));
    const bool below = info.min && (info.min_exclusive ? !(x > *info.min) : x < *info.min);
    const bool above = info.max && (info.max_exclusive ? !(x < *info.max) : x > *info.max);
    if (below || above)
      throw_field_error(path, "must be " + range_text(info, std::is_integral_v<T>) + ", got " + scalar_text(value));
  } else if constexpr (IsNumberArray<T>::value) {
    for (const auto& x : value) check_scalar(path, x, info);
  }
}

// Text -> value, with the field's path in the error.
template <class T>
T parse_scalar(const std::string& path, std::string_view text) {
  auto fail = [&](const std::string& expected) -> T {
    throw_field_error(path, "expects " + expected + ", got '" + std::string(text) + "'");
  };
  if constexpr (std::is_same_v<T, bool>) {
    const auto b = parse_bool(text);
    return b ? *b : fail("true or false");
  } else if constexpr (std::is_integral_v<T>) {
    const auto i = parse_integer(text);
    if (!i) return fail("an integer");
    if (*i < static_cast<long long>(std::numeric_limits<T>::lowest()) ||
        static_cast<unsigned long long>(std::max(*i, 0LL)) >
            static_cast<unsigned long long>(std::numeric_limits<T>::max()))
      return fail("an integer in the type's range");
    return static_cast<T>(*i);
  } else if constexpr (std::is_floating_point_v<T>) {
    const auto d = parse_double(text);
    return d ? static_cast<T>(*d) : fail("a number");
  } else if constexpr (NamedEnum<T>) {
    const auto e = parse_enum<T>(text);
    return e ? *e : fail(enum_choices<T>());
  } else if constexpr (std::is_same_v<T, std::string>) {
    return std::string(text);
  } else {  // number array "a,b,c"
    constexpr std::size_t n = kNumberArraySize<T>;
    T out{};
    std::size_t i = 0, start = 0;
    while (start <= text.size()) {
      const std::size_t comma = std::min(text.find(',', start), text.size());
      if (i == n) return fail(std::to_string(n) + " comma-separated numbers");
      out[i++] = parse_scalar<typename T::value_type>(path, text.substr(start, comma - start));
      start = comma + 1;
    }
    return i == n ? out : fail(std::to_string(n) + " comma-separated numbers");
  }
}

}  // namespace detail

// Checks every field's range (and finiteness); throws InvalidArgument
// "chen.poisson.depth must be in [5, 12], got 14". `prefix` names the
// struct ("chen"), or "" at the top level.
template <Described T>
void validate_fields(const T& options, const std::string& prefix = "") {
  detail::FieldsInRange in_range;
  T::fields(options, in_range);
  if (in_range.ok) return;
  for_each_field(options, [](const std::string& path, const auto& value, const FieldInfo& info) {
    using V = std::remove_cvref_t<decltype(value)>;
    if constexpr (IsOptional<V>::value) {
      if (value) detail::check_scalar(path, *value, info);
    } else {
      detail::check_scalar(path, value, info);
    }
  }, prefix);
}

// Every field of T with its default (from a default-constructed T).
template <Described T>
std::vector<FieldDescription> describe_fields(const std::string& prefix = "") {
  std::vector<FieldDescription> out;
  const T defaults{};
  for_each_field(defaults, [&](const std::string& path, const auto& value, const FieldInfo& info) {
    using V = std::remove_cvref_t<decltype(value)>;
    FieldDescription d{.path = path, .info = info};
    if constexpr (IsOptional<V>::value) {
      using S = typename V::value_type;
      d.optional = true;
      d.type = detail::type_name<S>();
      d.default_value = value ? detail::scalar_text(*value) : "auto";
      if constexpr (NamedEnum<S>) d.range = enum_choices<S>();
      else if constexpr (!std::is_same_v<S, std::string>) d.range = detail::range_text(info, std::is_integral_v<S>);
    } else {
      d.type = detail::type_name<V>();
      d.default_value = detail::scalar_text(value);
      if constexpr (NamedEnum<V>) d.range = enum_choices<V>();
      else if constexpr (!std::is_same_v<V, std::string> && !std::is_same_v<V, bool>)
        d.range = detail::range_text(info, std::is_integral_v<V>);
    }
    out.push_back(std::move(d));
  }, prefix);
  return out;
}

// Sets the field at `path` (relative to the struct, "poisson.depth") from
// text, then checks its range. For std::optional fields, "auto" unsets.
// Throws InvalidArgument naming the path for an unknown path, unparsable
// text or a value out of range. Returns the field's info.
template <Described T>
FieldInfo set_field(T& options, std::string_view path, std::string_view text,
                    const std::string& prefix = "") {
  const std::string full = prefix.empty() ? std::string(path) : prefix + "." + std::string(path);
  std::optional<FieldInfo> found;
  for_each_field(options, [&](const std::string& p, auto& value, const FieldInfo& info) {
    if (found || p != full) return;
    using V = std::remove_cvref_t<decltype(value)>;
    // Parsed and checked before it is stored: a rejected value leaves the field as it was.
    if constexpr (IsOptional<V>::value) {
      if (text == "auto") {
        value.reset();
      } else {
        const auto parsed = detail::parse_scalar<typename V::value_type>(p, text);
        detail::check_scalar(p, parsed, info);
        value = parsed;
      }
    } else {
      const V parsed = detail::parse_scalar<V>(p, text);
      detail::check_scalar(p, parsed, info);
      value = parsed;
    }
    found = info;
  }, prefix);
  if (!found) detail::throw_field_error(full, "is not an option here");
  return *found;
}

// The current value of the field at `path` as text ("auto" for an unset
// optional); nullopt when no such field.
template <Described T>
std::optional<std::string> field_text(const T& options, std::string_view path) {
  std::optional<std::string> out;
  for_each_field(options, [&](const std::string& p, const auto& value, const FieldInfo&) {
    if (out || p != path) return;
    using V = std::remove_cvref_t<decltype(value)>;
    if constexpr (IsOptional<V>::value) out = value ? detail::scalar_text(*value) : "auto";
    else out = detail::scalar_text(value);
  });
  return out;
}

}  // namespace hairfab
