#include <covariant/renderer/tone_mapping.h>

#include <algorithm>

namespace covariant {

std::optional<ToneMap> parseToneMap(const std::string& name) {
  if (name == "clamp") return ToneMap::kClamp;
  if (name == "pbr-neutral") return ToneMap::kPbrNeutral;
  return std::nullopt;
}

std::string toneMapNames() {
  return "clamp, pbr-neutral";
}

glm::vec3 pbrNeutral(glm::vec3 color) {
  constexpr float kStartCompression = 0.8f - 0.04f;
  constexpr float kDesaturation = 0.15f;
  const float x = std::min(color.r, std::min(color.g, color.b));
  const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
  color -= offset;
  const float peak = std::max(color.r, std::max(color.g, color.b));
  if (peak < kStartCompression) return color;
  constexpr float d = 1.f - kStartCompression;
  const float newPeak = 1.f - d * d / (peak + d - kStartCompression);
  color *= newPeak / peak;
  const float g = 1.f - 1.f / (kDesaturation * (peak - newPeak) + 1.f);
  return glm::mix(color, glm::vec3(newPeak), g);
}

glm::vec3 applyToneMap(ToneMap toneMap, const glm::vec3& color) {
  switch (toneMap) {
    case ToneMap::kClamp:
      return glm::clamp(color, 0.f, 1.f);
    case ToneMap::kPbrNeutral:
      return pbrNeutral(color);
  }
  return color;
}

}  // namespace covariant
