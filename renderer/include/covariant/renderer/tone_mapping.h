#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <string>

namespace covariant {

// How linear radiance becomes a displayable value in [0, 1] (before the sRGB encoding).
enum class ToneMap {
  kClamp,       // min(max(x, 0), 1): values above 1 clip, per channel (shifts hue)
  kPbrNeutral,  // Khronos PBR Neutral: linear below 0.76, then a soft shoulder towards 1
};

// "clamp" or "pbr-neutral"; nullopt for any other name.
std::optional<ToneMap> parseToneMap(const std::string& name);
std::string toneMapNames();  // "clamp, pbr-neutral", for messages

// The Khronos PBR Neutral tone mapper (KhronosGroup/ToneMapping, PBR_Neutral.md): keeps base
// colours under 0.76 as written (up to a small toe offset near black) and compresses brighter
// values towards white instead of clipping each channel.
glm::vec3 pbrNeutral(glm::vec3 color);

glm::vec3 applyToneMap(ToneMap toneMap, const glm::vec3& color);

}  // namespace covariant
