#include <covariant/renderer/shading_registry.h>

#include <stdexcept>

namespace covariant {

// Each built-in variant's entry, defined in its own file under variants/.
#define COVARIANT_SHADING_VARIANT(function) ShadingVariantInfo function();
#include "variants/variants.h"
#undef COVARIANT_SHADING_VARIANT

ShadingRegistry ShadingRegistry::builtIn() {
  ShadingRegistry registry;
#define COVARIANT_SHADING_VARIANT(function) registry.add(function());
#include "variants/variants.h"
#undef COVARIANT_SHADING_VARIANT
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

const ShadingVariantInfo& ShadingRegistry::get(std::string_view name) const {
  if (const ShadingVariantInfo* info = find(name)) return *info;
  throw std::out_of_range("no shading variant named " + std::string(name));
}

std::string ShadingRegistry::names(std::string_view separator) const {
  std::string result;
  for (const ShadingVariantInfo& info : variants_) {
    if (!result.empty()) result += separator;
    result += info.name;
  }
  return result;
}

std::string equationList(const ShadingVariantInfo& info) {
  std::string result;
  for (int equation : info.equations)
    result += (result.empty() ? "eq. " : ", ") + std::to_string(equation);
  return result;
}

std::string_view toString(Agreement agreement) {
  return agreement == Agreement::kAlways ? "always" : "similarities only";
}

}  // namespace covariant
