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

namespace {

struct EquationText {
  int first, last;  // the equations first..last state it together
  const char* text;
};

// The derivation's equations (docs/design.md, "Equations of the derivation"): subscript m is
// modeling (object) space, w world space; A and t are the instance's linear part and translation.
constexpr const char* kWorldCosine = "world cosine n·l / (|n| |l|)";
constexpr const char* kModelingCosine =
    "the world cosine computed in modeling space: n_m·l_m / (|n_w| |l_w|)";
constexpr EquationText kEquations[] = {
    {1, 2, "tangents t = p₁ − p₀, plane normal n = t₁ × t₂"},
    {4, 7, "points map by A p + t, tangents by A t"},
    {9, 9, "normals map by the inverse transpose: n_w = A⁻ᵀ n_m"},
    {10, 10, "the adjoint cof(A) = det(A) A⁻ᵀ"},
    {11, 11, "N = sign(det A) cof(A): normals by the adjoint, no division"},
    {12, 12, "gradient normal n = ∂p/∂u × ∂p/∂v"},
    {13, 13, "rigid A: A⁻¹ = Aᵀ, so normals map by A"},
    {14, 14, kWorldCosine},
    {15, 15, "into modeling space: x_m = A⁻¹ (x_w − t)"},
    {16, 16, kModelingCosine},
    {17, 17, "the metric norm |v|² = vᵀ G v"},
    {18, 18, "the metric G = AᵀA, and G⁻¹ = A⁻¹ A⁻ᵀ (|n_w|² = n_mᵀ G⁻¹ n_m)"},
    {19, 19, kModelingCosine},
    {20, 20, kWorldCosine},
    {21, 21, "the clip-space numerator (Q⁻ᵀ n)·(Q l), Q = C V M"},
    {22, 23, "the plane π = (n, −n·p₀)"},
    {24, 24, "visible iff π·e > 0"},
    {25, 25, "the eye in modeling space (A⁻¹ (e − t), 1)"},
    {26, 26, "M⁻ᵀ from A⁻¹"},
    {27, 27, "world plane M⁻ᵀ π"},
    {28, 30, "viewing space: the eye is the origin, the test reads π_w"},
    {31, 32, "V = [B s; 0 1], V M"},
    {33, 33, "clipping-space plane (C V M)⁻ᵀ π"},
    {34, 34,
     "the sampling frame t = e_x + s a n_x (n + s e_z), b = s e_y + a n_y (n + s e_z), "
     "s = sign(n_z), a = −1 / (s + n_z)"},
    {35, 35,
     "the sampling frame in modeling space: axes A⁻¹ e_i, normal G⁻¹ n / |n|_G⁻¹; A maps "
     "it onto the world frame"},
    {36, 36,
     "the sampling frame in clipping space: axes C V e_i, covectors (C V)⁻ᵀ e_i; "
     "(C V)⁻¹ maps it onto the world frame"},
};

}  // namespace

std::string_view equationFormula(int number) {
  for (const EquationText& e : kEquations)
    if (number >= e.first && number <= e.last) return e.text;
  return {};
}

std::string_view toString(Agreement agreement) {
  return agreement == Agreement::kAlways ? "always" : "similarities only";
}

}  // namespace covariant
