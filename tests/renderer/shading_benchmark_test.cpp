// The shading timing harness returns what it promises; it never asserts on a time.

#include <covariant/renderer/shading_benchmark.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>
#include <cmath>

#include "test_scenes.h"

namespace covariant {
namespace {

Scene twoInstances() {
  Scene scene = test::emptyScene();
  const auto sphere = test::addPrototype(scene, "sphere", makeSphere(32, 16));
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  test::addInstance(scene, sphere, Affine{test::shearMatrix(), {1.0, 0.0, 0.0}}, 1);
  test::addInstance(scene, cube, Affine{test::mirrorMatrix(), {-1.0, 0.5, 0.0}});
  return scene;
}

TEST(ShadingBenchmark, SurfacePointsLieOnTheInstances) {
  const Scene scene = twoInstances();
  const auto transforms = makeInstanceTransforms(scene);
  const std::vector<SurfacePoint> points = sampleSurfacePoints(scene, transforms, 500, 7);
  ASSERT_EQ(points.size(), 500u);
  int seen[2] = {0, 0};
  for (const SurfacePoint& p : points) {
    ASSERT_LT(p.instance, 2u);
    ++seen[p.instance];
    const Affine& m = scene.instances[p.instance].worldFromObject;
    const glm::dvec3 world = m.applyPoint(glm::dvec3(p.pObject));
    EXPECT_LT(glm::length(world - glm::dvec3(p.pWorld)), 1e-5);
    EXPECT_GT(glm::length(p.ngObject), 0.f);
    if (p.instance == 0) {
      EXPECT_NEAR(glm::length(p.pObject), 1.f, 0.03f);  // on the tessellated unit sphere
    } else {
      const glm::vec3 a = glm::abs(p.pObject);  // on the cube's surface
      EXPECT_NEAR(std::max({a.x, a.y, a.z}), 1.f, 1e-5f);
    }
  }
  EXPECT_GT(seen[0], 150);
  EXPECT_GT(seen[1], 150);
  // Seeded: the same seed gives the same points.
  EXPECT_EQ(sampleSurfacePoints(scene, transforms, 500, 7)[123].pWorld, points[123].pWorld);
}

TEST(ShadingBenchmark, TimesEveryVariantInOrder) {
  const Scene scene = twoInstances();
  const auto transforms = makeInstanceTransforms(scene);
  const ShadingContext context =
      makeShadingContext(scene, transforms, glm::vec3(0.f, 1.f, -6.f), glm::mat4(1.f));
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  std::vector<const ShadingVariantInfo*> variants;
  for (const char* name : {"world", "model", "model-euclidean", "clip"})
    variants.push_back(registry.find(name));
  const auto points = sampleSurfacePoints(scene, transforms, 200, 1);
  const std::vector<ShadingTiming> rows = timeShading(context, points, variants, 3);
  ASSERT_EQ(rows.size(), 4u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].name, variants[i]->name);
    EXPECT_EQ(rows[i].repetitions, 3);
    EXPECT_EQ(rows[i].samples, 200u);
    EXPECT_TRUE(std::isfinite(rows[i].medianNsPerSample));
    EXPECT_LE(rows[i].minNsPerSample, rows[i].medianNsPerSample);
    EXPECT_LE(rows[i].medianNsPerSample, rows[i].maxNsPerSample);
  }
  EXPECT_THROW(timeShading(context, {}, variants, 3), std::invalid_argument);
}

}  // namespace
}  // namespace covariant
