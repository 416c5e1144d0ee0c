#pragma once

#include <covariant/renderer/shading_variant.h>
#include <string_view>
#include <vector>

namespace covariant {

// The shading variants by name. builtIn() holds the SPEC variants; a host (or a test) may add
// its own.
class ShadingRegistry {
 public:
  static ShadingRegistry builtIn();

  void add(ShadingVariantInfo info);  // replaces a variant of the same name
  const ShadingVariantInfo* find(std::string_view name) const;
  const std::vector<ShadingVariantInfo>& all() const { return variants_; }
  std::string names(std::string_view separator = "|") const;

 private:
  std::vector<ShadingVariantInfo> variants_;
};

// One function per built-in variant, each in its own shading_<name>.cpp.
ShadingVariantInfo worldShading();
ShadingVariantInfo adjointShading();
ShadingVariantInfo modelShading();
ShadingVariantInfo modelEuclideanShading();
ShadingVariantInfo tangentShading();
ShadingVariantInfo clipShading();
ShadingVariantInfo flattenedShading();

}  // namespace covariant
