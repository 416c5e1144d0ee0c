#include "gltf_material.h"

#include <covariant/util/input_error.h>

#include <cmath>

#include "texture_image.h"

namespace covariant {

namespace {

constexpr int kNearest = 9728, kLinear = 9729;
constexpr int kNearestMipmapNearest = 9984, kLinearMipmapNearest = 9985;
constexpr int kNearestMipmapLinear = 9986;
constexpr int kClampToEdge = 33071, kMirroredRepeat = 33648;

// emissiveFactor times KHR_materials_emissive_strength's emissiveStrength.
glm::dvec3 emission(const tinygltf::Material& material) {
  const std::vector<double>& factor = material.emissiveFactor;
  if (factor.size() < 3) return glm::dvec3(0.0);
  double strength = 1.0;
  if (const auto it = material.extensions.find("KHR_materials_emissive_strength");
      it != material.extensions.end() && it->second.Has("emissiveStrength"))
    strength = it->second.Get("emissiveStrength").GetNumberAsDouble();
  return strength * glm::dvec3(factor[0], factor[1], factor[2]);
}

TextureWrap wrapOf(int mode) {
  if (mode == kClampToEdge) return TextureWrap::kClampToEdge;
  if (mode == kMirroredRepeat) return TextureWrap::kMirroredRepeat;
  return TextureWrap::kRepeat;
}

// minFilter: whether it reads MIP levels, and which texel of one.
void applyMinFilter(int mode, TextureSlot& slot) {
  if (mode == kNearest || mode == kLinear) slot.mip = MipFilter::kNone;
  if (mode == kNearestMipmapNearest || mode == kLinearMipmapNearest)
    slot.mip = MipFilter::kNearestLevel;
  slot.minNearest =
      mode == kNearest || mode == kNearestMipmapNearest || mode == kNearestMipmapLinear;
}

template <typename Info>
const tinygltf::Value* transformOf(const Info& info) {
  const auto it = info.extensions.find("KHR_texture_transform");
  return it == info.extensions.end() ? nullptr : &it->second;
}

glm::vec2 pairOf(const tinygltf::Value& transform, const char* key, float fallback) {
  if (!transform.Has(key)) return glm::vec2(fallback);
  const tinygltf::Value& v = transform.Get(key);
  return {float(v.Get(0).GetNumberAsDouble()), float(v.Get(1).GetNumberAsDouble())};
}

// KHR_texture_transform's matrix T * R * S (column-major, as its specification writes it).
glm::mat3 uvTransform(const tinygltf::Value& transform) {
  const glm::vec2 offset = pairOf(transform, "offset", 0.f),
                  scale = pairOf(transform, "scale", 1.f);
  const float rotation =
      transform.Has("rotation") ? float(transform.Get("rotation").GetNumberAsDouble()) : 0.f;
  const float c = std::cos(rotation), s = std::sin(rotation);
  const glm::mat3 t(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
  const glm::mat3 r(c, -s, 0, s, c, 0, 0, 0, 1);
  const glm::mat3 sc(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
  return t * r * sc;
}

bool hasExtension(const tinygltf::Material& material, const char* name) {
  return material.extensions.find(name) != material.extensions.end();
}

}  // namespace

template <typename Info>
int texCoordOf(const Info& info) {
  const tinygltf::Value* transform = transformOf(info);
  if (transform && transform->Has("texCoord")) return transform->Get("texCoord").GetNumberAsInt();
  return info.texCoord;
}
template int texCoordOf(const tinygltf::TextureInfo&);
template int texCoordOf(const tinygltf::NormalTextureInfo&);
template int texCoordOf(const tinygltf::OcclusionTextureInfo&);

GltfMaterialReader::GltfMaterialReader(const tinygltf::Model& model, std::string file,
                                       std::uint64_t maxImagePixels, std::uint64_t memoryBudget)
    : model_(model),
      file_(std::move(file)),
      maxImagePixels_(maxImagePixels),
      memoryBudget_(memoryBudget) {}

Material GltfMaterialReader::read(int index, std::vector<std::string>& warnings) {
  const tinygltf::Material& source = model_.materials[static_cast<std::size_t>(index)];
  const std::string here = "/materials/" + std::to_string(index);
  Material material;
  material.name = source.name.empty() ? "material " + std::to_string(index) : source.name;
  const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
  const std::vector<double>& factor = pbr.baseColorFactor;
  if (factor.size() >= 3) material.albedo = glm::dvec3(factor[0], factor[1], factor[2]);
  material.emission = emission(source);
  material.albedoTexture =
      slot(pbr.baseColorTexture, here + "/pbrMetallicRoughness/baseColorTexture", warnings);
  material.emissionTexture = slot(source.emissiveTexture, here + "/emissiveTexture", warnings);
  readMetallicRoughness(source, here, material, warnings);
  readSurface(source, here, material, warnings);
  return material;
}

void GltfMaterialReader::readMetallicRoughness(const tinygltf::Material& source,
                                               const std::string& here, Material& material,
                                               std::vector<std::string>& warnings) {
  const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
  material.type = MaterialType::kPbr;
  material.metallic = pbr.metallicFactor;
  material.roughness = pbr.roughnessFactor;
  material.unlit = hasExtension(source, "KHR_materials_unlit");
  material.metallicRoughnessTexture =
      slot(pbr.metallicRoughnessTexture, here + "/pbrMetallicRoughness/metallicRoughnessTexture",
           warnings, TexelEncoding::kLinear);
  material.occlusionTexture =
      slot(source.occlusionTexture, here + "/occlusionTexture", warnings, TexelEncoding::kLinear);
  material.occlusionStrength = source.occlusionTexture.strength;
}

namespace {

// tinygltf keeps the mimeType of images in buffer views only; a URI says it by its own prefix or
// extension.
bool isKtx2(const tinygltf::Image& image) {
  const std::string& uri = image.uri;
  return image.mimeType == "image/ktx2" || uri.rfind("data:image/ktx2;", 0) == 0 ||
         (uri.size() >= 5 && uri.compare(uri.size() - 5, 5, ".ktx2") == 0);
}

}  // namespace

void GltfMaterialReader::readSurface(const tinygltf::Material& source, const std::string& here,
                                     Material& material, std::vector<std::string>& warnings) {
  const std::vector<double>& factor = source.pbrMetallicRoughness.baseColorFactor;
  if (factor.size() >= 4) material.alpha = factor[3];
  const tinygltf::TextureInfo& base = source.pbrMetallicRoughness.baseColorTexture;
  if (material.albedoTexture.texture) {
    material.alphaTexture = material.albedoTexture;
    material.alphaTexture.texture =
        image(model_.textures[std::size_t(base.index)].source, TexelEncoding::kSrgb).alpha;
  }
  // glTF's default is OPAQUE; tinygltf leaves the string as written.
  if (source.alphaMode == "MASK") material.alphaMode = AlphaMode::kMask;
  if (source.alphaMode == "BLEND") material.alphaMode = AlphaMode::kBlend;
  material.alphaCutoff = source.alphaCutoff;
  material.doubleSided = source.doubleSided;
  material.normalTexture =
      slot(source.normalTexture, here + "/normalTexture", warnings, TexelEncoding::kLinear);
  material.normalScale = source.normalTexture.scale;
}

template <typename Info>
TextureSlot GltfMaterialReader::slot(const Info& info, const std::string& pointer,
                                     std::vector<std::string>& warnings, TexelEncoding encoding) {
  TextureSlot slot;
  if (info.index < 0) return slot;
  const tinygltf::Texture& texture = model_.textures[static_cast<std::size_t>(info.index)];
  if (texture.source < 0) {
    warnings.push_back(file_ + ": " + pointer + ": texture " + std::to_string(info.index) +
                       " has no PNG or JPEG source; the material is rendered without it");
    return slot;
  }
  // KHR_texture_basisu's images are not decoded here.
  if (isKtx2(model_.images[static_cast<std::size_t>(texture.source)])) {
    warnings.push_back(file_ + ": " + pointer + ": texture " + std::to_string(info.index) +
                       " is a KTX2 image (KHR_texture_basisu), which is not decoded; the "
                       "material is rendered without it");
    return slot;
  }
  slot.texCoord = texCoordOf(info);
  if (slot.texCoord > 1) {
    warnings.push_back(file_ + ": " + pointer + ": texture coordinate set " +
                       std::to_string(slot.texCoord) +
                       " is not read (only 0 and 1); the material is rendered without the texture");
    return TextureSlot{};
  }
  slot.texture = image(texture.source, encoding).color;
  if (texture.sampler >= 0) {
    const tinygltf::Sampler& sampler = model_.samplers[static_cast<std::size_t>(texture.sampler)];
    slot.wrapS = wrapOf(sampler.wrapS);
    slot.wrapT = wrapOf(sampler.wrapT);
    slot.nearest = sampler.magFilter == kNearest;
    applyMinFilter(sampler.minFilter, slot);
  }
  if (const tinygltf::Value* transform = transformOf(info))
    slot.uvFromMesh = uvTransform(*transform);
  return slot;
}

const DecodedImage& GltfMaterialReader::image(int index, TexelEncoding encoding) {
  DecodedImage& decoded = images_[{index, encoding}];
  if (decoded.color) return decoded;
  const tinygltf::Image& source = model_.images[static_cast<std::size_t>(index)];
  const std::string location = file_ + ": /images/" + std::to_string(index);
  if (source.image.empty()) throw InputError(location, "the image's bytes could not be read");
  decoded = decodeImage(std::string(source.image.begin(), source.image.end()), maxImagePixels_,
                        location, encoding);
  decodedBytes_ += decoded.memoryBytes();
  if (decodedBytes_ > memoryBudget_ / 4)
    throw ResourceError(location + ": the decoded textures need " + std::to_string(decodedBytes_) +
                        " bytes, more than a quarter of the memory budget (" +
                        std::to_string(memoryBudget_) + " bytes)");
  return decoded;
}

}  // namespace covariant
