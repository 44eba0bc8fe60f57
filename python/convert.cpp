// Python <-> JSON, keyword groups, the options registry, numpy helpers and
// the exception mapping of the hairfab module (bindings.h).
#include <Python.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "bindings.h"
#include "hairfab/printable/make_printable.h"

namespace hairfab::python {

// ---------------------------------------------------------------- JSON

Json json_from_py(py::handle value, const std::string& where) {
  if (value.is_none()) return Json(nullptr);
  // bool before int: Python's bool is an int.
  if (PyBool_Check(value.ptr())) return Json(value.ptr() == Py_True);
  if (py::isinstance<py::str>(value)) return Json(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    Json j = Json::object();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw InvalidArgument(where, "keys must be strings");
      const std::string key = k.cast<std::string>();
      j[key] = json_from_py(v, where + "." + key);
    }
    return j;
  }
  if (py::isinstance<py::array>(value)) return json_from_py(value.attr("tolist")(), where);
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    Json j = Json::array();
    for (py::handle item : value) j.push_back(json_from_py(item, where));
    return j;
  }
  // numpy scalars: np.bool_ has neither __index__ nor is it a bool.
  if (py::hasattr(value, "dtype") && py::str(value.attr("dtype").attr("kind")).cast<std::string>() == "b")
    return Json(value.attr("__bool__")().cast<bool>());
  if (PyIndex_Check(value.ptr())) return Json(value.attr("__index__")().cast<long long>());
  if (PyFloat_Check(value.ptr()) || py::hasattr(value, "__float__")) return Json(value.cast<double>());
  throw InvalidArgument(where, "cannot take a value of type " +
                                   py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
}

py::object py_from_json(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case Json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case Json::value_t::number_float:
      return py::float_(j.get<double>());
    case Json::value_t::string:
      return py::str(j.get<std::string>());
    case Json::value_t::array: {
      py::list out;
      for (const Json& item : j) out.append(py_from_json(item));
      return out;
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : j.items()) out[py::str(key)] = py_from_json(item);
      return out;
    }
    default:
      return py::none();
  }
}

// ---------------------------------------------------------------- options

std::map<std::string, Json> split_kwargs(const py::kwargs& kwargs, const std::vector<std::string>& groups) {
  std::map<std::string, Json> out;
  out[""] = Json::object();
  for (const std::string& g : groups) out[g] = Json::object();
  for (const auto& [k, v] : kwargs) {
    std::string path = k.cast<std::string>();
    // "a__b" is the keyword spelling of the dotted path "a.b".
    for (std::size_t at; (at = path.find("__")) != std::string::npos;) path.replace(at, 2, 1, '.');
    const std::size_t dot = path.find('.');
    const std::string head = path.substr(0, dot);
    const bool grouped = std::find(groups.begin(), groups.end(), head) != groups.end();
    Json& target = out[grouped ? head : ""];
    const std::string key = grouped ? (dot == std::string::npos ? "" : path.substr(dot + 1)) : path;
    Json value = json_from_py(v, path);
    if (key.empty()) {  // the group's own keyword: a dict of its fields
      if (!value.is_object()) throw InvalidArgument(head, "expects a dict of its options", InvalidArgument::kSentence);
      for (auto& [name, item] : value.items()) target[name] = item;
    } else {
      target[key] = std::move(value);
    }
  }
  return out;
}

const Json& group_json(const std::map<std::string, Json>& groups, const std::string& name) {
  static const Json kEmpty = Json::object();
  const auto it = groups.find(name);
  return it == groups.end() ? kEmpty : it->second;
}

void throw_undeclared(const std::string& what) {
  throw InvalidArgument(what,
                        "cannot be set from Python yet: its options struct has no field declaration "
                        "(util/fields.h)");
}

py::dict describe_field(const FieldDescription& field, const Json* default_value) {
  py::dict d;
  d["path"] = field.path;
  d["type"] = field.type;
  d["default"] = default_value ? py_from_json(*default_value) : py::object(py::str(field.default_value));
  d["default_text"] = field.default_value;
  d["range"] = field.range;
  d["unit"] = std::string(field.info.unit);
  d["help"] = std::string(field.info.help);
  d["ref"] = std::string(field.info.ref);
  d["flag"] = std::string(field.info.flag);
  d["optional"] = field.optional;
  return d;
}

namespace {
std::map<std::string, std::vector<OptionGroup>>& registry() {
  static std::map<std::string, std::vector<OptionGroup>> r;
  return r;
}
}  // namespace

void register_options(const std::string& function, std::vector<OptionGroup> groups) {
  registry()[function] = std::move(groups);
}

py::list list_options(const std::string& function) {
  const auto it = registry().find(function);
  if (it == registry().end()) {
    std::string names;
    for (const auto& [name, groups] : registry()) names += (names.empty() ? "" : ", ") + name;
    throw InvalidArgument("options", "knows no function '" + function + "'; one of " + names);
  }
  py::list out;
  for (const OptionGroup& g : it->second)
    for (py::handle field : g.describe()) out.append(field);
  return out;
}

std::vector<std::string> option_functions() {
  std::vector<std::string> out;
  for (const auto& [name, groups] : registry()) out.push_back(name);
  return out;
}

// ---------------------------------------------------------------- numpy

py::array_t<float, py::array::c_style> float_rows(py::handle value, std::size_t cols, const std::string& what) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw InvalidArgument(what, "expects an array of numbers");
  const bool ok = cols == 0 ? a.ndim() == 1 : a.ndim() == 2 && std::size_t(a.shape(1)) == cols;
  if (!ok)
    throw InvalidArgument(what, cols == 0 ? "expects a 1-D array"
                                          : "expects an (N, " + std::to_string(cols) + ") array");
  return a;
}

py::array_t<double, py::array::c_style> double_array(py::handle value, std::vector<py::ssize_t> shape,
                                                     const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  bool ok = a && std::size_t(a.ndim()) == shape.size();
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = a.shape(i) == shape[i];
  if (!ok) {
    std::string s;
    for (py::ssize_t n : shape) s += (s.empty() ? "" : ", ") + std::to_string(n);
    throw InvalidArgument(what, "expects an array of shape (" + s + ")");
  }
  return a;
}

py::array image_to_array(Image&& image) {
  // The pixels move into a heap vector that the array's capsule owns.
  auto* pixels = new std::vector<float>(std::move(image.data));
  py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  const py::ssize_t h = image.height, w = image.width, c = image.channels;
  if (c == 1) return py::array_t<float>({h, w}, {w * 4, py::ssize_t(4)}, pixels->data(), owner);
  return py::array_t<float>({h, w, c}, {w * c * 4, c * 4, py::ssize_t(4)}, pixels->data(), owner);
}

Image array_to_image(py::handle value, const std::string& what) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || (a.ndim() != 2 && a.ndim() != 3) || (a.ndim() == 3 && (a.shape(2) < 1 || a.shape(2) > 4)))
    throw InvalidArgument(what, "expects an (H, W) or (H, W, C) array with C in 1..4");
  Image image(int(a.shape(1)), int(a.shape(0)), a.ndim() == 2 ? 1 : int(a.shape(2)));
  if (!image.data.empty()) std::memcpy(image.data.data(), a.data(), image.data.size() * sizeof(float));
  return image;
}

// ---------------------------------------------------------------- errors

namespace {

// The Python classes, created once by bind_errors; borrowed from the module.
struct ErrorTypes {
  PyObject* error = nullptr;
  PyObject* invalid_argument = nullptr;
  PyObject* io_error = nullptr;
  PyObject* invalid_data = nullptr;
  PyObject* internal_error = nullptr;
  PyObject* not_printable = nullptr;
};
ErrorTypes g_types;

PyObject* new_error_type(py::module_& m, const char* name, std::vector<PyObject*> bases, const char* doc) {
  py::tuple b(bases.size());
  for (std::size_t i = 0; i < bases.size(); ++i) b[i] = py::reinterpret_borrow<py::object>(bases[i]);
  const std::string qualified = std::string("hairfab.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, b.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::reinterpret_steal<py::object>(type));
  return type;
}

// Raises `type(message)` with extra attributes set on the instance.
void raise(PyObject* type, const std::string& message, const std::vector<std::pair<const char*, py::object>>& attrs = {}) {
  py::object instance = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [name, value] : attrs) instance.attr(name) = value;
  PyErr_SetObject(type, instance.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
  g_types.error = new_error_type(m, "Error", {PyExc_Exception}, "Base of every hairfab error (hairfab::Error).");
  g_types.invalid_argument =
      new_error_type(m, "InvalidArgument", {g_types.error, PyExc_ValueError},
                     "An option or argument is out of range; the message names it by its dotted path.");
  g_types.io_error = new_error_type(m, "IoError", {g_types.error, PyExc_OSError},
                                    "Reading or writing a file failed; the message names the file and, where "
                                    "known, the byte offset or line (attributes path, byte_offset, line).");
  g_types.invalid_data = new_error_type(m, "InvalidData", {g_types.error, PyExc_ValueError},
                                        "Well-formed input the algorithm cannot use (NaN points, empty strands, "
                                        "a mesh that is not closed where one must be).");
  g_types.internal_error =
      new_error_type(m, "InternalError", {g_types.error}, "A violated internal invariant: a bug in hairfab.");
  g_types.not_printable = new_error_type(
      m, "NotPrintableError", {g_types.error},
      "make_printable's output failed the printability check even after repair (attribute report: "
      "the pipeline report as a dict, when available).");

  // Most derived first: a handler catches its subclasses too.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const NotPrintableError& e) {
      raise(g_types.not_printable, e.what());
    } catch (const InvalidArgument& e) {
      raise(g_types.invalid_argument, e.what(), {{"option", py::str(e.option())}});
    } catch (const IoError& e) {
      const auto opt = [](const std::optional<std::uint64_t>& v) -> py::object {
        return v ? py::object(py::int_(*v)) : py::object(py::none());
      };
      raise(g_types.io_error, e.what(),
            {{"path", py::str(e.path())},
             {"reason", py::str(e.reason())},
             {"byte_offset", opt(e.where().byte_offset)},
             {"line", opt(e.where().line)}});
    } catch (const InvalidData& e) {
      raise(g_types.invalid_data, e.what());
    } catch (const InternalError& e) {
      raise(g_types.internal_error, e.what());
    } catch (const Error& e) {
      raise(g_types.error, e.what());
    }
  });
}

void raise_not_printable(const std::string& message, py::object report) {
  raise(g_types.not_printable, message, {{"report", std::move(report)}});
  throw py::error_already_set();
}

}  // namespace hairfab::python
