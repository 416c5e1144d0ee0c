#include "errors.h"

#include <covariant/renderer/embree_scene.h>

#include <new>
#include <string>

namespace py = pybind11;

namespace covariant::python {

namespace {

// The JSON pointer inside a location ("scene.json:3:5: /materials/clay \"names\"" or
// "/lights/0/color"), or None when the place is no scene entry (an argument, a file).
py::object pointerOf(const std::string& location) {
  std::size_t start = location.rfind('/', 0) == 0 ? 0 : location.find(": /");
  if (start == std::string::npos) return py::none();
  if (start != 0) start += 2;
  std::string pointer = location.substr(start);
  const std::size_t names = pointer.find(" \"");  // the entries' names, after the pointer
  if (names != std::string::npos && pointer.back() == '"') pointer.resize(names);
  return py::str(pointer);
}

// Error types live as long as the interpreter; pybind11's gil_safe_call_once_and_store is newer
// than Debian's 2.10.
PyObject* inputErrorType = nullptr;
PyObject* resourceErrorType = nullptr;
PyObject* cancelledType = nullptr;

void raise(PyObject* type, const std::string& message, const std::string& location) {
  const py::object error = py::reinterpret_borrow<py::object>(type)(message);
  error.attr("location") = location.empty() ? py::object(py::none()) : py::str(location);
  error.attr("pointer") = pointerOf(location);
  PyErr_SetObject(type, error.ptr());
}

void translate(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    raise(inputErrorType, e.what(), e.location());
  } catch (const Cancelled& e) {
    PyErr_SetString(cancelledType, e.what());
  } catch (const ResourceError& e) {
    raise(resourceErrorType, e.what(), "");
  } catch (const EmbreeError& e) {
    raise(resourceErrorType, e.what(), "");
  } catch (const std::bad_alloc&) {
    raise(resourceErrorType, "out of memory", "");
  }
}

PyObject* addType(py::module_& module, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("covariant.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  module.add_object(name, py::handle(type));
  return type;
}

}  // namespace

void registerErrors(py::module_& module) {
  inputErrorType = addType(
      module, "InputError", PyExc_ValueError,
      "Bad input: a scene, an entry, an argument or an array. str() is 'LOCATION: message'; "
      ".location is where (FILE:LINE:COL: /json/pointer, /materials/NAME/key, matrices[12], "
      "an argument's name), .pointer the JSON pointer in it or None.");
  resourceErrorType =
      addType(module, "ResourceError", PyExc_RuntimeError,
              "The machine cannot do the work: out of memory, a scene too large, an Embree "
              "failure (the command's exit code 3).");
  cancelledType = addType(module, "Cancelled", PyExc_Exception,
                          "The progress callback returned False: the work stopped, nothing "
                          "was returned.");
  py::register_exception_translator(translate);
}

}  // namespace covariant::python
