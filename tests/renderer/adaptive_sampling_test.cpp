// Adaptive sampling (--noise-threshold): flat pixels stop at the first test and edges take more;
// each pixel is exactly the fixed render at its own sample count; the image is the same for any
// thread count, tile size and tile schedule (a tile alone with its halo); the variance AOV
// matches the spread of independent renders; the albedo AOV is the material's times its texture.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "adaptive_sampling.h"
#include "every_tile.h"
#include "test_scenes.h"

namespace covariant {
namespace {

// A sphere on the black background: flat inside and outside, an edge in between.
Scene sphereScene() {
  Scene scene = test::emptyScene(40, 32);
  test::addInstance(scene, test::addPrototype(scene, "sphere", makeSphere(24, 12)),
                    scaling(glm::dvec3(1.6)));
  return scene;
}

Image renderSphere(RenderSettings settings) {
  const Scene scene = sphereScene();
  Renderer renderer(scene, settings);
  return renderer.render(*ShadingRegistry::builtIn().find("world"));
}

RenderSettings adaptive(int spp, double threshold) {
  RenderSettings settings;
  settings.spp = spp;
  settings.noiseThreshold = threshold;
  settings.aovs = kAovSamples;
  settings.seed = 7;
  return settings;
}

float samplesAt(const Image& image, int i, int j) {
  return image.at(i, j)[image.channelIndex("samples")];
}

TEST(AdaptiveSampling, FlatPixelsStopAtTheFirstTestEdgesTakeMore) {
  const Image image = renderSphere(adaptive(256, 0.01));
  const int first = adaptivePlan(adaptive(256, 0.01)).firstCheck;
  EXPECT_EQ(first, 80);  // Cycles: minimum 64 at T 0.01, the first test after sample 79
  EXPECT_EQ(samplesAt(image, 0, 0), float(first));                               // background
  EXPECT_EQ(samplesAt(image, image.width / 2, image.height / 2), float(first));  // inside
  int edges = 0, total = 0;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const float n = samplesAt(image, i, j);
      EXPECT_GE(n, float(first));
      EXPECT_LE(n, 256.f);
      edges += n > float(first) ? 1 : 0;
      total += static_cast<int>(n);
    }
  EXPECT_GT(edges, 20);  // the outline
  EXPECT_LT(total, 256 * image.width * image.height / 2);
}

TEST(AdaptiveSampling, EachPixelIsTheFixedRenderAtItsSampleCount) {
  const Image image = renderSphere(adaptive(128, 0.02));
  std::map<int, Image> fixed;
  for (int j = 0; j < image.height; ++j)
    for (int i = 0; i < image.width; ++i) {
      const int n = static_cast<int>(samplesAt(image, i, j));
      if (!fixed.count(n)) {
        RenderSettings settings = adaptive(n, 0.0);
        fixed.emplace(n, renderSphere(settings));
      }
      const float* a = image.at(i, j);
      const float* b = fixed.at(n).at(i, j);
      for (int c = 0; c < 4; ++c) ASSERT_EQ(a[c], b[c]) << i << "," << j << " at " << n;
    }
  EXPECT_GE(fixed.size(), 2u);
}

TEST(AdaptiveSampling, RoundsThatNeverStopAreTheFixedRender) {
  RenderSettings rounds = adaptive(40, 0.0);
  rounds.timeLimit = 1e9;  // rounds of 16, 16, 8, never out of time
  EXPECT_EQ(renderSphere(rounds).pixels, renderSphere(adaptive(40, 0.0)).pixels);
}

TEST(AdaptiveSampling, SameImageForAnyThreadsTilesAndSchedule) {
  RenderSettings settings = adaptive(128, 0.01);
  settings.aovs = kAovSamples | kAovVariance;
  settings.threads = 1;
  const Image reference = renderSphere(settings);
  for (int tile : {16, 7, 5}) {
    settings.threads = 2;
    settings.tileSize = tile;
    EXPECT_EQ(renderSphere(settings).pixels, reference.pixels) << "tile " << tile;
    test::EveryTile schedule;
    settings.tiles = &schedule;
    EXPECT_EQ(renderSphere(settings).pixels, reference.pixels) << "scheduled, tile " << tile;
    settings.tiles = nullptr;
  }
}

// A blended quad at alpha 0.5 before a white background: each sample sees the quad or the
// background by an independent coin, so the pixel's mean varies across seeds as s^2 / n says.
TEST(AdaptiveSampling, VarianceMatchesTheSpreadOfIndependentRenders) {
  Scene scene = test::emptyScene(24, 24);
  scene.camera.eye = {0.0, 0.0, -3.0};
  scene.background = glm::dvec3(1.0);
  scene.materials[0].alphaMode = AlphaMode::kBlend;
  scene.materials[0].alpha = 0.5;
  test::addInstance(scene, test::addPrototype(scene, "quad", test::texturedQuad()),
                    scaling(glm::dvec3(4.0)));
  constexpr int kSeeds = 24, kSpp = 16;
  const std::size_t pixels = 24 * 24;
  std::vector<double> sum(pixels), squares(pixels), predicted(pixels);
  for (int seed = 0; seed < kSeeds; ++seed) {
    RenderSettings settings;
    settings.spp = kSpp;
    settings.seed = std::uint64_t(seed);
    settings.aovs = kAovVariance;
    Renderer renderer(scene, settings);
    const Image image = renderer.render(*ShadingRegistry::builtIn().find("world"));
    const int variance = image.channelIndex("variance.R");
    for (std::size_t p = 0; p < pixels; ++p) {
      const float* px = &image.pixels[p * image.channelCount()];
      sum[p] += double(px[0]);
      squares[p] += double(px[0]) * double(px[0]);
      predicted[p] += double(px[variance]) / kSeeds;
    }
  }
  double empirical = 0.0, expected = 0.0;
  for (std::size_t p = 0; p < pixels; ++p) {
    const double mean = sum[p] / kSeeds;
    empirical += (squares[p] - kSeeds * mean * mean) / (kSeeds - 1) / double(pixels);
    expected += predicted[p] / double(pixels);
  }
  ASSERT_GT(expected, 1e-4);
  // The pooled sample variance of `pixels` independent pixels over kSeeds renders has a
  // relative standard error of sqrt(2 / (kSeeds - 1) / pixels) = 1.2%: 5 of them.
  const double bound = 5.0 * std::sqrt(2.0 / (kSeeds - 1) / double(pixels));
  EXPECT_NEAR(empirical / expected, 1.0, bound) << empirical << " vs " << expected;
}

TEST(AdaptiveSampling, AlbedoIsTheMaterialTimesItsTexture) {
  Scene scene = test::emptyScene(32, 32);
  scene.camera.eye = {0.0, 0.0, -3.0};
  Material& material = scene.materials[0];
  material.albedo = {0.5, 0.25, 1.0};
  material.albedoTexture.texture = std::make_shared<Texture>(
      2, 1, std::vector<glm::vec3>{glm::vec3(1.f, 0.5f, 0.f), glm::vec3(0.f, 0.5f, 1.f)});
  material.albedoTexture.nearest = true;
  test::addInstance(scene, test::addPrototype(scene, "quad", test::texturedQuad()),
                    Affine{glm::dmat3(1.0), glm::dvec3(0.0)});
  RenderSettings settings;
  settings.spp = 4;
  settings.aovs = kAovAlbedo;
  Renderer renderer(scene, settings);
  const Image image = renderer.render(*ShadingRegistry::builtIn().find("world"));
  const int albedo = image.channelIndex("albedo.R");
  ASSERT_GE(albedo, 0);
  auto at = [&](int i, int j) {
    const float* p = image.at(i, j) + albedo;
    return glm::vec3(p[0], p[1], p[2]);
  };
  // The quad spans the middle 80% of the image; u runs along +x, the image's left.
  EXPECT_EQ(at(0, 0), glm::vec3(0.f));  // nothing hit
  EXPECT_EQ(at(12, 16), glm::vec3(0.f, 0.125f, 1.f));
  EXPECT_EQ(at(20, 16), glm::vec3(0.5f, 0.125f, 0.f));
}

TEST(AdaptiveSampling, BadSettingsAreRefusedByName) {
  for (double threshold : {-0.01, std::nan(""), 2.0}) {
    RenderSettings settings;
    settings.noiseThreshold = threshold;
    try {
      checkRenderSettings(settings);
      ADD_FAILURE() << threshold;
    } catch (const SettingError& e) {
      EXPECT_EQ(e.setting(), "noiseThreshold");
    }
  }
  RenderSettings settings;
  settings.timeLimit = -1.0;
  EXPECT_THROW(checkRenderSettings(settings), SettingError);
  settings.timeLimit = std::nan("");
  EXPECT_THROW(checkRenderSettings(settings), SettingError);
}

TEST(AdaptiveSampling, CyclesMinimumAndHalfBuffer) {
  EXPECT_EQ(automaticMinSamples(0.1), 32);
  EXPECT_EQ(automaticMinSamples(0.01), 64);
  EXPECT_EQ(automaticMinSamples(0.001), 128);
  // The half buffer holds half of every 4 consecutive samples.
  for (int s = 0; s < 64; s += 4)
    EXPECT_EQ(inHalfBuffer(s) + inHalfBuffer(s + 1) + inHalfBuffer(s + 2) + inHalfBuffer(s + 3), 2);
}

}  // namespace
}  // namespace covariant
