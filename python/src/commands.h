#pragma once

// The module's functions: load, render, validate, info, cull, bench.

#include <pybind11/pybind11.h>

namespace covariant::python {

void bindCommands(pybind11::module_& module);

}  // namespace covariant::python
