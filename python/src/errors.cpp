#include "errors.h"

#include <covariant/renderer/embree_scene.h>

#include <new>
#include <string>

namespace py = pybind11;

namespace covariant::python {

namespace {

// The JSON pointer in a file's location ("scene.json:3:5: /materials/clay \"names\"",
// "model.gltf: /nodes/2"), or None (a syntax error, a missing file).
py::object filePointerOf(const std::string& location) {
  const std::size_t start = location.find(": /");
  if (start == std::string::npos) return py::none();
  std::string pointer = location.substr(start + 2);
  const std::size_t names = pointer.find(" \"");  // the entries' names, after the pointer
  if (names != std::string::npos && pointer.back() == '"') pointer.resize(names);
  return py::str(pointer);
}

// Error types live as long as the interpreter; pybind11's gil_safe_call_once_and_store is newer
// than Debian's 2.10.
PyObject* inputErrorType = nullptr;
PyObject* resourceErrorType = nullptr;
PyObject* cancelledType = nullptr;

void raise(PyObject* type, const std::string& message, const std::string& location,
           const py::object& pointer) {
  const py::object error = py::reinterpret_borrow<py::object>(type)(message);
  error.attr("location") = location.empty() ? py::object(py::none()) : py::str(location);
  error.attr("pointer") = pointer;
  PyErr_SetObject(type, error.ptr());
}

void translate(std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const EntryError& e) {
    raise(inputErrorType, e.what(), e.location(), py::str(e.location()));
  } catch (const InputError& e) {
    raise(inputErrorType, e.what(), e.location(), filePointerOf(e.location()));
  } catch (const Cancelled& e) {
    PyErr_SetString(cancelledType, e.what());
  } catch (const ResourceError& e) {
    raise(resourceErrorType, e.what(), "", py::none());
  } catch (const EmbreeError& e) {
    raise(resourceErrorType, e.what(), "", py::none());
  } catch (const std::bad_alloc&) {
    raise(resourceErrorType, "out of memory", "", py::none());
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
