#include "scene_arrays.h"

#include <covariant/util/input_error.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>

namespace py = pybind11;

namespace covariant::python {

namespace {

std::string typeName(const py::handle& value) {
  return py::str(py::type::of(value).attr("__name__"));
}

// "name[3]", the element of an argument, for messages.
std::string element(const char* name, std::size_t index) {
  return std::string(name) + "[" + std::to_string(index) + "]";
}

// `value` as an array of `dims` dimensions whose trailing sizes are `trailing` (after the count),
// C-contiguous. `shape` is how the message writes it: "(V, 3)".
py::array checkedArray(const py::handle& value, const char* name, std::vector<py::ssize_t> trailing,
                       const char* shape) {
  if (!py::isinstance<py::array>(value))
    throw InputError(
        name, std::string("expected a numpy array of shape ") + shape + ", got " + typeName(value));
  const auto array = py::reinterpret_borrow<py::array>(value);
  bool ok = array.ndim() == static_cast<py::ssize_t>(trailing.size() + 1);
  for (std::size_t d = 0; ok && d < trailing.size(); ++d) ok = array.shape(d + 1) == trailing[d];
  if (!ok) {
    std::string got;
    for (py::ssize_t d = 0; d < array.ndim(); ++d)
      got += (d ? ", " : "") + std::to_string(array.shape(d));
    throw InputError(name, std::string("expected shape ") + shape + ", got (" + got + ")");
  }
  if (!(array.flags() & py::array::c_style))
    throw InputError(name, "is not C-contiguous (a strided view): pass np.ascontiguousarray(" +
                               std::string(name) + ")");
  return array;
}

std::string dtypeName(const py::array& array) {
  return py::str(array.dtype());
}

template <class T>
std::vector<float> floatsOf(const py::array& array, const char* name, std::size_t columns) {
  const T* data = static_cast<const T*>(array.data());
  const std::size_t n = static_cast<std::size_t>(array.shape(0)) * columns;
  std::vector<float> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = static_cast<float>(data[i]);
    if (!std::isfinite(out[i])) {
      std::ostringstream value;
      value << data[i];
      throw InputError(element(name, i / columns), "coordinate " + std::to_string(i % columns) +
                                                       " is " + value.str() +
                                                       ", not a finite single-precision number");
    }
  }
  return out;
}

std::vector<float> readFloats(const py::handle& value, const char* name, py::ssize_t columns,
                              const char* shape) {
  const py::array array = checkedArray(value, name, {columns}, shape);
  const py::dtype dtype = array.dtype();
  if (dtype.kind() == 'f' && dtype.itemsize() == 4) return floatsOf<float>(array, name, columns);
  if (dtype.kind() == 'f' && dtype.itemsize() == 8) return floatsOf<double>(array, name, columns);
  throw InputError(name, "expected float32 or float64, got " + dtypeName(array));
}

template <class T>
std::vector<glm::uvec3> trianglesOf(const py::array& array, std::size_t vertices,
                                    const char* name) {
  const T* data = static_cast<const T*>(array.data());
  std::vector<glm::uvec3> out(static_cast<std::size_t>(array.shape(0)));
  for (std::size_t t = 0; t < out.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const T v = data[3 * t + k];
      // Negative values of signed types and values past the vertices alike.
      if (!(v >= 0 && static_cast<unsigned long long>(v) < vertices))
        throw InputError(element(name, t), "vertex index " + std::to_string(v) +
                                               " is out of range: the mesh has " +
                                               std::to_string(vertices) + " vertices");
      out[t][k] = static_cast<std::uint32_t>(v);
    }
  return out;
}

}  // namespace

std::vector<glm::vec3> readVec3s(const py::handle& array, const char* name) {
  const std::vector<float> flat = readFloats(array, name, 3, "(V, 3)");
  std::vector<glm::vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

std::vector<glm::vec2> readVec2s(const py::handle& array, const char* name) {
  const std::vector<float> flat = readFloats(array, name, 2, "(V, 2)");
  std::vector<glm::vec2> out(flat.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

std::vector<glm::uvec3> readTriangles(const py::handle& value, std::size_t vertices,
                                      const char* name) {
  const py::array array = checkedArray(value, name, {3}, "(T, 3)");
  const py::dtype dtype = array.dtype();
  const char kind = dtype.kind();
  if (kind == 'i' && dtype.itemsize() == 4) return trianglesOf<std::int32_t>(array, vertices, name);
  if (kind == 'i' && dtype.itemsize() == 8) return trianglesOf<std::int64_t>(array, vertices, name);
  if (kind == 'u' && dtype.itemsize() == 4)
    return trianglesOf<std::uint32_t>(array, vertices, name);
  if (kind == 'u' && dtype.itemsize() == 8)
    return trianglesOf<std::uint64_t>(array, vertices, name);
  throw InputError(name, "expected int32, int64, uint32 or uint64, got " + dtypeName(array));
}

namespace {

// Row-major [A t] (rows of 4) as an Affine; a fourth row must read 0 0 0 1.
std::string affineOf(const double* m, bool square, Affine& out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.A[c][r] = m[4 * r + c];
    out.t[r] = m[4 * r + 3];
  }
  if (square && !(m[12] == 0.0 && m[13] == 0.0 && m[14] == 0.0 && m[15] == 1.0))
    return "the last row of a 4x4 matrix must be 0 0 0 1 (an affine map)";
  return {};
}

py::array matrixArray(const py::handle& value, const char* name) {
  constexpr const char* kShape = "(N, 3, 4) or (N, 4, 4)";
  if (py::isinstance<py::array>(value)) {
    const auto array = py::reinterpret_borrow<py::array>(value);
    if (array.ndim() == 3 && array.shape(1) == 4) return checkedArray(value, name, {4, 4}, kShape);
  }
  return checkedArray(value, name, {3, 4}, kShape);
}

}  // namespace

std::size_t matrixCount(const py::handle& value, const char* name) {
  const py::array array = matrixArray(value, name);
  if (!(array.dtype().kind() == 'f' && array.dtype().itemsize() == 8))
    throw InputError(name, "expected float64, got " + dtypeName(array));
  return static_cast<std::size_t>(array.shape(0));
}

void readMatrices(const py::handle& value, const char* name,
                  const std::function<std::string(std::size_t, const Affine&)>& visit) {
  const std::size_t count = matrixCount(value, name);
  const py::array array = matrixArray(value, name);
  const auto* data = static_cast<const double*>(array.data());
  const bool square = array.shape(1) == 4;
  const std::size_t size = square ? 16 : 12;
  std::size_t firstBad = count;
  std::string problem;  // of firstBad
  std::mutex lock;
  {
    py::gil_scoped_release release;  // pure C++, on every core
    tbb::parallel_for(std::size_t{0}, count, [&](std::size_t i) {
      Affine matrix;
      std::string why = affineOf(data + size * i, square, matrix);
      if (why.empty()) why = visit(i, matrix);
      if (why.empty()) return;
      std::lock_guard<std::mutex> guard(lock);
      if (i < firstBad) {
        firstBad = i;
        problem = std::move(why);
      }
    });
  }
  if (firstBad < count) throw InputError(element(name, firstBad), problem);
}

std::vector<std::uint32_t> readMaterialIndices(const py::handle& value, std::size_t count,
                                               std::size_t materials, const char* name) {
  auto checked = [&](long long index, std::size_t at) {
    if (index < 0 || static_cast<unsigned long long>(index) >= materials)
      throw InputError(count > 1 && at != std::size_t(-1) ? element(name, at) : std::string(name),
                       "material index " + std::to_string(index) +
                           " is out of range: the scene has " + std::to_string(materials) +
                           " materials");
    return static_cast<std::uint32_t>(index);
  };
  if (!py::isinstance<py::array>(value)) {
    if (!py::isinstance<py::int_>(value))
      throw InputError(name, "expected a material name, an index or an (N,) integer array, got " +
                                 typeName(value));
    return std::vector<std::uint32_t>(count, checked(value.cast<long long>(), std::size_t(-1)));
  }
  const py::array array = checkedArray(value, name, {}, "(N,)");
  if (static_cast<std::size_t>(array.shape(0)) != count)
    throw InputError(name, "has " + std::to_string(array.shape(0)) + " entries for " +
                               std::to_string(count) + " instances");
  const char kind = array.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(name, "expected an integer array, got " + dtypeName(array));
  const py::array_t<long long> indices = py::array_t<long long, py::array::forcecast>(array);
  std::vector<std::uint32_t> out(count);
  for (std::size_t i = 0; i < count; ++i) out[i] = checked(indices.data()[i], i);
  return out;
}

}  // namespace covariant::python
