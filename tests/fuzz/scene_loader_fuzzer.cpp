// libFuzzer target: the scene loader on arbitrary bytes. Every input must load or throw
// InputError / ResourceError; a crash, a sanitizer report, a hang or any other exception is a
// bug (tests/corpus/README.md: how a crash becomes a corpus case). The limits keep one input
// cheap: no mesh over 32 MiB (a 4096x4096 sphere would take seconds), few instances.

#include <covariant/geometry/input_error.h>
#include <covariant/scenes/scene_loader.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const covariant::LoadLimits limits = [] {
    covariant::LoadLimits l;
    l.maxInstances = 100'000;
    l.maxBytes = std::uint64_t{32} << 20;
    return l;
  }();
  // Relative mesh files resolve against the corpus folder, so that the seeds' OBJ cases load.
  static const std::string path = std::string(COVARIANT_CORPUS_DIR) + "/fuzz.json";
  try {
    covariant::loadSceneFromString(std::string(reinterpret_cast<const char*>(data), size), path, limits);
  } catch (const covariant::InputError&) {
  } catch (const covariant::ResourceError&) {
  }
  return 0;
}
