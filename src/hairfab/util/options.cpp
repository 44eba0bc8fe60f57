#include "hairfab/util/options.h"

#include <charconv>
#include <cstdio>

namespace hairfab::detail {

std::string format_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", value);
  return buf;
}

std::string format_float(float value) {
  if (!std::isfinite(value)) return format_number(value);
  char buf[32];
  for (int digits = 6; digits < 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, double(value));
    if (std::strtof(buf, nullptr) == value) return buf;
  }
  std::snprintf(buf, sizeof buf, "%.9g", double(value));
  return buf;
}

std::string range_text(const FieldInfo& info, bool integral) {
  const bool inf_max = info.max && std::isinf(*info.max);
  if (info.min && info.max && !inf_max)
    return std::string("in ") + (info.min_exclusive ? "(" : "[") + format_number(*info.min) + ", " +
           format_number(*info.max) + (info.max_exclusive ? ")" : "]");
  if (info.min) return (info.min_exclusive ? "> " : ">= ") + format_number(*info.min);
  if (info.max) return (info.max_exclusive ? "< " : "<= ") + format_number(*info.max);
  return integral ? "" : "finite";
}

void throw_field_error(const std::string& path, const std::string& reason) {
  throw InvalidArgument(path, reason, InvalidArgument::kSentence);
}

std::optional<double> parse_double(std::string_view text) {
  // strtod, not from_chars: it also reads "inf" and "1e-3" portably.
  const std::string s(text);
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(std::string_view text) {
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

std::optional<bool> parse_bool(std::string_view text) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return false;
  return std::nullopt;
}

}  // namespace hairfab::detail
