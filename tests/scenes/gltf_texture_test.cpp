// Textures from glTF files: baseColorTexture, emissiveTexture, metallicRoughnessTexture and
// occlusionTexture with their texture coordinate set, sampler and KHR_texture_transform, images
// embedded (data URI, buffer view) or beside the model, decoded from sRGB; the lookup's wrap and
// filter modes; and broken, huge and escaping images refused at their pointer.

#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/texture.h>
#include <covariant/util/input_error.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "gltf_writer.h"
#include "scratch_folder.h"

namespace covariant {
namespace {

using nlohmann::json;
using test::GltfWriter;

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
const std::vector<glm::vec2> kSet0 = {{0, 0}, {1, 0}, {0, 1}};
const std::vector<glm::vec2> kSet1 = {{0.25f, 0.5f}, {0.75f, 0.5f}, {0.25f, 1.f}};

// A 2x2 RGB PNG, written by OpenImageIO: red, green / blue, sRGB grey 128.
std::string pngBytes(int width = 2, int height = 2) {
  std::vector<std::uint8_t> pixels = {255, 0, 0, 0, 255, 0, 0, 0, 255, 128, 128, 128};
  pixels.resize(std::size_t(width * height * 3), 64);
  std::vector<unsigned char> out;
  OIIO::Filesystem::IOVecOutput memory(out);
  auto png = OIIO::ImageOutput::create("texture.png");
  png->set_ioproxy(&memory);
  EXPECT_TRUE(png->open("texture.png", OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8)));
  EXPECT_TRUE(png->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
  png->close();
  return std::string(out.begin(), out.end());
}

// One triangle with TEXCOORD_0 and TEXCOORD_1 whose material's base colour texture samples
// `set` through sampler `sampler` (none: -1) from image `image`.
GltfWriter texturedTriangle(const json& image, int set = 0, json sampler = nullptr) {
  GltfWriter w;
  const int material = w.addMaterial({1.f, 0.5f, 1.f, 1.f});
  json primitive = w.primitive(kTriangle, {}, {}, material);
  primitive["attributes"]["TEXCOORD_0"] = w.addVec2(kSet0);
  primitive["attributes"]["TEXCOORD_1"] = w.addVec2(kSet1);
  w.addMesh({primitive});
  w.addNode({{"mesh", 0}});
  w.setScene({0});
  w.doc["images"] = {image};
  json texture = {{"source", 0}};
  if (!sampler.is_null()) {
    w.doc["samplers"] = {sampler};
    texture["sampler"] = 0;
  }
  w.doc["textures"] = {texture};
  w.doc["materials"][material]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0},
                                                                              {"texCoord", set}};
  return w;
}

json dataUriImage() {
  return {{"uri", "data:image/png;base64," + test::base64(pngBytes())}};
}

void expectDecodedTexture(const TextureSlot& slot) {
  ASSERT_TRUE(slot.texture);
  ASSERT_EQ(slot.texture->width, 2);
  ASSERT_EQ(slot.texture->height, 2);
  EXPECT_EQ(slot.texture->at(0, 0), glm::vec3(1, 0, 0));
  EXPECT_EQ(slot.texture->at(1, 0), glm::vec3(0, 1, 0));
  EXPECT_EQ(slot.texture->at(0, 1), glm::vec3(0, 0, 1));
  // sRGB 128/255 is linear 0.21586 (the sRGB transfer function undone).
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(slot.texture->at(1, 1)[c], 0.21586f, 1e-5f);
}

std::string refusedAt(const std::string& path, GltfLimits limits = {}) {
  try {
    importGltf(path, {}, limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "loaded";
}

TEST(GltfTextures, BaseColourTextureWithItsSetAndSampler) {
  test::ScratchFolder dir("gltf_texture");
  const GltfWriter w = texturedTriangle(dataUriImage(), 1,
                                        {{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}});
  const GltfImport imported = importGltf(dir.write("textured.gltf", w.gltf()).string());
  const Material& material = imported.materials.at(0);
  EXPECT_EQ(material.albedo, glm::dvec3(1.0, 0.5, 1.0));
  const TextureSlot& slot = material.albedoTexture;
  expectDecodedTexture(slot);
  EXPECT_EQ(slot.texCoord, 1);
  EXPECT_EQ(slot.wrapS, TextureWrap::kClampToEdge);
  EXPECT_EQ(slot.wrapT, TextureWrap::kMirroredRepeat);
  EXPECT_TRUE(slot.nearest);
  EXPECT_FALSE(material.emissionTexture.texture);
  // Only the set the material samples is stored.
  const TriangleMesh& mesh = imported.prototypes.at(0).mesh;
  EXPECT_FALSE(mesh.hasTexcoords(0));
  ASSERT_EQ(mesh.texcoords[1].size(), 3u);
  EXPECT_EQ(mesh.texcoords[1][2], kSet1[2]);
}

TEST(GltfTextures, ImagesInABufferViewOrAFileBesideTheModel) {
  test::ScratchFolder dir("gltf_texture_sources");
  {
    GltfWriter w = texturedTriangle(json::object());
    w.doc["images"][0] = {{"bufferView", w.addView(pngBytes())}, {"mimeType", "image/png"}};
    const GltfImport imported = importGltf(dir.write("view.glb", w.glb()).string());
    expectDecodedTexture(imported.materials.at(0).albedoTexture);
  }
  {
    dir.write("images/checker.png", pngBytes());
    const GltfWriter w = texturedTriangle({{"uri", "images/checker.png"}});
    const GltfImport imported = importGltf(dir.write("file.gltf", w.gltf()).string());
    expectDecodedTexture(imported.materials.at(0).albedoTexture);
    EXPECT_TRUE(imported.prototypes.at(0).mesh.hasTexcoords(0));
  }
}

// KHR_texture_basisu: the KTX2 image is not decoded, whether the texture names it in the
// extension (the PNG fallback, here the texture's own source, is then used) or, against the
// extension's rules, as its own source (rendered without it, with a warning).
TEST(GltfTextures, Ktx2ImagesLoadWithoutBeingDecoded) {
  test::ScratchFolder dir("gltf_texture_ktx2");
  const json ktx2 = {{"uri", "data:image/ktx2;base64," + test::base64(std::string(80, 'k'))},
                     {"mimeType", "image/ktx2"}};
  GltfWriter w = texturedTriangle(dataUriImage());
  w.doc["extensionsUsed"] = {"KHR_texture_basisu"};
  w.doc["images"].push_back(ktx2);
  w.doc["textures"][0]["extensions"] = {{"KHR_texture_basisu", {{"source", 1}}}};
  const GltfImport fallback = importGltf(dir.write("fallback.gltf", w.gltf()).string());
  expectDecodedTexture(fallback.materials.at(0).albedoTexture);

  w.doc["textures"][0]["source"] = 1;
  const GltfImport without = importGltf(dir.write("ktx2.gltf", w.gltf()).string());
  EXPECT_FALSE(without.materials.at(0).albedoTexture.texture);
  ASSERT_EQ(without.warnings.size(), 1u);
  EXPECT_NE(without.warnings[0].find("texture 0 is a KTX2 image (KHR_texture_basisu), which is "
                                     "not decoded; the material is rendered without it"),
            std::string::npos)
      << without.warnings[0];
}

TEST(GltfTextures, EmissiveTextureAndTextureTransform) {
  test::ScratchFolder dir("gltf_texture_transform");
  GltfWriter w = texturedTriangle(dataUriImage());
  json& material = w.doc["materials"][0];
  material["emissiveFactor"] = {1, 1, 1};
  material["emissiveTexture"] = {{"index", 0},
                                 {"extensions",
                                  {{"KHR_texture_transform",
                                    {{"offset", {0.5, 0}},
                                     {"rotation", 1.5707963267948966},
                                     {"scale", {2, 1}},
                                     {"texCoord", 1}}}}}};
  w.doc["extensionsUsed"] = {"KHR_texture_transform"};
  const GltfImport imported = importGltf(dir.write("transform.gltf", w.gltf()).string());
  const TextureSlot& slot = imported.materials.at(0).emissionTexture;
  expectDecodedTexture(slot);
  EXPECT_EQ(slot.texCoord, 1);  // the extension's texCoord overrides the reference's 0
  EXPECT_TRUE(imported.prototypes.at(0).mesh.hasTexcoords(1));
  // The extension's uv' = T R S uv: scale (2, 1), rotate by pi/2 (u' = v, v' = -u), offset.
  const glm::vec3 uv = slot.uvFromMesh * glm::vec3(0.25f, 0.5f, 1.f);
  EXPECT_NEAR(uv.x, 0.5f + 0.5f, 1e-6f);
  EXPECT_NEAR(uv.y, 0.f - 0.5f, 1e-6f);
  // Both textures share the one decoded image.
  EXPECT_EQ(slot.texture, imported.materials.at(0).albedoTexture.texture);
  EXPECT_TRUE(imported.notes.empty()) << imported.notes.at(0);
}

TEST(GltfTextures, MetallicRoughnessOcclusionAndUnlit) {
  test::ScratchFolder dir("gltf_metallic_roughness");
  GltfWriter w = texturedTriangle(dataUriImage());
  json& material = w.doc["materials"][0];
  material["pbrMetallicRoughness"]["metallicFactor"] = 0.25;
  material["pbrMetallicRoughness"]["roughnessFactor"] = 0.75;
  material["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", 0}};
  material["occlusionTexture"] = {{"index", 0}, {"texCoord", 1}, {"strength", 0.4}};
  material["extensions"]["KHR_materials_unlit"] = json::object();
  w.doc["extensionsUsed"] = {"KHR_materials_unlit"};
  const GltfImport imported = importGltf(dir.write("pbr.gltf", w.gltf()).string());
  const Material& m = imported.materials.at(0);
  EXPECT_EQ(m.type, MaterialType::kPbr);
  EXPECT_EQ(m.albedo, glm::dvec3(1.0, 0.5, 1.0)) << "the base colour";
  EXPECT_EQ(m.metallic, 0.25);
  EXPECT_EQ(m.roughness, 0.75);
  EXPECT_EQ(m.occlusionStrength, 0.4);
  EXPECT_TRUE(m.unlit);
  // The data textures are linear: 128/255 stays 0.50196, not sRGB's 0.21586; the base colour
  // texture of the same image is sRGB-decoded, so the image is decoded twice.
  for (const TextureSlot* slot : {&m.metallicRoughnessTexture, &m.occlusionTexture}) {
    ASSERT_TRUE(slot->texture);
    EXPECT_NEAR(slot->texture->at(1, 1).g, 128.f / 255.f, 1e-6f);
    EXPECT_NE(slot->texture, m.albedoTexture.texture);
  }
  expectDecodedTexture(m.albedoTexture);
  EXPECT_EQ(m.metallicRoughnessTexture.texture, m.occlusionTexture.texture) << "decoded once";
  EXPECT_EQ(m.occlusionTexture.texCoord, 1);
  EXPECT_TRUE(imported.prototypes.at(0).mesh.hasTexcoords(1)) << "the occlusion's set is kept";
  EXPECT_TRUE(imported.notes.empty()) << imported.notes.at(0);
}

TEST(GltfTextures, MaterialsWithoutFactorsTakeGltfsDefaults) {
  test::ScratchFolder dir("gltf_pbr_defaults");
  GltfWriter w = texturedTriangle(dataUriImage());
  const Material m = importGltf(dir.write("defaults.gltf", w.gltf()).string()).materials.at(0);
  EXPECT_EQ(m.type, MaterialType::kPbr);
  EXPECT_EQ(m.metallic, 1.0);
  EXPECT_EQ(m.roughness, 1.0);
  EXPECT_FALSE(m.unlit);
  EXPECT_FALSE(m.metallicRoughnessTexture.texture);
  EXPECT_FALSE(m.occlusionTexture.texture);
}

TEST(GltfTextures, BrokenHugeAndEscapingImagesAreRefusedAtTheirPointer) {
  test::ScratchFolder dir("gltf_texture_bad");
  const std::string png = pngBytes();
  {
    const GltfWriter w = texturedTriangle(
        {{"uri", "data:image/png;base64," + test::base64(png.substr(0, png.size() / 2))}});
    const std::string path = dir.write("truncated.gltf", w.gltf()).string();
    EXPECT_EQ(refusedAt(path).rfind(path + ": /images/0: the PNG is truncated: its ", 0), 0u)
        << refusedAt(path);
  }
  {
    const std::string path =
        dir.write("huge.gltf", texturedTriangle(dataUriImage()).gltf()).string();
    GltfLimits limits;
    limits.maxImagePixels = 3;
    EXPECT_EQ(refusedAt(path, limits),
              path + ": /images/0: the image is 2x2, more than the limit of 3 pixels");
  }
  {
    const std::string path =
        dir.write("jpeg.gltf",
                  texturedTriangle({{"uri", "data:image/jpeg;base64,R0lGODdh"}}).gltf())
            .string();
    EXPECT_EQ(refusedAt(path), path + ": /images/0: the image is neither a PNG nor a JPEG file");
  }
  {
    dir.write("outside.png", png);
    const std::string path =
        dir.write("model/escape.gltf", texturedTriangle({{"uri", "../outside.png"}}).gltf())
            .string();
    EXPECT_EQ(refusedAt(path).rfind(path + ": /images/0/uri: \"..\" is not allowed", 0), 0u)
        << refusedAt(path);
  }
}

// The lookup itself: a 4x1 texture of texels 0..3 (red = index / 4).
TextureSlot rampSlot(TextureWrap wrap, bool nearest) {
  std::vector<glm::vec3> texels;
  for (int x = 0; x < 4; ++x) texels.emplace_back(float(x) / 4.f, 0.f, 1.f);
  TextureSlot slot;
  slot.texture = std::make_shared<Texture>(4, 1, std::move(texels));
  slot.wrapS = slot.wrapT = wrap;
  slot.nearest = nearest;
  return slot;
}

float red(const TextureSlot& slot, float u) {
  return sampleTexture(slot, {u, 0.5f}).r;
}

TEST(TextureLookup, WrapModesPerAxis) {
  const TextureSlot repeat = rampSlot(TextureWrap::kRepeat, true);
  const TextureSlot clamp = rampSlot(TextureWrap::kClampToEdge, true);
  const TextureSlot mirror = rampSlot(TextureWrap::kMirroredRepeat, true);
  EXPECT_EQ(red(repeat, 0.3f), 0.25f);
  EXPECT_EQ(red(repeat, -0.1f), 0.75f);  // texel 3
  EXPECT_EQ(red(repeat, 1.1f), 0.f);
  EXPECT_EQ(red(repeat, 1e9f + 0.3f), red(repeat, 0.3f - 1e9f));
  EXPECT_EQ(red(clamp, -0.1f), 0.f);
  EXPECT_EQ(red(clamp, 7.f), 0.75f);
  EXPECT_EQ(red(mirror, -0.1f), 0.f);   // mirrored back onto texel 0
  EXPECT_EQ(red(mirror, 1.1f), 0.75f);  // onto texel 3
  EXPECT_EQ(red(mirror, 2.1f), 0.f);
  EXPECT_EQ(sampleTexture(TextureSlot{}, {0.3f, 0.3f}), glm::vec3(1.f));  // unused slot
}

TEST(TextureLookup, BilinearBetweenTexelCentresAndTransformFirst) {
  const TextureSlot linear = rampSlot(TextureWrap::kClampToEdge, false);
  EXPECT_FLOAT_EQ(red(linear, 0.375f), 0.25f);  // texel 1's centre
  EXPECT_FLOAT_EQ(red(linear, 0.5f), 0.375f);   // halfway between texels 1 and 2
  EXPECT_FLOAT_EQ(red(linear, 0.0f), 0.f);      // clamped at the edge
  TextureSlot repeat = rampSlot(TextureWrap::kRepeat, false);
  EXPECT_FLOAT_EQ(red(repeat, 0.0f), 0.375f);                    // blends texels 3 and 0
  repeat.uvFromMesh = glm::mat3(1, 0, 0, 0, 1, 0, 0.25f, 0, 1);  // offset u by a texel
  EXPECT_FLOAT_EQ(red(repeat, 0.125f), 0.25f);
}

// Minification: a 4x4 texture whose columns are red 1, 0, 0, 0. A footprint of the whole
// texture reads the MIP level of one texel (their mean, 0.25) where the sampler blends levels;
// one of two texels reads level 1 (0.5, 0) where it takes the nearest level; without MIP
// levels (minFilter NEAREST or LINEAR) the full-resolution image by minFilter's rule.
TEST(TextureLookup, MinificationByTheSamplersMipAndMinFilter) {
  std::vector<glm::vec3> texels;
  for (int k = 0; k < 16; ++k) texels.emplace_back(k % 4 == 0 ? 1.f : 0.f, 0.f, 0.f);
  TextureSlot trilinear;
  trilinear.texture = std::make_shared<Texture>(4, 4, std::move(texels));
  const UvFootprint whole{{1.f, 0.f}, {0.f, 1.f}}, half{{0.5f, 0.f}, {0.f, 0.5f}};
  EXPECT_NEAR(sampleTexture(trilinear, {0.3f, 0.5f}, whole).r, 0.25f, 1e-5f);
  EXPECT_NEAR(sampleTexture(trilinear, {0.8f, 0.1f}, whole).r, 0.25f, 1e-5f);
  TextureSlot oneLevel = trilinear;
  oneLevel.mip = MipFilter::kNearestLevel;
  // u = 0.125 is a quarter texel left of level 1's texel 0: 3/4 of 0.5 and 1/4 of 0 (repeat).
  EXPECT_NEAR(sampleTexture(oneLevel, {0.125f, 0.5f}, half).r, 0.375f, 1e-5f);
  EXPECT_FLOAT_EQ(sampleTexture(oneLevel, {0.125f, 0.5f}).r, 1.f);  // a point: level 0
  TextureSlot noMip = trilinear;
  noMip.mip = MipFilter::kNone;
  noMip.minNearest = true;
  EXPECT_FLOAT_EQ(sampleTexture(noMip, {0.3f, 0.5f}, whole).r, 0.f);  // texel 1 itself
  EXPECT_FLOAT_EQ(sampleTexture(noMip, {0.3f, 0.5f}).r, 0.3f);        // magnified: bilinear
}

}  // namespace
}  // namespace covariant
