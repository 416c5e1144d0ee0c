#pragma once

// The Python exceptions of the module and the translation of the library's errors into them:
// InputError (exit 2 of the command) carries where, ResourceError stands for exit 3.

#include <covariant/renderer/renderer.h>
#include <covariant/util/input_error.h>
#include <pybind11/pybind11.h>

#include <stdexcept>

namespace covariant::python {

// The caller's progress callback returned False: raised as covariant.Cancelled.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled by the progress callback: nothing was returned") {}
};

// Adds InputError, ResourceError and Cancelled to `module` and translates the C++ errors.
void registerErrors(pybind11::module_& module);

}  // namespace covariant::python
