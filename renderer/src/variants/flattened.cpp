#include <covariant/renderer/shading_variant.h>

namespace covariant {

// The scene with every instance baked into world space (flattenScene): the Renderer traces the
// baked meshes for this variant, whose vertex normals were mapped by the normal matrix at bake
// time and whose face normals come from world winding (flipped for mirrors). Their transforms are
// the identity, so world shading is all that is left to do; analytic spheres, which cannot be
// baked, keep their instance matrix and world shading maps their normals as in `world`.
ShadingVariantInfo worldShading();  // variants/world.cpp

ShadingVariantInfo flattenedShading() {
  ShadingVariantInfo info = worldShading();
  info.name = "flattened";
  info.description =
      "no instances: vertices baked to world space, normals from world winding (flipped for "
      "mirrors)";
  info.equations = {1, 2, 9};
  info.agreement = Agreement::kAlways;
  info.tracesFlattenedScene = true;
  return info;
}

}  // namespace covariant
