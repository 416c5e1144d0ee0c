// `validate --integrator path` (docs/design.md, "Every bounce in every space"): every variant
// traces its own paths, drawing each bounce in its own space from the same random numbers. The
// variants the registry says agree with `world` give its images and its paths (every fork a tie),
// on scenes with anisotropic, mirrored, normal-mapped and textured instances; the naive ones fork
// from the first bounce. And the fork rule itself, on hand-made records.

#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/scene_loader.h>

#include <gtest/gtest.h>

#include "agreement.h"
#include "path_forks.h"

#include <string>
#include <vector>

namespace covariant {
namespace {

constexpr int kBounces = 2;

ValidationReport validatePaths(const std::string& example, int width = 64, int height = 48,
                               int bounces = kBounces) {
  return test::validatePathExample(example, width, height, 2, bounces);
}

// The forks of a variant that are not ties, bounce by bounce.
std::vector<std::uint64_t> untiedForks(const VariantComparison& c) {
  std::vector<std::uint64_t> untied;
  for (const BounceForks& f : c.forks) untied.push_back(f.forks - f.ties);
  return untied;
}

// The example's verdict (agreement.h), and per variant its paths: the ones expected equal never
// leave world's path but at a tie; the naive ones do at the first bounce already.
void expectPathVerdict(const ValidationReport& report) {
  test::expectExampleVerdict(report, "the naive variants still differ with indirect light");
  EXPECT_EQ(report.integrator, Integrator::kPath);
  EXPECT_GT(report.tieMargin, 0.0);
  for (const VariantComparison& c : report.variants) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(c.forks.size(), std::size_t(report.maxBounces + 1));
    const std::vector<std::uint64_t> untied = untiedForks(c);
    if (c.expectedEqual) {
      for (int k = 0; k <= report.maxBounces; ++k) EXPECT_EQ(untied[k], 0u) << "bounce " << k;
    } else {
      EXPECT_EQ(c.forks[0].forks, 0u);  // the camera's hit is shared
      EXPECT_GT(untied[1], 0u) << "a naive variant's first bounce goes elsewhere";
    }
  }
}

TEST(PathValidation, AgreeingVariantsTraceWorldsPathsOnANormalMappedTexturedShearedMirroredScene) {
  const ValidationReport report = validatePaths("normal_alpha.json");
  expectPathVerdict(report);
}

TEST(PathValidation, AgreeingVariantsTraceWorldsPathsOnTheShowcase) {
  expectPathVerdict(validatePaths("showcase.json"));
}

TEST(PathValidation, AgreeingVariantsTraceWorldsPathsUnderGgxAndAreaLights) {
  expectPathVerdict(validatePaths("pbr.json"));
  expectPathVerdict(validatePaths("area_light.json"));
}

// pbr.json at the size where one pixel of the near-mirror ceramic sphere (GGX alpha 0.0025) failed
// for every agreeing variant (2.2 off, tolerance 0.014): world's float D, from 1 - cos^2 of a
// float cosine, now from sin^2(n, h) without cancellation (brdf.h, ggxDistribution).
TEST(PathValidation, TheFloatReferenceResolvesTheGgxPeakOfANearMirror) {
  const ValidationReport report = validatePaths("pbr.json", 96, 72, 3);
  EXPECT_EQ(report.maxBounces, 3);
  expectPathVerdict(report);
}

// normal_alpha.json at the size where flattened failed on one pixel with no fork (4.4e-4 against
// the one-shade tolerance 3.3e-4): a path's pixel carries the rounding of every vertex, and the
// default tolerance under path tracing is the one-shade bound times the vertices a path may have.
TEST(PathValidation, TheToleranceOfPathsBoundsTheRoundingOfEveryVertex) {
  const ValidationReport report = validatePaths("normal_alpha.json", 160, 120, 3);
  EXPECT_EQ(report.toleranceBasis.rfind("4 vertices x max(1, B ", 0), 0u) << report.toleranceBasis;
  expectPathVerdict(report);
  std::string basis;
  EXPECT_DOUBLE_EQ(defaultTolerance(2.0, 60.0, 6.0, 4, basis),
                   4.0 * defaultTolerance(2.0, 60.0, 6.0, 1, basis));
}

// The direct integrator compares no paths: the report has none.
TEST(PathValidation, TheDirectIntegratorHasNoForks) {
  ValidationSettings settings;
  settings.render.width = 32;
  settings.render.height = 24;
  const ValidationReport report = test::validateExample("shear.json", settings);
  EXPECT_EQ(report.integrator, Integrator::kDirect);
  for (const VariantComparison& c : report.variants) EXPECT_TRUE(c.forks.empty()) << c.name;
}

PathBounce vertex(std::uint32_t instance, std::uint32_t primitive, double margin = 1.0) {
  PathBounce b;
  b.instance = instance;
  b.primitive = primitive;
  b.margin = margin;
  return b;
}

PathBounce ended() {
  PathBounce b;
  b.ended = true;
  return b;
}

TEST(PathValidation, AForkIsTheFirstBounceWhereThePathsPart) {
  bool tie = true;
  const PathBounce same[] = {vertex(0, 1), vertex(2, 3), ended()};
  EXPECT_EQ(firstFork(same, same, 3, 1e-4, tie), -1);
  EXPECT_FALSE(tie);
  const PathBounce otherTriangle[] = {vertex(0, 1), vertex(2, 4), ended()};
  EXPECT_EQ(firstFork(same, otherTriangle, 3, 1e-4, tie), 1);
  EXPECT_FALSE(tie);
  const PathBounce endsEarly[] = {vertex(0, 1), ended(), ended()};
  EXPECT_EQ(firstFork(same, endsEarly, 3, 1e-4, tie), 1);
  const PathBounce otherCamera[] = {vertex(5, 1), vertex(2, 3), ended()};
  EXPECT_EQ(firstFork(same, otherCamera, 3, 1e-4, tie), 0);
  EXPECT_TRUE(tie) << "another camera hit is a geometric tie of two traces";
}

TEST(PathValidation, ATieIsADecisionOfTheReferenceNearItsBoundary) {
  bool tie = false;
  const PathBounce close[] = {vertex(0, 1), vertex(2, 3, 1e-6), vertex(4, 5)};
  const PathBounce fork[] = {vertex(0, 1), vertex(2, 3), vertex(4, 6, 1e-6)};
  EXPECT_EQ(firstFork(close, fork, 3, 1e-4, tie), 2);
  EXPECT_TRUE(tie) << "the reference's bounce 1 came within the margin";
  // The variant's own margin does not make a tie: a naive variant is near boundaries it drew
  // wrongly.
  const PathBounce far[] = {vertex(0, 1), vertex(2, 3), vertex(4, 5)};
  EXPECT_EQ(firstFork(far, fork, 3, 1e-4, tie), 2);
  EXPECT_FALSE(tie);
  PathBounce grazed[] = {vertex(0, 1), vertex(2, 3), vertex(4, 5)};
  grazed[1].grazing = true;
  EXPECT_EQ(firstFork(grazed, fork, 3, 1e-4, tie), 2);
  EXPECT_TRUE(tie) << "a grazing vertex on the way";
}

// The variant's ray found its vertex at a grazing angle (or a triangle's edge) where the
// reference's found another: a tie when the two rays are one up to rounding, not when the
// variant's went elsewhere.
TEST(PathValidation, TwoRaysARoundingApartThatPartAtABoundaryAreATie) {
  bool tie = true;
  PathBounce reference[] = {vertex(0, 1), vertex(2, 337)};
  PathBounce variant[] = {vertex(0, 1), vertex(2, 541)};
  reference[1].direction = glm::vec3(0.6f, 0.8f, 0.f);
  variant[1].direction = reference[1].direction + glm::vec3(3e-7f, -2e-7f, 0.f);
  EXPECT_EQ(firstFork(reference, variant, 2, 1e-4, tie), 1);
  EXPECT_FALSE(tie) << "neither vertex at a boundary";
  variant[1].grazing = true;
  EXPECT_EQ(firstFork(reference, variant, 2, 1e-4, tie), 1);
  EXPECT_TRUE(tie) << "the same ray up to rounding, grazing in the variant";
  variant[1].direction = glm::vec3(0.8f, 0.6f, 0.f);
  EXPECT_EQ(firstFork(reference, variant, 2, 1e-4, tie), 1);
  EXPECT_FALSE(tie) << "a ray that went elsewhere is no tie, grazing or not";
}

}  // namespace
}  // namespace covariant
