#include <covariant/renderer/shading_registry.h>

namespace covariant {

// The scene with every instance baked into world space (flattenScene): the Renderer traces the
// baked meshes for this variant, whose vertex normals were mapped by the normal matrix at bake
// time and whose face normals come from world winding (flipped for mirrors). Their transforms are
// the identity, so world shading is all that is left to do; analytic spheres, which cannot be
// baked, keep their instance matrix and world shading maps their normals as in `world`.
ShadingVariantInfo flattenedShading() {
  ShadingVariantInfo info = worldShading();
  info.name = "flattened";
  info.agreement = Agreement::kAlways;
  info.tracesFlattenedScene = true;
  return info;
}

}  // namespace covariant
