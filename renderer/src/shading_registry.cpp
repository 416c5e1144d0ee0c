#include <covariant/renderer/shading_registry.h>

namespace covariant {

ShadingRegistry ShadingRegistry::builtIn() {
  ShadingRegistry registry;
  registry.add(worldShading());
  registry.add(adjointShading());
  registry.add(modelShading());
  registry.add(modelEuclideanShading());
  registry.add(tangentShading());
  registry.add(clipShading());
  registry.add(flattenedShading());
  return registry;
}

void ShadingRegistry::add(ShadingVariantInfo info) {
  for (ShadingVariantInfo& existing : variants_) {
    if (existing.name == info.name) {
      existing = std::move(info);
      return;
    }
  }
  variants_.push_back(std::move(info));
}

const ShadingVariantInfo* ShadingRegistry::find(std::string_view name) const {
  for (const ShadingVariantInfo& info : variants_)
    if (info.name == name) return &info;
  return nullptr;
}

std::string ShadingRegistry::names(std::string_view separator) const {
  std::string result;
  for (const ShadingVariantInfo& info : variants_) {
    if (!result.empty()) result += separator;
    result += info.name;
  }
  return result;
}

}  // namespace covariant
