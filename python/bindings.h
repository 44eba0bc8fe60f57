// What the files of the `hairfab` Python module share: Python <-> JSON,
// numpy views of the library's arrays, options from keyword arguments (one
// generic path for every described options struct, util/fields.h) and the
// registry behind hairfab.options().
//
// Keyword arguments of a function that takes options:
//   f(x, chen={"poisson": {"depth": 9}})      nested dicts for nested structs
//   f(x, chen__poisson__depth=9)              "__" separates a dotted path
//   f(x, **{"chen.poisson.depth": 9})         or the dotted path itself
// A function may take more than one options struct: the first path segment
// then names the group ("scene", "framing", ...), everything else belongs to
// the function's main options. Values are converted to JSON and set with
// options_from_json (util/json.h), which checks each one against its
// declaration, then the struct's validate() runs its cross-field rules; a bad
// value raises hairfab.InvalidArgument with the dotted path
// ("chen.poisson.depth must be in [5, 12], got 14").
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hairfab/core/image.h"
#include "hairfab/util/error.h"
#include "hairfab/util/json.h"
#include "hairfab/util/options.h"

namespace hairfab::python {

namespace py = pybind11;

// ---------------------------------------------------------------- JSON

// dict -> object, list/tuple/ndarray -> array, bool, int (and numpy
// integers), float (and numpy floats), str, None -> null. `where` names the
// keyword in the InvalidArgument raised for anything else.
Json json_from_py(py::handle value, const std::string& where);
// The inverse, for reports and option listings.
py::object py_from_json(const Json& j);

// ---------------------------------------------------------------- options

// The keyword arguments as one JSON object per group: "" holds the
// function's main options, each name of `groups` the keys whose first path
// segment is that name (with the segment removed).
std::map<std::string, Json> split_kwargs(const py::kwargs& kwargs, const std::vector<std::string>& groups = {});

[[noreturn]] void throw_undeclared(const std::string& what);

// Sets `options` from `j` (keys relative to the struct) and validates it.
// `prefix` starts the dotted path in error messages ("" for the main
// options, the group's name otherwise). A struct that is not described yet
// takes no keywords: any key raises InvalidArgument saying so.
template <class T>
void apply_options(T& options, const Json& j, const std::string& prefix) {
  if constexpr (Described<T>) {
    if (!j.empty()) options_from_json(options, j, prefix);
  } else {
    if (!j.empty()) throw_undeclared(prefix.empty() ? "this function's options" : prefix);
  }
  if constexpr (requires { options.validate(); }) options.validate();
}

// Convenience: the group's JSON (empty when no keyword named it).
const Json& group_json(const std::map<std::string, Json>& groups, const std::string& name);

// One group of hairfab.options(name): the fields of T with their paths
// below `prefix`, defaults as Python values (nothing while T is not
// described).
struct OptionGroup {
  std::string prefix;
  std::function<py::list()> describe;
};

py::dict describe_field(const FieldDescription& field, const Json* default_value);

template <class T>
OptionGroup option_group(const std::string& prefix = "") {
  return {prefix, [prefix] {
            py::list out;
            if constexpr (Described<T>) {
              const Json defaults = to_json(T{});
              for (const FieldDescription& f : describe_fields<T>(prefix)) {
                // Walk the default object along the path below the prefix.
                const Json* node = &defaults;
                std::string rest = prefix.empty() ? f.path : f.path.substr(prefix.size() + 1);
                for (std::size_t start = 0; node && start <= rest.size();) {
                  const std::size_t dot = std::min(rest.find('.', start), rest.size());
                  const std::string key = rest.substr(start, dot - start);
                  node = node->is_object() && node->contains(key) ? &(*node)[key] : nullptr;
                  start = dot + 1;
                }
                out.append(describe_field(f, node));
              }
            }
            return out;
          }};
}

// hairfab.options("printable") lists what register_options registered.
void register_options(const std::string& function, std::vector<OptionGroup> groups);
py::list list_options(const std::string& function);
std::vector<std::string> option_functions();

// A described report (util/fields.h) or a Report as a Python dict, through
// hairfab::to_json.
template <class R>
py::object report_dict(const R& report) {
  return py_from_json(to_json(report));
}

// ---------------------------------------------------------------- numpy

// A numpy array over `count` rows of `cols` elements of type S starting at
// `data`, whose base is `owner` (the Python object that owns the memory, so
// the array keeps it alive). Empty arrays own their (empty) buffer.
template <class S>
py::array view_array(const S* data, std::size_t rows, std::size_t cols, py::handle owner, bool writable,
                     bool flat = false) {
  std::vector<py::ssize_t> shape{py::ssize_t(rows)};
  std::vector<py::ssize_t> strides{py::ssize_t(cols * sizeof(S))};
  if (!flat) {
    shape.push_back(py::ssize_t(cols));
    strides.push_back(py::ssize_t(sizeof(S)));
  }
  if (rows == 0 || data == nullptr) return py::array(py::dtype::of<S>(), shape, strides);
  py::array a(py::dtype::of<S>(), shape, strides, data, owner);
  if (!writable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

// A C-contiguous float32 (or `T`) copy of `value` with `cols` columns
// (cols 0: 1-D), checked: InvalidArgument naming `what` for another shape.
py::array_t<float, py::array::c_style> float_rows(py::handle value, std::size_t cols, const std::string& what);
py::array_t<double, py::array::c_style> double_array(py::handle value, std::vector<py::ssize_t> shape,
                                                     const std::string& what);

// Images: (H, W) for one channel, (H, W, C) otherwise, float32; the array
// takes the pixels over without copying.
py::array image_to_array(Image&& image);
// From an (H, W) or (H, W, C) array (C in 1..4), converted to float32.
Image array_to_image(py::handle value, const std::string& what);

// ---------------------------------------------------------------- module parts

void bind_errors(py::module_& m);
// Raises hairfab.NotPrintableError(message) with .report set; never returns.
[[noreturn]] void raise_not_printable(const std::string& message, py::object report);
void bind_core(py::module_& m);
void bind_io(py::module_& m);
void bind_strands(py::module_& m);
void bind_pipelines(py::module_& m);
void bind_render(py::module_& m);
void bind_appearance(py::module_& m);

}  // namespace hairfab::python
