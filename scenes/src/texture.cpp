#include <covariant/scenes/texture.h>

#include <algorithm>
#include <cmath>

namespace covariant {

namespace {

// Texel index `i` (any integer) of an axis of `n` texels, by the wrap mode.
int wrapIndex(long i, int n, TextureWrap wrap) {
  const long size = n;
  if (wrap == TextureWrap::kClampToEdge) return static_cast<int>(std::clamp(i, 0L, size - 1));
  if (wrap == TextureWrap::kRepeat) return static_cast<int>(((i % size) + size) % size);
  const long m = ((i % (2 * size)) + 2 * size) % (2 * size);
  return static_cast<int>(m < size ? m : 2 * size - 1 - m);
}

// `t` brought into a small range with the same wrapped result, so that the texel index of
// t * n fits a long: one period for repeat (1) and mirror (2), just outside [0, 1] for clamp.
double reduce(double t, TextureWrap wrap) {
  if (!std::isfinite(t)) return 0.0;
  if (wrap == TextureWrap::kClampToEdge) return std::clamp(t, -1.0, 2.0);
  const double period = wrap == TextureWrap::kRepeat ? 1.0 : 2.0;
  return t - period * std::floor(t / period);
}

glm::vec3 nearestTexel(const Texture& texture, const TextureSlot& slot, double s, double t) {
  const auto x = static_cast<long>(std::floor(s * texture.width));
  const auto y = static_cast<long>(std::floor(t * texture.height));
  return texture.at(wrapIndex(x, texture.width, slot.wrapS),
                    wrapIndex(y, texture.height, slot.wrapT));
}

// Texel centres sit at half-integers; between four of them the weights are linear.
glm::vec3 bilinear(const Texture& texture, const TextureSlot& slot, double s, double t) {
  const double x = s * texture.width - 0.5, y = t * texture.height - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y);
  const auto fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const int xa = wrapIndex(static_cast<long>(x0), texture.width, slot.wrapS);
  const int xb = wrapIndex(static_cast<long>(x0) + 1, texture.width, slot.wrapS);
  const int ya = wrapIndex(static_cast<long>(y0), texture.height, slot.wrapT);
  const int yb = wrapIndex(static_cast<long>(y0) + 1, texture.height, slot.wrapT);
  const glm::vec3 top = glm::mix(texture.at(xa, ya), texture.at(xb, ya), fx);
  const glm::vec3 bottom = glm::mix(texture.at(xa, yb), texture.at(xb, yb), fx);
  return glm::mix(top, bottom, fy);
}

}  // namespace

glm::vec3 sampleTexture(const TextureSlot& slot, glm::vec2 uv) {
  if (!slot.texture) return glm::vec3(1.f);
  const glm::vec3 st = slot.uvFromMesh * glm::vec3(uv, 1.f);
  const double s = reduce(st.x, slot.wrapS), t = reduce(st.y, slot.wrapT);
  return slot.nearest ? nearestTexel(*slot.texture, slot, s, t)
                      : bilinear(*slot.texture, slot, s, t);
}

}  // namespace covariant
