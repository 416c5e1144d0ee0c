#pragma once

// glTF materials as the renderer shades them: metallic-roughness (MaterialType::kPbr) with
// baseColorFactor times baseColorTexture as the base colour, metallicFactor and roughnessFactor
// times metallicRoughnessTexture's B and G, occlusionTexture with its strength,
// KHR_materials_unlit, and emissiveFactor (times KHR_materials_emissive_strength) times
// emissiveTexture; normalTexture, alphaMode, alphaCutoff and doubleSided. A texture slot carries
// its texture coordinate set, its sampler's wrap modes, magnification and minification filters and
// the KHR_texture_transform matrix; images are decoded on first use (texture_image.h) and shared
// between the materials that use them.

#include <covariant/scenes/scene.h>

#include <tiny_gltf.h>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "texture_image.h"

namespace covariant {

// The texture coordinate set a texture reference samples (KHR_texture_transform's texCoord
// overrides the reference's own): TextureInfo, NormalTextureInfo or OcclusionTextureInfo.
template <typename Info>
int texCoordOf(const Info& info);

class GltfMaterialReader {
 public:
  // `memoryBudget` (LoadLimits::maxBytes) caps what all decoded images together may take.
  GltfMaterialReader(const tinygltf::Model& model, std::string file, std::uint64_t maxImagePixels,
                     std::uint64_t memoryBudget);

  // Material `index` (>= 0) of the model. Throws InputError "FILE: /images/N" for images that
  // cannot be decoded or exceed the pixel limit, ResourceError when the decoded images exceed
  // the memory budget; appends a warning for a texture without a
  // PNG or JPEG source, which is then not used.
  Material read(int index, std::vector<std::string>& warnings);

 private:
  template <typename Info>
  TextureSlot slot(const Info& info, const std::string& pointer, std::vector<std::string>& warnings,
                   TexelEncoding encoding = TexelEncoding::kSrgb);
  void readMetallicRoughness(const tinygltf::Material& source, const std::string& here,
                             Material& material, std::vector<std::string>& warnings);
  // Normal maps, alpha and sidedness: normalTexture (linear) with its scale, baseColorFactor's
  // alpha and the base colour texture's alpha channel, alphaMode, alphaCutoff, doubleSided.
  void readSurface(const tinygltf::Material& source, const std::string& here, Material& material,
                   std::vector<std::string>& warnings);
  const DecodedImage& image(int index, TexelEncoding encoding);

  const tinygltf::Model& model_;
  std::string file_;
  std::uint64_t maxImagePixels_;
  std::uint64_t memoryBudget_;
  std::uint64_t decodedBytes_ = 0;
  // Decoded so far, by image and encoding (an image may serve as colour and as data).
  std::map<std::pair<int, TexelEncoding>, DecodedImage> images_;
};

}  // namespace covariant
