// validate --integrator path's sensitivity criterion (docs/design.md, "The sensitivity of a
// path"): a pixel over the tolerance is left out when the variant differs from `world` by no
// more than `world` differs from itself with every bounce direction turned by the tie margin.
// It must excuse the chaos of paths on a bump map, and not the naive variants.

#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>

#include "agreement.h"
#include "path_forks.h"
#include "perturbed_variant.h"

#include <cmath>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace covariant {
namespace {

ValidationReport validateAtItsSize(const std::string& example, int bounces, int width = 0,
                                   int height = 0) {
  return test::validatePathExample(example, width, height, 1, bounces);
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

// The same at 200 x 150: one path of model and clip forked at bounce 6 (its ray 4e-3 from
// world's after five bumpy bounces, 0.42 off), untied, where world's perturbed paths had left
// world's already with rays further off: a fork of path sensitivity.
TEST(PathSensitivity, AForkWhereTheReferencesOwnPathsHadLeftIsSensitive) {
  const ValidationReport report = validateAtItsSize("normal_alpha.json", 12, 200, 150);
  test::expectExampleVerdict(report, "the naive variants still differ with indirect light");
  for (const VariantComparison& c : report.variants) {
    if (c.name == "model") {
      EXPECT_EQ(c.sensitivityTies, 1u);
    }
  }
  expectNaiveNotExcused(report);
}

PathBounce at(std::uint32_t instance, glm::vec3 direction) {
  PathBounce b;
  b.instance = instance;
  b.direction = direction;
  return b;
}

// The tally's rule on hand-made paths: world, a perturbed world and two variants forking at
// bounce 2, one a little off world's ray and one far off.
TEST(PathSensitivity, AForkIsSensitiveOnlyWithARayNoFurtherOffThanAPerturbedOnes) {
  ShadingVariantInfo world, perturbed, close, far;
  PathForks forks;
  forks.reference = &world;
  forks.perturbed = {&perturbed};
  forks.tieMargin = 1e-4;
  PathForkTally tally(forks, {&world, &perturbed, &close, &far}, 2, 1, 1, 2);
  const glm::vec3 x(1.f, 0.f, 0.f), y(0.f, 1.f, 0.f);
  auto path = [](std::vector<PathBounce> bounces) { return PathRecord{std::move(bounces)}; };
  const PathBounce camera = at(0, x);
  for (int i = 0; i < 2; ++i) {
    tally.add(0, i, 0, 0, camera, path({at(1, x), at(2, y)}));
    // Pixel 0: the perturbed path left at bounce 2 with a ray 0.1 off; pixel 1: it stayed.
    tally.add(1, i, 0, 0, camera, path({at(1, x), at(i == 0 ? 5 : 2, y + glm::vec3(0.1f))}));
    tally.add(2, i, 0, 0, camera, path({at(1, x), at(3, y + glm::vec3(0.01f))}));
    tally.add(3, i, 0, 0, camera, path({at(1, x), at(4, y + glm::vec3(0.5f))}));
  }
  tally.finish();
  EXPECT_EQ(forks.tiedPixels[2],
            (std::vector<std::uint8_t>{PathForks::kSensitivePaths, PathForks::kComparedPixel}))
      << "sensitive where it left";
  EXPECT_EQ(forks.tiedPixels[3],
            (std::vector<std::uint8_t>{PathForks::kComparedPixel, PathForks::kComparedPixel}))
      << "a ray further off";
  EXPECT_EQ(forks.bounces[2][2].forks, 2u);
  EXPECT_EQ(forks.bounces[2][2].ties, 0u) << "counted as forks, not as ties of the tie rule";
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
