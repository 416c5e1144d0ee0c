// libFuzzer target: the glTF importer (covariant's GLB and document checks, then tinygltf) on
// arbitrary bytes. importGltf reads a file, so each input is written to one file in a private
// temporary folder first: `.glb` when it starts with the GLB magic, `.gltf` otherwise. Every
// input must import or throw InputError / ResourceError; whatever is imported must be usable:
// every instance names an existing prototype and material, every mesh and texture is valid. The
// limits keep one input cheap.

#include <covariant/scenes/gltf_loader.h>
#include <covariant/util/input_error.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

#include "fuzz_checks.h"

namespace {

// One folder per fuzzing process (libFuzzer's -fork/-jobs run several), under TMPDIR.
const std::string& scratchFolder() {
  static const std::string folder = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/covariant_gltf_fuzz_XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror("gltf_loader_fuzzer: cannot create its temporary folder");
      std::abort();
    }
    return pattern;
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const covariant::GltfLimits gltfLimits = [] {
    covariant::GltfLimits l;
    l.maxFileBytes = std::uint64_t{1} << 20;
    l.maxBufferBytes = std::uint64_t{16} << 20;
    l.maxTotalBufferBytes = std::uint64_t{32} << 20;
    l.maxImagePixels = std::uint64_t{1} << 16;
    return l;
  }();
  const bool glb = size >= 4 && std::string(reinterpret_cast<const char*>(data), 4) == "glTF";
  const std::string path = scratchFolder() + (glb ? "/input.glb" : "/input.gltf");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) {
      std::fprintf(stderr, "gltf_loader_fuzzer: cannot write %s (the harness, not the importer)\n",
                   path.c_str());
      std::abort();
    }
  }
  try {
    const covariant::GltfImport model =
        covariant::importGltf(path, covariant::fuzz::loadLimits(), gltfLimits);
    covariant::fuzz::checkModel(model);
    if (model.camera) covariant::fuzz::checkCamera(*model.camera);
  } catch (const covariant::InputError&) {
  } catch (const covariant::ResourceError&) {
  }
  return 0;
}
