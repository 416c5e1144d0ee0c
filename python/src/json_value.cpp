#include "json_value.h"

#include <covariant/util/input_error.h>

#include <pybind11/numpy.h>
#include <cmath>
#include <nlohmann/json.hpp>

namespace py = pybind11;

namespace covariant::python {

namespace {

void write(const py::handle& value, const std::string& pointer, std::string& out);

void writeObject(const py::dict& object, const std::string& pointer, std::string& out) {
  out += '{';
  bool first = true;
  for (const auto& [key, item] : object) {
    if (!py::isinstance<py::str>(key))
      throw InputError(pointer, "keys must be strings, got " + std::string(py::repr(key)));
    const std::string name = key.cast<std::string>();
    out += (first ? "" : ",") + nlohmann::json(name).dump() + ":";
    write(item, pointer + "/" + pointerToken(name), out);
    first = false;
  }
  out += '}';
}

void writeArray(const py::sequence& items, const std::string& pointer, std::string& out) {
  out += '[';
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += ',';
    write(items[i], pointer + "/" + std::to_string(i), out);
  }
  out += ']';
}

void writeNumber(const py::handle& value, const std::string& pointer, std::string& out) {
  if (py::isinstance<py::int_>(value) || py::hasattr(value, "__index__")) {
    out += std::string(py::str(py::int_(py::reinterpret_borrow<py::object>(value))));
    return;
  }
  const double x = py::float_(py::reinterpret_borrow<py::object>(value));
  if (!std::isfinite(x)) throw InputError(pointer, "number is out of range (not finite)");
  out += nlohmann::json(x).dump();
}

void write(const py::handle& value, const std::string& pointer, std::string& out) {
  if (value.is_none()) {
    out += "null";
  } else if (py::isinstance<py::bool_>(value) ||
             py::isinstance(value, py::module_::import("numpy").attr("bool_"))) {
    out += py::bool_(py::reinterpret_borrow<py::object>(value)) ? "true" : "false";
  } else if (py::isinstance<py::str>(value)) {
    out += nlohmann::json(value.cast<std::string>()).dump();
  } else if (py::isinstance<py::dict>(value)) {
    writeObject(py::reinterpret_borrow<py::dict>(value), pointer, out);
  } else if (py::isinstance<py::array>(value)) {
    write(value.attr("tolist")(), pointer, out);
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    writeArray(py::reinterpret_borrow<py::sequence>(value), pointer, out);
  } else if (py::hasattr(value, "__float__") || py::hasattr(value, "__index__")) {
    writeNumber(value, pointer, out);
  } else {
    throw InputError(pointer, "cannot be written in a scene file: " + std::string(py::repr(value)) +
                                  " (expected a dict, list, "
                                  "str, number, bool or None)");
  }
}

}  // namespace

std::string jsonText(const py::handle& value, const std::string& pointer) {
  std::string out;
  write(value, pointer, out);
  return out;
}

std::string pointerToken(std::string key) {
  for (std::size_t at = 0; (at = key.find_first_of("~/", at)) != std::string::npos; at += 2)
    key.replace(at, 1, key[at] == '~' ? "~0" : "~1");
  return key;
}

py::object fromJson(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace covariant::python
