// libFuzzer target: the OBJ reader (covariant's checks, then tinyobjloader) on arbitrary text.
// Every input must give a mesh or an InputError; whatever is returned must be a valid mesh:
// every index inside the positions, normals either absent or one per position.

#include <covariant/scenes/obj_reader.h>
#include <covariant/util/input_error.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const covariant::ObjReadResult result = covariant::readObjFromString(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.obj");
    const covariant::TriangleMesh& mesh = result.mesh;
    if (mesh.triangles.empty()) std::abort();
    covariant::fuzz::checkMesh(mesh);
  } catch (const covariant::InputError&) {
  }
  return 0;
}
