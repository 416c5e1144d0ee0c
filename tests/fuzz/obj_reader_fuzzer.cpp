// libFuzzer target: the OBJ reader (covariant's checks, then tinyobjloader) on arbitrary text.
// Every input must give a mesh or an InputError; whatever is returned must be a valid mesh:
// every index inside the positions, normals either absent or one per position.

#include <covariant/geometry/input_error.h>
#include <covariant/geometry/obj_reader.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const covariant::ObjReadResult result =
        covariant::readObjFromString(std::string(reinterpret_cast<const char*>(data), size), "fuzz.obj");
    const covariant::TriangleMesh& mesh = result.mesh;
    if (mesh.triangles.empty()) std::abort();
    if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) std::abort();
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        if (t[k] >= mesh.positions.size()) std::abort();
    for (const auto& p : mesh.positions)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
  } catch (const covariant::InputError&) {
  }
  return 0;
}
