// libFuzzer target: the scene loader on arbitrary bytes. Every input must load or throw
// InputError / ResourceError; a crash, a sanitizer report, a hang or any other exception is a
// bug (tests/corpus/README.md: how a crash becomes a corpus case). Whatever loads must be
// usable: every instance names an existing prototype and material, every mesh is valid.

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/input_error.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Relative mesh files resolve against the corpus folder, so that the seeds' OBJ cases load.
  static const std::string path = std::string(COVARIANT_CORPUS_DIR) + "/fuzz.json";
  try {
    const covariant::Scene scene =
        covariant::loadSceneFromString(std::string(reinterpret_cast<const char*>(data), size), path,
                                       covariant::fuzz::loadLimits());
    covariant::fuzz::checkModel(scene);
    covariant::fuzz::checkCamera(scene.camera);
  } catch (const covariant::InputError&) {
  } catch (const covariant::ResourceError&) {
  }
  return 0;
}
