#include <covariant/renderer/cull_filter.h>

#include <covariant/renderer/culling.h>

#include <memory>

namespace covariant {

namespace {

template <typename Setup>
HitFilter makeFilter(const Scene& traced, Setup (*setup)(const Affine&, const CullCamera&)) {
  const CullCamera camera = cullCameraOf(traced.camera);
  auto setups = std::make_shared<std::vector<Setup>>();
  setups->reserve(traced.instances.size());
  for (const Instance& instance : traced.instances)
    setups->push_back(setup(instance.worldFromObject, camera));
  const Scene* scene = &traced;  // outlives the trace that uses the filter
  return [scene, setups](const Ray&, const Hit& hit) {
    const Prototype& prototype = scene->prototypes[scene->instances[hit.instance].prototype];
    if (prototype.kind != PrototypeKind::kTriangles) return true;
    return !backFacing((*setups)[hit.instance], planeOfTriangle(prototype.mesh, hit.primitive));
  };
}

}  // namespace

PrimaryFilterFactory backFaceCullingFilter(CullSpace space) {
  return [space](const Scene& traced, const std::vector<InstanceTransforms>&) -> HitFilter {
    switch (space) {
      case CullSpace::kModeling:
        return makeFilter(traced, setupObjectSpaceCull);
      case CullSpace::kWorld:
        return makeFilter(traced, setupWorldSpaceCull);
      case CullSpace::kViewing:
        return makeFilter(traced, setupViewingSpaceCull);
      case CullSpace::kClipping:
        return makeFilter(traced, setupClippingSpaceCull);
    }
    return HitFilter();
  };
}

}  // namespace covariant
