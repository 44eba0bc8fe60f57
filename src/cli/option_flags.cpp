#include "option_flags.h"

#include "command.h"

namespace hairfab::cli {

std::string field_help(const FieldDescription& field) {
  std::string s(field.info.help);
  if (!field.range.empty() && field.range != "finite" && field.type != "enum")
    s += (s.empty() ? "" : " ") + field.range;
  if (!field.info.unit.empty()) s += " " + std::string(field.info.unit);
  std::string paren;
  if (field.type == "enum") paren = field.range + "; ";
  if (field.type != "bool" || field.optional) paren += "default " + field.default_value;
  if (!field.info.ref.empty()) paren += (paren.empty() || paren.ends_with("; ") ? "" : "; ") + std::string(field.info.ref);
  if (!paren.empty()) s += " (" + paren + ")";
  return s;
}

std::string normalize_unit_text(const FieldInfo& info, const std::string& text, const std::string& flag) {
  if (info.unit != "mm" || text == "auto") return text;
  return hairfab::detail::format_number(parse_length_mm(text, flag));
}

namespace detail {

void set_from_flag(const std::string& flag, const std::function<void()>& set) {
  try {
    set();
  } catch (const InvalidArgument& e) {
    throw CLI::ValidationError(flag, e.what());
  } catch (const UsageError& e) {
    throw CLI::ValidationError(e.what());  // already names the flag
  }
}

}  // namespace detail

}  // namespace hairfab::cli
