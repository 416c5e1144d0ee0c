#include "texture_cache.h"

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <cstring>

namespace covariant {

namespace {

// The configuration hint that carries the Texture to its TexelInput (the cache passes the hints
// of add_file to every open, also when it reopens an image it had closed).
constexpr const char* kTexelsHint = "covariant:texels";

// An ImageInput that reads a Texture's linear RGB texels from memory, one scanline at a time.
class TexelInput final : public OIIO::ImageInput {
 public:
  const char* format_name() const override { return "covariant-texels"; }

  bool open(const std::string& name, OIIO::ImageSpec&) override {
    errorfmt("{}: texels come only from memory", name);
    return false;
  }

  bool open(const std::string& name, OIIO::ImageSpec& spec,
            const OIIO::ImageSpec& config) override {
    const OIIO::ParamValue* hint = config.find_attribute(kTexelsHint, OIIO::TypeDesc::PTR);
    if (!hint) return open(name, spec);
    texture_ = *static_cast<const Texture* const*>(hint->data());
    m_spec = OIIO::ImageSpec(texture_->width, texture_->height, 3, OIIO::TypeDesc::FLOAT);
    spec = m_spec;
    return true;
  }

  bool close() override { return true; }

  bool read_native_scanline(int subimage, int miplevel, int y, int, void* data) override {
    if (subimage != 0 || miplevel != 0 || y < 0 || y >= texture_->height) return false;
    std::memcpy(data, &texture_->at(0, y), std::size_t(texture_->width) * sizeof(glm::vec3));
    return true;
  }

 private:
  const Texture* texture_ = nullptr;
};

OIIO::ImageInput* createTexelInput() {
  return new TexelInput;
}

}  // namespace

OIIO::TextureSystem& textureSystem() {
  static OIIO::TextureSystem* const system = [] {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(/*shared=*/false);
    OIIO::ImageCache* cache = ts->imagecache();
    cache->attribute("automip", 1);
    cache->attribute("autotile", 64);
    return ts;
  }();
  return *system;
}

bool addToImageCache(OIIO::ustring name, const Texture& texture) {
  OIIO::ImageSpec config;
  const Texture* pointer = &texture;
  config.attribute(kTexelsHint, OIIO::TypeDesc::PTR, &pointer);
  return textureSystem().imagecache()->add_file(name, createTexelInput, &config);
}

}  // namespace covariant
