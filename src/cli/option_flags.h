// CLI11 flags from an options struct's one declaration (util/fields.h): the
// flag name, the help line (with unit, default, range and paper reference)
// and the parsing and range check all come from the field's FieldInfo, so
// the library's defaults are the CLI's defaults.
//
//   bind_option_flags(app, f->options);            // every field with a .flag
//   bind_set_flag(app, f->options, "printable");   // --set PATH=VALUE for any field
//
// A bool field's flag inverts its default (a `remesh = true` field with
// .flag = "no-remesh" becomes false when the flag is given). A field in mm
// takes a length with a unit: 3mm, 0.3cm, 3 (a bare number is mm). A bad
// value fails the parse with "--flag: chen.poisson.depth must be in [5, 12],
// got 14" (exit code 2).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "hairfab/util/options.h"

namespace hairfab::cli {

// The help line of one field: "octree depth in [5, 12] (default 8; Chen et al. sec. 4.3)".
std::string field_help(const FieldDescription& field);

// Converts "3mm" / "0.3cm" / "3" to millimetres as text when the field's
// unit is "mm"; other fields' text passes unchanged.
std::string normalize_unit_text(const FieldInfo& info, const std::string& text, const std::string& flag);

namespace detail {
// Runs set(...) and turns InvalidArgument into CLI11's ValidationError.
void set_from_flag(const std::string& flag, const std::function<void()>& set);
}  // namespace detail

template <Described T>
void bind_option_flags(CLI::App& app, T& options) {
  const std::vector<FieldDescription> fields = describe_fields<T>();
  for (const FieldDescription& field : fields) {
    if (field.info.flag.empty()) continue;
    std::string names;
    std::string first;
    for (std::size_t start = 0; start <= field.info.flag.size();) {
      const std::size_t comma = std::min(field.info.flag.find(',', start), field.info.flag.size());
      const std::string name(field.info.flag.substr(start, comma - start));
      if (!names.empty()) names += ',';
      names += name.size() == 1 ? "-" : "--";
      names += name;
      if (first.empty() || name.size() > 1) first = (name.size() == 1 ? "-" : "--") + name;
      start = comma + 1;
    }
    const std::string path = field.path;
    const FieldInfo info = field.info;
    if (field.type == "bool" && !field.optional) {
      const std::string value = field.default_value == "true" ? "false" : "true";
      app.add_flag_callback(
          names, [&options, path, value, first] { detail::set_from_flag(first, [&] { set_field(options, path, value); }); },
          field_help(field));
    } else {
      app.add_option_function<std::string>(
             names,
             [&options, path, info, first](const std::string& text) {
               detail::set_from_flag(first, [&] {
                 set_field(options, path, normalize_unit_text(info, text, first));
               });
             },
             field_help(field))
          ->type_name(field.type == "enum" ? "NAME" : field.type == "string" ? "TEXT" : "VALUE");
    }
  }
}

// --set PATH=VALUE (repeatable): any field of `options` by its dotted path
// below `what` ("printable"), including those without a flag of their own.
template <Described T>
void bind_set_flag(CLI::App& app, T& options, const std::string& what) {
  app.add_option_function<std::vector<std::string>>(
         "--set",
         [&options](const std::vector<std::string>& items) {
           for (const std::string& item : items) {
             const std::size_t eq = item.find('=');
             if (eq == std::string::npos || eq == 0)
               throw CLI::ValidationError("--set", "expects PATH=VALUE, got '" + item + "'");
             detail::set_from_flag("--set", [&] {
               const std::string path = item.substr(0, eq);
               const std::string text = item.substr(eq + 1);
               FieldInfo info;
               for (const FieldDescription& f : describe_fields<T>())
                 if (f.path == path) info = f.info;
               set_field(options, path, normalize_unit_text(info, text, "--set " + path));
             });
           }
         },
         "Set any " + what + " option by its dotted path, e.g. --set " + describe_fields<T>().back().path +
             "=" + describe_fields<T>().back().default_value + " (repeatable; docs/options.md lists them)")
      ->type_name("PATH=VALUE")
      ->allow_extra_args(false);
}

// Prints every field of T: path, type, default, range, unit, help, paper.
template <Described T>
void print_option_table(const std::string& prefix = "") {
  for (const FieldDescription& f : describe_fields<T>(prefix))
    std::printf("  %-40s %-7s default %-10s %s%s%s\n", f.path.c_str(), f.type.c_str(), f.default_value.c_str(),
                f.range.c_str(), f.info.unit.empty() ? "" : (" " + std::string(f.info.unit)).c_str(),
                f.info.help.empty() ? "" : ("  " + std::string(f.info.help)).c_str());
}

}  // namespace hairfab::cli
