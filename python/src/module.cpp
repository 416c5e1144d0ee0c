// The Python module covariant._covariant, re-exported by the package covariant (__init__.py).

#include <covariant/renderer/versions.h>
#include <pybind11/pybind11.h>

#include "commands.h"
#include "errors.h"
#include "scene_object.h"

PYBIND11_MODULE(_covariant, module) {
  namespace python = covariant::python;
  module.doc() =
      "covariant: load, build from numpy arrays, render, validate, cull and describe "
      "scenes of instanced meshes.";
  module.attr("__version__") = covariant::libraryVersions().covariant;
  python::registerErrors(module);
  python::bindScene(module);
  python::bindCommands(module);
}
