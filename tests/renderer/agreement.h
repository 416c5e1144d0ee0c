#pragma once

// The verdict most validate tests assert: the run passes, and every variant expected equal to
// the reference is within the tolerance on every pixel it compares.

#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/scene_loader.h>

#include <gtest/gtest.h>

#include <string>

namespace covariant::test {

// validate on scenes/examples/`example` with every built-in variant.
inline ValidationReport validateExample(const std::string& example,
                                        const ValidationSettings& settings) {
  const Scene scene = loadScene(std::string(COVARIANT_SOURCE_DIR) + "/scenes/examples/" + example);
  return validateShading(scene, ShadingRegistry::builtIn(), settings);
}

// validateExample path-traced with `bounces` bounces at width x height (0: the scene's size).
inline ValidationReport validatePathExample(const std::string& example, int width, int height,
                                            int spp, int bounces) {
  ValidationSettings settings;
  settings.render.width = width;
  settings.render.height = height;
  settings.render.spp = spp;
  settings.render.integrator = Integrator::kPath;
  settings.render.maxBounces = bounces;
  return validateExample(example, settings);
}

inline void expectAgreement(const ValidationReport& report) {
  EXPECT_TRUE(report.pass);
  for (const VariantComparison& c : report.variants) {
    if (!c.expectedEqual) continue;
    EXPECT_EQ(c.pixelsOverTolerance, 0u) << c.name;
    EXPECT_LT(c.maxAbsError, report.tolerance) << c.name;
  }
}

// What validate must say of an example scene with anisotropic and mirrored instances: it passes,
// every variant expected equal to the reference is within the tolerance everywhere, and every
// naive one really differs (`naive`: why it must, for the message).
inline void expectExampleVerdict(const ValidationReport& report, const char* naive) {
  EXPECT_TRUE(report.pass);
  EXPECT_GT(report.transforms.anisotropic, 0u);
  EXPECT_GT(report.transforms.mirror, 0u);
  for (const VariantComparison& c : report.variants) {
    SCOPED_TRACE(c.name);
    if (c.expectedEqual) {
      EXPECT_EQ(c.status, VariantStatus::kPass);
      EXPECT_EQ(c.pixelsOverTolerance, 0u);
    } else {
      EXPECT_EQ(c.status, VariantStatus::kMeasured);
      EXPECT_GT(c.pixelsOverTolerance, 0u) << naive;
    }
  }
}

}  // namespace covariant::test
