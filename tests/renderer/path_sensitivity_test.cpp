// validate --integrator path's sensitivity criterion (docs/design.md, "The sensitivity of a
// path"): a pixel over the tolerance is left out when the variant differs from `world` by no
// more than `world` differs from itself with every bounce direction turned by the tie margin.
// It must excuse the chaos of paths on a bump map, and not the naive variants.

#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>

#include "agreement.h"
#include "perturbed_variant.h"

#include <cmath>
#include <glm/glm.hpp>
#include <string>

namespace covariant {
namespace {

ValidationReport validateAtItsSize(const std::string& example, int bounces, int width = 0,
                                   int height = 0) {
  ValidationSettings settings;
  settings.render.width = width;
  settings.render.height = height;
  settings.render.spp = 1;
  settings.render.integrator = Integrator::kPath;
  settings.render.maxBounces = bounces;
  return test::validateExample(example, settings);
}

// A naive variant's failing pixels stay failing: the perturbed references excuse a few of its
// pixels (a bump map's chaotic ones) and no more.
void expectNaiveNotExcused(const ValidationReport& report) {
  for (const VariantComparison& c : report.variants) {
    if (c.expectedEqual) continue;
    SCOPED_TRACE(c.name);
    EXPECT_EQ(c.status, VariantStatus::kMeasured);
    EXPECT_GT(c.pixelsOverTolerance, 1000u);
    EXPECT_LT(c.sensitivityTies * 100, c.pixelsOverTolerance) << "under 1 % of its failures";
  }
}

// normal_alpha.json at its 320 x 240, 1 spp, 12 bounces: model and clip were 2.1e-2 off on 2
// pixels (tolerance 1.25e-2), flattened 3.5e-2 on one, with no fork: nearby paths drifting apart
// on the normal map, which world's own perturbed renders show as well.
TEST(PathSensitivity, PathsDivergingOnABumpMapAreTiesOfTheReferencesOwnSensitivity) {
  const ValidationReport report = validateAtItsSize("normal_alpha.json", 12);
  ASSERT_EQ(report.width, 320);
  EXPECT_DOUBLE_EQ(report.sensitivityAngle, report.tieMargin);
  test::expectExampleVerdict(report, "the naive variants still differ with indirect light");
  std::uint64_t excused = 0;
  for (const VariantComparison& c : report.variants)
    if (c.expectedEqual) excused += c.sensitivityTies;
  EXPECT_GT(excused, 0u) << "without the criterion this run fails";
  expectNaiveNotExcused(report);
}

TEST(PathSensitivity, TheNaiveVariantsAreNotExcusedOnTheShowcase) {
  const ValidationReport report = validateAtItsSize("showcase.json", 12, 160, 120);
  test::expectExampleVerdict(report, "the naive variants still differ with indirect light");
  expectNaiveNotExcused(report);
}

TEST(PathSensitivity, TheDirectIntegratorRendersNoPerturbedReference) {
  ValidationSettings settings;
  settings.render.width = 32;
  settings.render.height = 24;
  const Scene scene = loadScene(std::string(COVARIANT_SOURCE_DIR) + "/scenes/examples/shear.json");
  const VariantRenders renders = renderVariants(scene, ShadingRegistry::builtIn(), settings);
  EXPECT_TRUE(renders.perturbed.empty());
  EXPECT_EQ(renders.images.size(), renders.variants.size());
}

TEST(PathSensitivity, APerturbationTurnsTheDirectionByItsAngle) {
  const double angle = 1e-4;
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, -0.8, 0.52));
  const glm::dvec3 a = rotatedDirection(d, angle, 0.1), b = rotatedDirection(d, angle, 0.6);
  EXPECT_NEAR(glm::length(a), 1.0, 1e-15);
  EXPECT_NEAR(std::acos(glm::dot(a, d)), angle, 1e-9);
  EXPECT_NEAR(std::acos(glm::dot(b, d)), angle, 1e-9);
  // Half a turn apart: opposite sides of the direction.
  EXPECT_NEAR(glm::length(a - b), 2.0 * std::sin(angle), 1e-12);
  // Along an axis too (the perpendicular's construction has no degenerate case).
  EXPECT_NEAR(glm::dot(rotatedDirection(glm::dvec3(0, 0, 1), angle, 0.3), glm::dvec3(0, 0, 1)),
              std::cos(angle), 1e-15);
}

}  // namespace
}  // namespace covariant
