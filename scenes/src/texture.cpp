#include <covariant/scenes/texture.h>

#include <covariant/util/input_error.h>

#include <OpenImageIO/imagecache.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

#include "texture_cache.h"

namespace covariant {

struct Texture::Registration {
  OIIO::ustring name;
  OIIO::TextureSystem::TextureHandle* handle = nullptr;
};

namespace {

// A name no file can have, unique in the process.
OIIO::ustring uniqueName() {
  static std::atomic<std::uint64_t> next{0};
  return OIIO::ustring("covariant texture #" + std::to_string(next++));
}

OIIO::TextureOpt::Wrap wrapOf(TextureWrap wrap) {
  if (wrap == TextureWrap::kClampToEdge) return OIIO::TextureOpt::WrapClamp;
  if (wrap == TextureWrap::kMirroredRepeat) return OIIO::TextureOpt::WrapMirror;
  return OIIO::TextureOpt::WrapPeriodic;
}

OIIO::TextureOpt::MipMode mipModeOf(MipFilter mip) {
  if (mip == MipFilter::kNone) return OIIO::TextureOpt::MipModeNoMIP;
  if (mip == MipFilter::kNearestLevel) return OIIO::TextureOpt::MipModeOneLevel;
  return OIIO::TextureOpt::MipModeTrilinear;
}

// `t` brought into a small range with the same wrapped result, so that the texel index of
// t * n fits an int inside the TextureSystem: one period for repeat (1) and mirror (2), just
// outside [0, 1] for clamp.
float reduce(float t, TextureWrap wrap) {
  if (!std::isfinite(t)) return 0.f;
  if (wrap == TextureWrap::kClampToEdge) return std::clamp(t, -1.f, 2.f);
  const float period = wrap == TextureWrap::kRepeat ? 1.f : 2.f;
  return t - period * std::floor(t / period);
}

// Whether the footprint covers more than one texel along some axis (minification).
bool minified(const Texture& texture, const UvFootprint& st) {
  const glm::vec2 size(float(texture.width), float(texture.height));
  const glm::vec2 x = glm::abs(st.dx) * size, y = glm::abs(st.dy) * size;
  return std::max({x.x, x.y, y.x, y.y}) > 1.f;
}

OIIO::TextureOpt options(const TextureSlot& slot, bool minifying) {
  OIIO::TextureOpt opt;
  opt.swrap = wrapOf(slot.wrapS);
  opt.twrap = wrapOf(slot.wrapT);
  opt.mipmode = mipModeOf(slot.mip);
  const bool closest = minifying ? slot.minNearest : slot.nearest;
  opt.interpmode = closest ? OIIO::TextureOpt::InterpClosest : OIIO::TextureOpt::InterpBilinear;
  return opt;
}

}  // namespace

Texture::Texture(int w, int h, std::vector<glm::vec3> linear)
    : width(w),
      height(h),
      texels(std::move(linear)),
      registration_(std::make_unique<Registration>()) {
  if (w <= 0 || h <= 0 || texels.size() != std::size_t(w) * std::size_t(h))
    throw std::invalid_argument("Texture: the texels do not fill width x height");
  OIIO::TextureSystem& ts = textureSystem();
  registration_->name = uniqueName();
  float probe[3];
  OIIO::TextureOpt opt;
  if (addToImageCache(registration_->name, *this))
    registration_->handle = ts.get_texture_handle(registration_->name);
  if (!registration_->handle ||
      !ts.texture(registration_->handle, nullptr, opt, 0.5f, 0.5f, 0, 0, 0, 0, 3, probe))
    throw ResourceError("the texture system cannot take the texture: " + ts.geterror());
}

Texture::~Texture() {
  textureSystem().imagecache()->invalidate(registration_->name, true);
}

std::uint64_t Texture::memoryBytes() const {
  const std::uint64_t bytes = texels.size() * sizeof(glm::vec3);
  return bytes + bytes * 4 / 3;  // the cache's copy: level 0 and the MIP levels below it
}

glm::vec3 sampleTexture(const TextureSlot& slot, glm::vec2 uv, const UvFootprint& footprint) {
  if (!slot.texture) return glm::vec3(1.f);
  const glm::vec3 st = slot.uvFromMesh * glm::vec3(uv, 1.f);
  const glm::mat2 linear(slot.uvFromMesh);
  const UvFootprint d{linear * footprint.dx, linear * footprint.dy};
  OIIO::TextureOpt opt = options(slot, minified(*slot.texture, d));
  OIIO::TextureSystem& ts = textureSystem();
  glm::vec3 rgb(1.f);
  // A lookup fails only if the cache cannot read texels it took at construction: white then.
  if (!ts.texture(slot.texture->registration().handle, ts.get_perthread_info(), opt,
                  reduce(st.x, slot.wrapS), reduce(st.y, slot.wrapT), d.dx.x, d.dx.y, d.dy.x,
                  d.dy.y, 3, &rgb.x))
    return glm::vec3(1.f);
  return rgb;
}

}  // namespace covariant
