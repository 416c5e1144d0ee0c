// The path integrator (docs/design.md, "Path tracing") against what it must converge to: a
// convex Lambertian body under a uniform environment shows albedo x radiance however many
// bounces; a closed furnace of albedo rho and emission Le shows the geometric sum
// Le (1 + rho + ... + rho^(k+1)) at k bounces and Le / (1 - rho) without limit; independent
// low-sample images average to a high-sample one; a bounce more never darkens a pixel; and the
// pixels do not depend on threads, tiles or adaptive rounds.
//
// The statistical checks are z-tests at |z| < 4 on means of many independent samples: a correct
// renderer fails one with probability 6e-5 (normal approximation), for each comparison.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/setting_error.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "covered_pixels.h"
#include "every_tile.h"
#include "test_scenes.h"

namespace covariant {
namespace {

constexpr double kZ = 4.0;

RenderSettings pathSettings(int spp, int maxBounces, std::uint64_t seed = 0) {
  RenderSettings settings;
  settings.spp = spp;
  settings.seed = seed;
  settings.integrator = Integrator::kPath;
  settings.maxBounces = maxBounces;
  return settings;
}

Image renderWorld(const Scene& scene, const RenderSettings& settings) {
  Renderer renderer(scene, settings);
  return renderer.render(*ShadingRegistry::builtIn().find("world"));
}

// A sheared analytic sphere (an ellipsoid: convex, so nothing it reflects comes back to it) of
// albedo `albedo` under a uniform environment of radiance `radiance`, and no other light.
Scene ellipsoidUnderSky(double albedo, double radiance) {
  Scene scene = test::emptyScene(24, 24);
  Light sky;
  sky.type = LightType::kEnvironment;
  sky.color = glm::dvec3(radiance);
  scene.lights = {sky};
  Material lambertian;
  lambertian.albedo = glm::dvec3(albedo);
  scene.materials = {lambertian};
  Prototype ball;
  ball.name = "ball";
  ball.kind = PrototypeKind::kAnalyticSphere;
  scene.prototypes.push_back(ball);
  test::addInstance(scene, 0, Affine{test::shearMatrix() * 1.8, {0.0, 0.0, 0.0}});
  return scene;
}

TEST(PathTracer, AConvexLambertianBodyUnderAUniformSkyShowsAlbedoTimesRadiance) {
  const double albedo = 0.6, radiance = 0.8;
  const Image image = renderWorld(ellipsoidUnderSky(albedo, radiance), pathSettings(16, 6));
  for (int c = 0; c < 3; ++c) {
    const test::CoveredPixels e = test::coveredPixels(image, c);
    EXPECT_NEAR(e.mean, albedo * radiance, kZ * e.error + 1e-6) << "channel " << c;
    EXPECT_LT(e.error, 0.01);  // the test has power: 1% of the value
  }
}

// A closed box (a sheared cube: flat faces, so shading and geometric normals agree) of albedo
// rho that emits Le everywhere, seen from inside.
Scene furnace(double albedo, double emission) {
  Scene scene = test::emptyScene(24, 24);
  scene.camera.eye = {0.05, 0.1, -0.1};
  scene.camera.lookAt = {0.4, 0.3, 1.0};
  scene.camera.fovYDeg = 70.0;
  scene.lights.clear();
  Material wall;
  wall.albedo = glm::dvec3(albedo);
  wall.emission = glm::dvec3(emission);
  scene.materials = {wall};
  test::addInstance(scene, test::addPrototype(scene, "box", makeCube()),
                    Affine{test::shearMatrix() * 2.0, {0.0, 0.0, 0.0}});
  return scene;
}

// Le sum_{i=0}^{k+1} rho^i: the camera sees Le, and next-event estimation at each of the k + 1
// vertices adds rho times the light of one more bounce.
double truncatedFurnace(double albedo, double emission, int bounces) {
  return emission * (1.0 - std::pow(albedo, bounces + 2)) / (1.0 - albedo);
}

TEST(PathTracer, AClosedFurnaceShowsTheGeometricSumOfItsBounces) {
  const double albedo = 0.5, emission = 0.5;
  const Scene scene = furnace(albedo, emission);
  for (int bounces : {0, 1, 3}) {
    const test::CoveredPixels e =
        test::coveredPixels(renderWorld(scene, pathSettings(8, bounces)), 1);
    EXPECT_NEAR(e.mean, truncatedFurnace(albedo, emission, bounces), kZ * e.error + 1e-6)
        << bounces << " bounces";
  }
  // Without a practical limit, Russian roulette ends the paths: Le / (1 - rho), unbiased.
  const test::CoveredPixels e =
      test::coveredPixels(renderWorld(scene, pathSettings(8, kMaxBounces)), 1);
  EXPECT_NEAR(e.mean, emission / (1.0 - albedo), kZ * e.error + 1e-6);
  EXPECT_LT(e.error, 0.01 * emission / (1.0 - albedo));
}

// A black cube cut out by its alpha (mask, alpha 0) inside the furnace is not there for any ray:
// camera, shadow, BRDF-technique and continuation rays all take the camera's alpha test.
TEST(PathTracer, ContinuationRaysPassThroughCutOuts) {
  const Scene open = furnace(0.5, 0.5);
  Scene holed = open;
  Material hole;
  hole.albedo = glm::dvec3(0.0);
  hole.alpha = 0.0;
  hole.alphaMode = AlphaMode::kMask;
  holed.materials.push_back(hole);
  test::addInstance(holed, 0, Affine{glm::dmat3(0.2), {0.2, 0.15, 0.5}}, 1);
  const Image expected = renderWorld(open, pathSettings(4, 3));
  const Image got = renderWorld(holed, pathSettings(4, 3));
  ASSERT_EQ(got.pixels.size(), expected.pixels.size());
  for (std::size_t p = 0; p < got.pixels.size(); ++p)
    ASSERT_NEAR(got.pixels[p], expected.pixels[p], 1e-5f) << "value " << p;
  // Opaque, the black cube absorbs what reaches it.
  holed.materials.back().alphaMode = AlphaMode::kOpaque;
  EXPECT_LT(test::coveredPixels(renderWorld(holed, pathSettings(4, 3)), 1).mean,
            test::coveredPixels(expected, 1).mean - 0.01);
}

// Every vertex adds light >= 0 and a bounce more changes nothing before it (each depth draws
// its own numbers), so the image at k + 1 bounces is >= the image at k in every pixel, exactly;
// and with albedo < 1 the increments shrink. From one bounce on: without bounces (the direct
// image) the camera's hit traces a BRDF-technique ray of its own, with one it takes its path's
// first continuation for it.
TEST(PathTracer, ABounceMoreNeverDarkensAPixelAndAddsLessThanTheOneBefore) {
  const Scene scene = furnace(0.6, 0.5);
  std::vector<Image> images;
  for (int bounces = 1; bounces <= 5; ++bounces)
    images.push_back(renderWorld(scene, pathSettings(4, bounces)));
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < images.size(); ++k) {
    double increment = 0.0;
    std::size_t darker = 0;
    for (std::size_t p = 0; p < images[k].pixels.size(); ++p) {
      const double d = double(images[k].pixels[p]) - double(images[k - 1].pixels[p]);
      if (d < 0.0) ++darker;
      increment += d;
    }
    EXPECT_EQ(darker, 0u) << k << " bounces";
    EXPECT_GT(increment, 0.0) << k << " bounces";
    EXPECT_LT(increment, previous) << k << " bounces";
    previous = increment;
  }
}

// A floor, a sphere and a phong cube lit by a key light, a point light and an emitting panel:
// indirect light everywhere, of every material.
Scene room(int width, int height) {
  Scene scene = test::emptyScene(width, height);
  scene.lights.pop_back();  // no ambient
  Material panel;
  panel.albedo = glm::dvec3(0.0);
  panel.emission = glm::dvec3(4.0, 3.0, 2.0);
  Material metal;
  metal.type = MaterialType::kPbr;
  metal.albedo = {0.9, 0.7, 0.4};
  metal.metallic = 1.0;
  metal.roughness = 0.6;
  scene.materials.push_back(panel);
  scene.materials.push_back(metal);
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  test::addInstance(
      scene, cube,
      Affine{glm::dmat3(4.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 4.0), {0.0, -1.1, 0.0}});
  test::addInstance(scene, cube, Affine{test::mirrorMatrix() * 0.6, {1.3, -0.4, 0.5}}, 1);
  test::addInstance(scene, test::addPrototype(scene, "sphere", makeSphere(16, 8)),
                    Affine{test::shearMatrix() * 0.8, {-1.0, -0.2, 0.3}}, 3);
  test::addInstance(scene, test::addPrototype(scene, "panel", makePlane()),
                    Affine{test::shearMatrix(), {0.5, 2.5, -1.0}}, 2);
  return scene;
}

// The mean of many independent low-sample images (other seeds) against one high-sample image,
// over the image's quarters: the difference over its standard error, from the variance of each
// pixel's samples that the high-sample image estimates (its variance AOV: the many samples see
// the rare bright paths that a few low-sample images would miss).
TEST(PathTracer, IndependentLowSampleImagesAverageToTheHighSampleImage) {
  const int width = 16, height = 12, images = 32, lowSpp = 4, highSpp = 512;
  const Scene scene = room(width, height);
  RenderSettings high = pathSettings(highSpp, 6, 1000);
  high.aovs = kAovVariance;
  const Image reference = renderWorld(scene, high);
  const int varianceChannel = reference.channelIndex("variance.R");
  ASSERT_GE(varianceChannel, 0);
  std::vector<Image> low;
  for (int seed = 1; seed <= images; ++seed)
    low.push_back(renderWorld(scene, pathSettings(lowSpp, 6, std::uint64_t(seed))));
  const double pixels = double(width / 2 * (height / 2));
  for (int quarter = 0; quarter < 4; ++quarter) {
    const int x0 = (quarter % 2) * width / 2, y0 = (quarter / 2) * height / 2;
    for (int c = 0; c < 3; ++c) {
      double mean = 0.0, highMean = 0.0, variance = 0.0;
      for (int y = y0; y < y0 + height / 2; ++y)
        for (int x = x0; x < x0 + width / 2; ++x) {
          highMean += double(reference.at(x, y)[c]);
          // The variance of one sample is highSpp times that of the high-sample mean.
          const double sample = double(reference.at(x, y)[varianceChannel + c]) * highSpp;
          variance += sample / highSpp + sample / (double(lowSpp) * images);
          for (const Image& image : low) mean += double(image.at(x, y)[c]) / images;
        }
      mean /= pixels;
      highMean /= pixels;
      const double error = std::sqrt(variance) / pixels;
      EXPECT_NEAR(mean, highMean, kZ * error) << "quarter " << quarter << " channel " << c;
      EXPECT_LT(error, 0.05 * highMean) << "the test has power";
    }
  }
}

// The room lit by an environment brighter towards one side and its emitting panel alone, so that
// both sampled lights reach every vertex of a path by both techniques.
Scene roomUnderSky(int width, int height) {
  Scene scene = room(width, height);
  scene.lights.clear();
  auto image = std::make_shared<EnvironmentImage>();
  image->width = 16;
  image->height = 8;
  for (int y = 0; y < image->height; ++y)
    for (int x = 0; x < image->width; ++x)
      image->texels.push_back(glm::vec3(0.5f + 0.2f * float(x), 1.f, 1.f - 0.1f * float(y)));
  Light sky;
  sky.type = LightType::kEnvironment;
  sky.image = image;
  scene.lights.push_back(sky);
  return scene;
}

// a - b in the colour channels, a's alpha kept.
Image difference(Image a, const Image& b) {
  for (std::size_t p = 0; p < a.pixels.size(); ++p)
    if (p % a.channelCount() != 3) a.pixels[p] -= b.pixels[p];
  return a;
}

// The light of the vertices past the first bounce: the path image less the one of a bounce, whose
// camera's hit and first vertex are shaded with the same numbers (the same bytes), so that
// their noise cancels.
Image lightPastTheFirstBounce(const Scene& scene, RenderSettings settings) {
  const Image path = renderWorld(scene, settings);
  settings.maxBounces = 1;
  return difference(path, renderWorld(scene, settings));
}

// `a` against `b` in each channel: the mean over the covered pixels of the difference within
// kZ standard errors (from the pixels' spread: pixels draw independent samples), which are
// below 1/`power` of a's mean, so that the test can fail.
void expectSameMean(const Image& a, const Image& b, double power, const std::string& what) {
  for (int c = 0; c < 3; ++c) {
    const test::CoveredPixels d = test::coveredPixels(difference(a, b), c);
    EXPECT_NEAR(d.mean, 0.0, kZ * d.error) << what << " channel " << c;
    EXPECT_LT(kZ * d.error, test::coveredPixels(a, c).mean / power) << what << " channel " << c;
  }
}

// A vertex's continuation is its BRDF technique's sample of the environment and the emitters
// (the camera's hit's too), weighted by MIS against their light samples: a wrong weight or
// density would bias the MIS image against that of either technique alone, at the camera's hit
// (a bias of 1/20 of the image would show) and at the vertices past the first bounce (1/5 of
// their light).
TEST(PathTracer, TheContinuationIsTheBrdfTechniqueOfEveryVertex) {
  const Scene scene = roomUnderSky(32, 24);
  RenderSettings settings = pathSettings(256, 4, 5);
  const Image mis = renderWorld(scene, settings);
  const Image misPast = lightPastTheFirstBounce(scene, settings);
  for (LightTechniques alone : {LightTechniques::kLightOnly, LightTechniques::kBrdfOnly}) {
    settings.lightTechniques = alone;
    settings.seed = 6;  // independent of the MIS image's samples
    const std::string what = alone == LightTechniques::kLightOnly ? "light" : "brdf";
    expectSameMean(mis, renderWorld(scene, settings), 20.0, what);
    expectSameMean(misPast, lightPastTheFirstBounce(scene, settings), 5.0, what + ", past");
  }
}

TEST(PathTracer, ZeroBouncesIsTheDirectIntegratorToTheBit) {
  const Scene scene = room(24, 16);
  RenderSettings direct = pathSettings(4, 0);
  direct.integrator = Integrator::kDirect;
  EXPECT_EQ(renderWorld(scene, pathSettings(4, 0)).pixels, renderWorld(scene, direct).pixels);
  EXPECT_NE(renderWorld(scene, pathSettings(4, 2)).pixels, renderWorld(scene, direct).pixels);
}

TEST(PathTracer, TheImageIsTheSameWhateverTheThreadsTilesOrAdaptiveRounds) {
  const Scene scene = room(24, 16);
  RenderSettings settings = pathSettings(8, 5, 7);
  settings.threads = 1;
  const Image one = renderWorld(scene, settings);
  settings.threads = 2;
  EXPECT_EQ(one.pixels, renderWorld(scene, settings).pixels);
  settings.tileSize = 5;
  EXPECT_EQ(one.pixels, renderWorld(scene, settings).pixels);
  // Adaptive rounds that stop some pixels (tested after 16 samples, the cap 64), also with each
  // tile rendered alone with its halo, as a rank of `mpirun` renders it (every_tile.h).
  settings = pathSettings(64, 5, 7);
  settings.noiseThreshold = 0.05;
  settings.minSamples = 4;
  settings.aovs = kAovSamples;
  settings.threads = 1;
  const Image adaptive = renderWorld(scene, settings);
  const std::size_t samples = adaptive.channelIndex("samples");
  int stopped = 0;
  for (int j = 0; j < adaptive.height; ++j)
    for (int i = 0; i < adaptive.width; ++i) stopped += adaptive.at(i, j)[samples] < 64.f ? 1 : 0;
  EXPECT_GT(stopped, 0);
  EXPECT_LT(stopped, adaptive.width * adaptive.height);
  settings.threads = 2;
  test::EveryTile schedule;
  for (int tile : {16, 5}) {
    settings.tileSize = tile;
    settings.tiles = nullptr;
    EXPECT_EQ(adaptive.pixels, renderWorld(scene, settings).pixels) << "tile " << tile;
    settings.tiles = &schedule;
    EXPECT_EQ(adaptive.pixels, renderWorld(scene, settings).pixels) << "scheduled, tile " << tile;
  }
}

TEST(PathTracer, BadBounceCountsAreRefusedByName) {
  for (int bounces : {-1, kMaxBounces + 1}) {
    try {
      checkRenderSettings(pathSettings(1, bounces));
      ADD_FAILURE() << bounces << " bounces were accepted";
    } catch (const SettingError& e) {
      EXPECT_EQ(e.setting(), "maxBounces");
    }
  }
  EXPECT_NO_THROW(checkRenderSettings(pathSettings(1, kMaxBounces)));
}

}  // namespace
}  // namespace covariant
