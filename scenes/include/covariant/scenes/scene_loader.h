#pragma once

#include <covariant/scenes/scene.h>
#include <cstdint>
#include <limits>
#include <string>

namespace covariant {

// Upper bound on the number of leaf instances a scene may expand to before anything is allocated
// for them (groups multiply); beyond it loading fails with ResourceError.
struct LoadLimits {
  std::size_t maxInstances = 50'000'000;
  // Larger is treated as singular: Embree traces an instance through its own float inverse of
  // the matrix, and beyond about 1e7 float's rounding of A is of the order of sigma_min, so the
  // inverse can overflow and Embree's ray-validity assertion stops the process (seen at 9.9e7).
  double maxConditionNumber = 1e7;
  // Memory loading may use, by estimate (the parsed document, the instances, the meshes); a
  // scene that needs more fails with ResourceError before allocating. The command sets it to
  // what the machine has available (covariant/renderer/memory_budget.h); hosts should too.
  std::uint64_t maxBytes = std::numeric_limits<std::uint64_t>::max();
};

// Loads a scene file v1 (docs/scene-format.md). Throws InputError with FILE:LINE:COL for malformed
// JSON and with FILE: /json/pointer for everything else (unknown keys, wrong types, singular
// matrices, missing mesh files ...). Relative mesh paths resolve against the scene file's folder.
Scene loadScene(const std::string& path, const LoadLimits& limits = {});

// Same, from text already in memory; `path` names it in messages and anchors relative paths.
Scene loadSceneFromString(const std::string& text, const std::string& path,
                          const LoadLimits& limits = {});

}  // namespace covariant
