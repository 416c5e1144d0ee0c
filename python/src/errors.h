#pragma once

// The Python exceptions of the module and the translation of the library's errors into them:
// InputError (exit 2 of the command) carries where, ResourceError stands for exit 3.

#include <covariant/util/input_error.h>
#include <pybind11/pybind11.h>

#include <stdexcept>

namespace covariant::python {

// The caller's progress callback returned False: raised as covariant.Cancelled.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled by the progress callback: nothing was returned") {}
};

// An InputError inside a scene entry given as a dict: its location is the entry's JSON pointer
// alone, which becomes covariant.InputError.pointer.
class EntryError : public InputError {
 public:
  explicit EntryError(const InputError& error)
      : InputError(error.location(),
                   std::string(error.what()).substr(error.location().size() + 2)) {}
};

// Adds InputError, ResourceError and Cancelled to `module` and translates the C++ errors.
void registerErrors(pybind11::module_& module);

}  // namespace covariant::python
