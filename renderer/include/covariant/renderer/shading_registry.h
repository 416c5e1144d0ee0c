#pragma once

#include <covariant/renderer/shading_variant.h>
#include <string_view>
#include <vector>

namespace covariant {

// The shading variants by name. builtIn() holds the documented variants, one line each in
// src/variants/variants.h; a host (or a test) may add its own. Help strings, option checks,
// `validate` and the tests take the names from here.
class ShadingRegistry {
 public:
  static ShadingRegistry builtIn();

  void add(ShadingVariantInfo info);  // replaces a variant of the same name
  const ShadingVariantInfo* find(std::string_view name) const;
  const ShadingVariantInfo& get(std::string_view name) const;  // std::out_of_range if missing
  const std::vector<ShadingVariantInfo>& all() const& { return variants_; }
  // `for (auto& v : ShadingRegistry::builtIn().all())` would read a destroyed registry.
  const std::vector<ShadingVariantInfo>& all() const&& = delete;
  std::string names(std::string_view separator = "|") const;

 private:
  std::vector<ShadingVariantInfo> variants_;
};

}  // namespace covariant
