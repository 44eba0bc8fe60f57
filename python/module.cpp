// The `hairfab` Python module: numpy in and out, options as keyword
// arguments from the one declaration of each field (util/fields.h), errors
// as Python exceptions with the library's messages. The parts live in one
// file per area (bindings.h lists them) so they compile in parallel.
#include <pybind11/stl.h>

#include "bindings.h"
#include "hairfab/util/log.h"
#include "hairfab/util/progress.h"

namespace hairfab::python {
namespace {

LogLevel parse_level(const std::string& name) {
  static const std::pair<const char*, LogLevel> kLevels[] = {{"debug", LogLevel::kDebug},
                                                              {"info", LogLevel::kInfo},
                                                              {"warning", LogLevel::kWarning},
                                                              {"error", LogLevel::kError},
                                                              {"silent", LogLevel::kSilent}};
  for (const auto& [n, level] : kLevels)
    if (name == n) return level;
  throw InvalidArgument("level", "expects debug, info, warning, error or silent, got '" + name + "'");
}

}  // namespace
}  // namespace hairfab::python

PYBIND11_MODULE(hairfab, m) {
  namespace py = pybind11;
  using namespace hairfab::python;
  m.doc() = R"(hairfab: hair strands and photos to printable meshes (Chen et al.), renders and captures.

Strands and TriMesh exchange numpy arrays (views, no copies); every function that takes options
takes them as keyword arguments named by the options' declared paths, nested dicts or "a__b"
for a dotted path "a.b" (hairfab.options(name) lists them); reports are dicts. Errors raise
hairfab.Error and its subclasses InvalidArgument (ValueError), IoError (OSError), InvalidData
(ValueError) and NotPrintableError.)";
  m.attr("__version__") = HAIRFAB_VERSION;

  bind_errors(m);
  bind_core(m);
  bind_io(m);
  bind_strands(m);
  bind_pipelines(m);
  bind_render(m);
  bind_appearance(m);

  m.def(
      "options", [](const std::string& function) { return list_options(function); }, py::arg("function"),
      "The options of a function as a list of dicts: path (the keyword, dotted), type, default, range, unit, "
      "help, ref (paper), flag (the CLI's). Empty for a struct not declared yet.");
  m.def("option_functions", &option_functions, "The names hairfab.options() knows.");
  m.def(
      "set_log_level", [](const std::string& level) { hairfab::set_log_level(parse_level(level)); },
      py::arg("level"),
      "Messages on stderr from this level up: debug, info (stage timings), warning (the default), error, "
      "silent.");
  m.def("set_progress", &hairfab::Progress::set_enabled, py::arg("enabled"),
        "Progress bars on stderr (drawn only when stderr is a terminal).");
}
