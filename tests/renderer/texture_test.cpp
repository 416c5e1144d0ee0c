// Textures are looked up at the hit and feed every shading variant the same albedo: a sheared
// quad whose texture coordinates map its object-space square onto a 4x4 texture (nearest
// texels), under an ambient light of 1 with a white albedo, shows on every pixel exactly the
// texel at the object-space point it hit; with a bilinear, transformed, repeating texture and
// real lights, `validate` finds every variant that must agree with the reference in agreement;
// a minified checker is filtered over each pixel's footprint.

#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "colour_at_hit.h"
#include "test_scenes.h"

namespace covariant {
namespace {

constexpr int kTexels = 4;

glm::vec3 texelColour(int x, int y) {
  return {float(x + 1) / 8.f, float(y + 1) / 8.f, 0.5f + 0.1f * float(x == y)};
}

std::shared_ptr<const Texture> checkerTexture() {
  std::vector<glm::vec3> texels;
  for (int y = 0; y < kTexels; ++y)
    for (int x = 0; x < kTexels; ++x) texels.push_back(texelColour(x, y));
  return std::make_shared<Texture>(kTexels, kTexels, std::move(texels));
}

Scene texturedScene(const TextureSlot& slot, const Affine& m) {
  Scene scene = test::emptyScene(128, 128);
  scene.materials[0].albedo = glm::dvec3(1.0);
  scene.materials[0].albedoTexture = slot;
  test::addInstance(scene, test::addPrototype(scene, "quad", test::texturedQuad()), m);
  return scene;
}

TEST(Textures, EveryVariantShadesTheTexelAtTheHit) {
  TextureSlot slot;
  slot.texture = checkerTexture();
  slot.nearest = true;
  const Affine m{test::shearMatrix(), {0.0, 0.0, 0.0}};
  Scene scene = texturedScene(slot, m);
  Light ambient;
  ambient.type = LightType::kAmbient;
  scene.lights = {ambient};
  const auto expected = [](const glm::dvec3& p) -> std::optional<glm::dvec3> {
    const double s = (p.x + 1.0) / 2.0 * kTexels, t = (1.0 - p.y) / 2.0 * kTexels;
    const double near = 0.05;  // texel borders: the hit's rounding may pick either side
    if (std::abs(s - std::round(s)) < near || std::abs(t - std::round(t)) < near)
      return std::nullopt;
    return glm::dvec3(
        texelColour(std::clamp(int(s), 0, kTexels - 1), std::clamp(int(t), 0, kTexels - 1)));
  };
  for (const test::HitComparison& c : test::compareAtHits(scene, m, expected)) {
    SCOPED_TRACE(c.variant);
    EXPECT_GT(c.compared, 500);
    EXPECT_LT(c.worst, 1e-5);
  }
}

// A texel-sized checker of 512 x 512 on a quad some 44 pixels wide: about twelve texels fall in a
// pixel. The lookup is filtered over the pixel's footprint, so every MIP level it reads (each
// averages 2 x 2 blocks or more of the checker) shows 0.5 grey in every variant; a point
// lookup of the full-resolution image would show each pixel black or white.
TEST(Textures, AMinifiedTextureIsFilteredOverThePixelsFootprint) {
  constexpr int kChecker = 512;
  std::vector<glm::vec3> texels;
  for (int y = 0; y < kChecker; ++y)
    for (int x = 0; x < kChecker; ++x) texels.emplace_back(float((x + y) % 2));
  TextureSlot slot;
  slot.texture = std::make_shared<Texture>(kChecker, kChecker, std::move(texels));
  const Affine m{test::shearMatrix(), {0.0, 0.0, 0.0}};
  Scene scene = texturedScene(slot, m);
  Light ambient;
  ambient.type = LightType::kAmbient;
  scene.lights = {ambient};
  const auto grey = [](const glm::dvec3&) -> std::optional<glm::dvec3> { return glm::dvec3(0.5); };
  for (const test::HitComparison& c : test::compareAtHits(scene, m, grey)) {
    SCOPED_TRACE(c.variant);
    EXPECT_GT(c.compared, 500);
    EXPECT_LT(c.worst, 1e-3);
  }
}

TEST(Textures, ValidateStaysExactOnATexturedScene) {
  TextureSlot slot;
  slot.texture = checkerTexture();
  slot.wrapS = TextureWrap::kMirroredRepeat;
  slot.uvFromMesh = glm::mat3(1.5f, 0.4f, 0.f, -0.4f, 1.5f, 0.f, 0.1f, 0.2f, 1.f);
  const Scene scene = texturedScene(slot, {test::shearMatrix(), {0.0, 0.0, 0.0}});
  const ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), {});
  EXPECT_TRUE(report.pass);
  for (const VariantComparison& c : report.variants) {
    SCOPED_TRACE(c.name);
    if (c.expectedEqual) {
      EXPECT_EQ(c.pixelsOverTolerance, 0u);
    }
  }
}

}  // namespace
}  // namespace covariant
