// Vertex colours multiply the material's albedo at the hit, and emission adds to what is
// reflected, the same in every shading variant: a sheared cube whose vertex colour is (p + 1) / 2
// of its object-space corner p, under an ambient light of 1 with a white albedo, shows on every
// pixel exactly (p + 1) / 2 + emission at the object-space point p it hit (barycentric
// interpolation of a colour linear in p is that colour).

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace covariant {
namespace {

TEST(VertexColors, EveryVariantShadesTheInterpolatedColourTimesAlbedoPlusEmission) {
  Scene scene = test::emptyScene(64, 64);
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 1.0;
  scene.lights = {ambient};
  scene.materials[0].albedo = glm::dvec3(1.0);
  scene.materials[0].emission = {0.125, 0.25, 0.0};
  TriangleMesh cube = makeCube();
  for (const glm::vec3& p : cube.positions) cube.colors.push_back(0.5f * (p + 1.f));
  const auto prototype = test::addPrototype(scene, "cube", cube);
  const Affine m{test::shearMatrix(), {0.0, 0.0, 0.0}};
  test::addInstance(scene, prototype, m);
  const Affine objectFromWorld = inverse(m);
  RenderSettings settings;
  settings.aovs = kAovPosition | kAovInstance;
  Renderer renderer(scene, settings);
  const ShadingRegistry registry = ShadingRegistry::builtIn();  // .all() of a temporary dangles
  for (const ShadingVariantInfo& variant : registry.all()) {
    SCOPED_TRACE(variant.name);
    const Image image = renderer.render(variant);
    const int cP = image.channelIndex("P.X"), cI = image.channelIndex("instance");
    int covered = 0;
    double worst = 0.0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const float* px = image.at(x, y);
        if (px[cI] != 0.f) continue;
        ++covered;
        const glm::dvec3 p = objectFromWorld.applyPoint(glm::dvec3(px[cP], px[cP + 1], px[cP + 2]));
        const glm::dvec3 expected =
            0.5 * (glm::clamp(p, -1.0, 1.0) + 1.0) + scene.materials[0].emission;
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(px[c]) - expected[c]));
      }
    EXPECT_GT(covered, 500);
    EXPECT_LT(worst, 1e-3);
  }
}

}  // namespace
}  // namespace covariant
