// An instanced render equals the same scene with the instances baked into world-space meshes.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace covariant {
namespace {

Scene everyTransformClass() {
  Scene scene = test::emptyScene(160, 120);
  scene.camera.eye = {0.0, 4.0, -10.0};
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(32, 16));
  const auto ground = test::addPrototype(scene, "ground", makePlane());
  test::addInstance(scene, ground, Affine{glm::dmat3(8.0), {0.0, -1.5, 0.0}});
  test::addInstance(scene, cube, rotation({0.0, 1.0, 0.0}, 25.0) * translation({-3.0, 0.0, 0.0}));
  test::addInstance(scene, sphere, translation({-1.0, 0.0, 1.0}) * scaling({1.5, 0.6, 1.0}), 1);
  test::addInstance(scene, cube, Affine{test::shearMatrix(), {1.5, 0.0, 0.0}});
  test::addInstance(scene, sphere, Affine{test::mirrorMatrix(), {3.5, 0.0, 1.0}}, 1);
  test::addInstance(scene, cube, Affine{test::mirrorMatrix(), {0.5, 0.0, 3.5}});
  return scene;
}

TEST(FlattenedEquivalence, InstancedRenderEqualsBakedRender) {
  const Scene scene = everyTransformClass();
  const Scene baked = flattenScene(scene);
  ASSERT_EQ(baked.instances.size(), scene.instances.size());
  RenderSettings settings;
  settings.spp = 1;
  settings.aovs = kAovInstance;
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  Renderer instanced(scene, settings);
  Renderer flat(baked, settings);
  const Image a = instanced.render(*registry.find("world"));
  const Image b = flat.render(*registry.find("world"));
  const int cI = a.channelIndex("instance");
  int covered = 0, compared = 0, over = 0;
  double worst = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const float* pa = a.at(x, y);
      const float* pb = b.at(x, y);
      if (pa[cI] >= 0) ++covered;
      // Silhouette pixels may see different surfaces when float rounding differs; they are
      // counted, and must be rare.
      if (pa[cI] != pb[cI]) continue;
      ++compared;
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(double(pa[c]) - double(pb[c]));
        worst = std::max(worst, d);
        if (d > 1e-3) {
          ++over;
          break;
        }
      }
    }
  const int total = a.width * a.height;
  EXPECT_GT(covered, total / 2);
  EXPECT_GE(compared, total - total / 200) << "too many pixels see different instances";
  // Shadow-boundary pixels can flip; anything else must agree to float precision.
  EXPECT_LE(over, total / 500) << "worst difference " << worst;
}

}  // namespace
}  // namespace covariant
