// Built against a registry whose list has one more line (see tests/renderer/CMakeLists.txt): the
// new variant is in the built-in registry, after the documented variants, and validate compares it.

#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace covariant {
namespace {

TEST(ExtraVariant, OneFileAndOneLineRegisterIt) {
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  EXPECT_EQ(registry.names(),
            "world|adjoint|model|model-euclidean|tangent|clip|flattened|world-halved");
  const ShadingVariantInfo& added = registry.get("world-halved");
  EXPECT_EQ(added.description, "world at half the light");
  EXPECT_EQ(equationList(added), "eq. 9, 14");
}

TEST(ExtraVariant, ValidateComparesIt) {
  Scene scene = test::emptyScene(24, 24);
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  test::addInstance(scene, cube, test::affineFrom(test::shearMatrix(), {0, 0, 0}));
  ValidationSettings settings;
  const ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), settings);
  ASSERT_EQ(report.variants.size(), 7u);
  const VariantComparison& halved = report.variants.back();
  EXPECT_EQ(halved.name, "world-halved");
  EXPECT_GT(halved.maxAbsError, 0.0);  // measured, not expected equal under a shear
  EXPECT_TRUE(report.pass);
}

}  // namespace
}  // namespace covariant
