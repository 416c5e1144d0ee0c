#pragma once

// numpy arrays read into the library's types, each checked with an InputError that names the
// argument and the element ("vertices[7]", "matrices[12]") instead of crashing on it.

#include <covariant/geometry/affine.h>
#include <covariant/geometry/triangle_mesh.h>
#include <pybind11/numpy.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace covariant::python {

// (V, 3) float32 or float64, C-contiguous, finite in single precision. `name` is the argument.
std::vector<glm::vec3> readVec3s(const pybind11::handle& array, const char* name);
// (V, columns) likewise, as glm::vec2 (columns 2).
std::vector<glm::vec2> readVec2s(const pybind11::handle& array, const char* name);
// (T, 3) of any integer type, each index in 0..vertices-1.
std::vector<glm::uvec3> readTriangles(const pybind11::handle& array, std::size_t vertices,
                                      const char* name);

// The N of an (N, 3, 4) or (N, 4, 4) float64 array of row-major [A t] matrices, C-contiguous.
std::size_t matrixCount(const pybind11::handle& array, const char* name);
// Calls visit(i, matrix) for each matrix of such an array, in parallel and without the GIL, and
// throws the InputError of the first (lowest i) for which visit returns a problem; a 4x4's last
// row must be 0 0 0 1.
void readMatrices(const pybind11::handle& array, const char* name,
                  const std::function<std::string(std::size_t, const Affine&)>& visit);

// `material` for `count` instances: one index for all (an int), or an (N,) integer array, each
// below `materials`.
std::vector<std::uint32_t> readMaterialIndices(const pybind11::handle& array, std::size_t count,
                                               std::size_t materials, const char* name);

}  // namespace covariant::python
