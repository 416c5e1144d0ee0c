#pragma once

#include <covariant/scenes/scene.h>

namespace covariant {

// What an instance without a material gets, in every scene format: grey diffuse, "default".
inline Material defaultMaterial() {
  Material material;
  material.name = "default";
  return material;
}

}  // namespace covariant
