// The environment light: its distribution (the pdf integrates to 1 and is the one sample()
// draws with, importance sampling beats uniform sampling at equal sample counts), rotation and
// orientation, and in renders: a Lambertian plane under a uniform environment of radiance L shows
// albedo x L in every variant, an environment of one bright texel converges to its analytic
// directional-light equivalent, camera rays that miss see it, the image does not depend on the
// thread count, and validate passes under it with anisotropic and mirrored instances.

#include <covariant/geometry/equirectangular.h>
#include <covariant/geometry/shapes.h>
#include <covariant/renderer/environment_light.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/sobol_sampler.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/scene_loader.h>

#include <gtest/gtest.h>

#include "agreement.h"
#include "covered_pixels.h"

#include <cmath>
#include <cstring>
#include <glm/gtc/constants.hpp>
#include <limits>
#include <memory>

#include "test_scenes.h"

namespace covariant {
namespace {

constexpr double kPi = glm::pi<double>();
const glm::dvec3 kUp(0.0, 1.0, 0.0);  // the normal of the lit side, for uniform environments

const ShadingRegistry& registry() {
  static const ShadingRegistry builtIn = ShadingRegistry::builtIn();
  return builtIn;
}

std::shared_ptr<EnvironmentImage> blackImage(int width, int height) {
  auto image = std::make_shared<EnvironmentImage>();
  image->width = width;
  image->height = height;
  image->texels.assign(std::size_t(width) * std::size_t(height), glm::vec3(0.f));
  return image;
}

// A sky: a gradient, darker below the horizon, and a bright "sun" texel.
std::shared_ptr<EnvironmentImage> skyImage() {
  auto image = blackImage(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      image->texels[std::size_t(y) * 64 + std::size_t(x)] =
          y < 16 ? glm::vec3(0.3f, 0.5f, 1.f) * (1.f - float(y) / 20.f) : glm::vec3(0.05f);
  image->texels[std::size_t(9) * 64 + 40] = glm::vec3(400.f, 380.f, 300.f);
  return image;
}

Light environment(std::shared_ptr<const EnvironmentImage> image, double rotationDeg = 0.0,
                  glm::dvec3 color = glm::dvec3(1.0)) {
  Light light;
  light.type = LightType::kEnvironment;
  light.image = std::move(image);
  light.rotation = glm::radians(rotationDeg);
  light.color = color;
  return light;
}

// The centre of texel (x, y) as a direction of the unrotated image.
glm::dvec3 texelDirection(const EnvironmentImage& image, int x, int y) {
  return equirectangularDirection({(x + 0.5) / image.width, (y + 0.5) / image.height});
}

// The sky without its sun: smooth enough for a quadrature over the sphere.
std::shared_ptr<EnvironmentImage> gradientImage() {
  auto image = skyImage();
  image->texels[std::size_t(9) * 64 + 40] = image->texels[std::size_t(9) * 64 + 41];
  return image;
}

TEST(EnvironmentLight, ThePdfIntegratesToOneOverTheSphere) {
  for (const Light& light : {environment(gradientImage()), environment(gradientImage(), 73.0),
                             environment(nullptr, 0.0, glm::dvec3(0.4))}) {
    const EnvironmentLight env(light);
    // Stratified directions uniform over the sphere: the mean of pdf / (1 / 4 pi) is 1.
    const int n = 800;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double y = 1.0 - 2.0 * (i + 0.5) / n, phi = 2.0 * kPi * (j + 0.5) / n;
        const double r = std::sqrt(1.0 - y * y);
        sum += env.pdf({r * std::cos(phi), y, r * std::sin(phi)}, kUp) * 4.0 * kPi;
      }
    EXPECT_NEAR(sum / (double(n) * n), 1.0, 2e-3);
  }
  // With the sun, over the image instead: dw = 2 pi^2 sin(theta) du dv, 4 x 4 points a texel.
  for (double rotation : {0.0, 73.0}) {
    const EnvironmentLight env(environment(skyImage(), rotation));
    const double a = glm::radians(rotation);
    const int nu = 64 * 4, nv = 32 * 4;
    double sum = 0.0;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const glm::dvec2 uv((i + 0.5) / nu, (j + 0.5) / nv);
        const glm::dvec3 d = equirectangularDirection(uv);
        const glm::dvec3 world(std::cos(a) * d.x + std::sin(a) * d.z, d.y,
                               -std::sin(a) * d.x + std::cos(a) * d.z);
        sum += env.pdf(world, kUp) * equirectangularSolidAnglePerArea(std::sin(kPi * uv.y));
      }
    EXPECT_NEAR(sum / (double(nu) * nv), 1.0, 1e-6);
  }
}

TEST(EnvironmentLight, SamplesCarryThePdfAndRadianceOfTheirDirection) {
  const EnvironmentLight env(environment(skyImage(), 41.0, {1.0, 0.5, 2.0}));
  int bright = 0;
  for (std::uint32_t i = 0; i < 4096; ++i) {
    const EnvironmentLight::Sample s = env.sample(sobolSample2D(7, kEnvironmentDimension, i), kUp);
    ASSERT_GT(s.pdf, 0.0);
    EXPECT_NEAR(glm::length(s.direction), 1.0, 1e-12);
    EXPECT_NEAR(env.pdf(s.direction, kUp) / s.pdf, 1.0, 1e-6);
    EXPECT_EQ(env.radiance(s.direction), s.radiance);
    bright += s.radiance.r > 0.31;  // the sky's red is at most 0.3: the sun is interpolated in
  }
  // The sun texel holds about half the luminance: well over a third of the samples see it (its
  // neighbours' cells are drawn too, and their halves away from it see the sky alone).
  EXPECT_GT(bright, 4096 * 3 / 8);
}

TEST(EnvironmentLight, RotationTurnsTheImageAboutUpCounterClockwiseSeenFromAbove) {
  auto image = blackImage(16, 8);
  image->texels[std::size_t(3) * 16 + 2] = glm::vec3(100.f);
  const glm::dvec3 local = texelDirection(*image, 2, 3);
  // +90 degrees about +y: (x, y, z) -> (z, y, -x).
  const glm::dvec3 turned(local.z, local.y, -local.x);
  const EnvironmentLight unrotated(environment(image)), rotated(environment(image, 90.0));
  // At the texel's centre the interpolation is the texel (up to the rounding of the direction).
  EXPECT_NEAR(unrotated.radiance(local).g, 100.0, 1e-9);
  EXPECT_NEAR(rotated.radiance(turned).g, 100.0, 1e-9);
  EXPECT_EQ(rotated.radiance(local), glm::dvec3(0.0));
  // Every sample of the rotated light comes from around the turned texel: from its cell or a
  // neighbour's, into which the interpolation spreads its light (in the half nearest to it).
  const double texelAngle = 2.0 * kPi / 16.0;
  for (std::uint32_t i = 0; i < 256; ++i) {
    const EnvironmentLight::Sample s =
        rotated.sample(sobolSample2D(3, kEnvironmentDimension, i), kUp);
    EXPECT_LT(std::acos(std::min(1.0, glm::dot(s.direction, turned))), 2.0 * texelAngle);
    EXPECT_EQ(s.radiance, rotated.radiance(s.direction));
  }
}

// The lookup interpolates bilinearly between texel centres: an image linear in x and y (and
// across the seam where u wraps) comes back linear, without the steps of a nearest-texel lookup.
TEST(EnvironmentLight, ASmoothGradientIsReproducedWithoutSteps) {
  auto image = blackImage(16, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      image->texels[std::size_t(y) * 16 + std::size_t(x)] = glm::vec3(float(x), float(y), 1.f);
  const EnvironmentLight env(environment(image));
  // Between the centres of columns 2 and 13 and of rows 0 and 7, 20 steps a texel.
  for (int i = 0; i <= 220; ++i)
    for (int j = 0; j <= 140; j += 7) {
      const double x = 2.0 + i / 20.0, y = j / 20.0;
      const glm::dvec3 l = env.radiance(equirectangularDirection({(x + 0.5) / 16, (y + 0.5) / 8}));
      ASSERT_NEAR(l.r, x, 1e-6) << x << " " << y;
      ASSERT_NEAR(l.g, y, 1e-6) << x << " " << y;
    }
  // Across the seam, halfway between the last column's centre and the first's: their mean.
  EXPECT_NEAR(env.radiance(equirectangularDirection({0.0, 0.5})).r, 7.5, 1e-6);
  EXPECT_NEAR(env.radiance(equirectangularDirection({1.0 - 1e-9, 0.5})).r, 7.5, 1e-6);
  // Above the first row's centres it clamps: the pole is the first row's value.
  EXPECT_NEAR(env.radiance(equirectangularDirection({(4 + 0.5) / 16, 0.01})).g, 0.0, 1e-6);
}

// E = the integral of L(w) max(0, w.y) over the sphere for an unrotated environment, by the
// midpoint rule over the image, `perTexel` x `perTexel` points a texel.
double irradianceFacingUp(const EnvironmentLight& env, const EnvironmentImage& image,
                          int perTexel = 16) {
  const int nu = image.width * perTexel, nv = image.height * perTexel;
  double sum = 0.0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv / 2; ++j) {  // the upper half: w.y > 0
      const glm::dvec2 uv((i + 0.5) / nu, (j + 0.5) / nv);
      const glm::dvec3 d = equirectangularDirection(uv);
      sum += env.radiance(d).g * d.y * equirectangularSolidAnglePerArea(std::sin(kPi * uv.y));
    }
  return sum / (double(nu) * nv);
}

// Light sampling is unbiased for what the lookup returns: where the interpolation spreads a
// bright texel into its neighbours the density is positive too, and the estimate of E converges
// to the quadrature of the interpolated radiance.
TEST(EnvironmentLight, SamplingIsUnbiasedForTheInterpolatedRadiance) {
  auto image = blackImage(32, 16);
  image->texels[std::size_t(4) * 32 + 5] = glm::vec3(50.f);
  const EnvironmentLight env(environment(image));
  for (int i = 0; i < 32 * 8; ++i)
    for (int j = 0; j < 16 * 8; ++j) {
      const glm::dvec3 d = equirectangularDirection({(i + 0.5) / 256, (j + 0.5) / 128});
      if (env.radiance(d).g > 0.0) {
        ASSERT_GT(env.pdf(d, kUp), 0.0) << i << " " << j;
      }
    }
  const double reference = irradianceFacingUp(env, *image);
  double sum = 0.0;
  const int n = 1 << 16;
  for (int i = 0; i < n; ++i) {
    const EnvironmentLight::Sample s = env.sample(sobolSample2D(5, kEnvironmentDimension, i), kUp);
    if (s.pdf > 0.0) sum += s.radiance.g * std::max(0.0, s.direction.y) / s.pdf;
  }
  EXPECT_NEAR(sum / n, reference, 2e-3 * reference);
}

TEST(EnvironmentLight, ABlackImageHasNothingToSample) {
  const EnvironmentLight env(environment(blackImage(8, 4)));
  EXPECT_EQ(env.sample({0.3, 0.6}, kUp).pdf, 0.0);
  EXPECT_EQ(env.pdf({0, 1, 0}, kUp), 0.0);
  EXPECT_EQ(env.radiance({1, 0, 0}), glm::dvec3(0.0));
}

// Float texels up to FLT_MAX times the largest intensity: the weights stay finite.
TEST(EnvironmentLight, TheLargestTexelsUnderTheLargestIntensityStillSample) {
  auto image = blackImage(8, 4);
  image->texels[5] = glm::vec3(std::numeric_limits<float>::max());
  Light light = environment(image);
  light.intensity = 1e12;
  const EnvironmentLight env(light);
  const EnvironmentLight::Sample s = env.sample({0.5, 0.5}, kUp);
  EXPECT_GT(s.pdf, 0.0);
  EXPECT_EQ(env.radiance(s.direction), s.radiance);
}

// The irradiance on a surface facing +y, E = integral of L cos+: importance sampling by
// luminance against uniform sampling of the sphere, the same number of samples, over many
// independent sequences.
TEST(EnvironmentLight, ImportanceSamplingHasLowerErrorThanUniformAtEqualSampleCounts) {
  const EnvironmentLight env(environment(skyImage()));
  const glm::dvec3 n(0, 1, 0);
  auto estimate = [&](std::uint64_t sequence, int count, bool importance) {
    double sum = 0.0;
    for (int i = 0; i < count; ++i) {
      const glm::dvec2 u = sobolSample2D(sequence, kEnvironmentDimension, std::uint32_t(i));
      glm::dvec3 d;
      double pdf;
      if (importance) {
        const EnvironmentLight::Sample s = env.sample(u, n);
        d = s.direction, pdf = s.pdf;
      } else {
        const double y = 1.0 - 2.0 * u.x, r = std::sqrt(std::max(0.0, 1.0 - y * y));
        d = {r * std::cos(2.0 * kPi * u.y), y, r * std::sin(2.0 * kPi * u.y)};
        pdf = 1.0 / (4.0 * kPi);
      }
      sum += env.radiance(d).g * std::max(0.0, glm::dot(n, d)) / pdf;
    }
    return sum / count;
  };
  const double reference = estimate(1, 1 << 18, true);
  double errorImportance = 0.0, errorUniform = 0.0;
  const int trials = 64, count = 16;
  for (int t = 0; t < trials; ++t) {
    const std::uint64_t sequence = pixelSequence(11, std::uint64_t(t));
    errorImportance += std::pow(estimate(sequence, count, true) - reference, 2.0);
    errorUniform += std::pow(estimate(sequence, count, false) - reference, 2.0);
  }
  const double rmseImportance = std::sqrt(errorImportance / trials);
  const double rmseUniform = std::sqrt(errorUniform / trials);
  EXPECT_LT(rmseImportance * 4.0, rmseUniform)
      << "importance " << rmseImportance << ", uniform " << rmseUniform << ", E " << reference;
}

// --- in renders --------------------------------------------------------------------------

// A plane seen from above, under a sheared anisotropic instance and a mirrored one (or, not
// `anisotropic`, a turned and a mirrored similarity), lit by `light` alone.
Scene planeUnder(const Light& light, double albedo, int size = 48, bool anisotropic = true) {
  Scene scene = test::emptyScene(size, size);
  scene.camera.eye = {0.3, 6.0, -1.0};
  scene.camera.lookAt = {0.0, 0.0, 0.0};
  scene.camera.fovYDeg = 30.0;
  scene.lights = {light};
  Material lambertian;
  lambertian.albedo = glm::dvec3(albedo);
  scene.materials = {lambertian};
  test::addPrototype(scene, "plane", makePlane());
  Instance first, mirrored;
  if (anisotropic) {
    first.worldFromObject.A = glm::dmat3(3.0, 0.0, 0.0, 0.8, 1.0, 0.0, 0.0, 0.0, 1.5);
    mirrored.worldFromObject.A = glm::dmat3(-2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.6);
  } else {  // 1.5 times a quarter turn about y; 1.2 times a mirror in x
    first.worldFromObject.A = glm::dmat3(0.0, 0.0, -1.5, 0.0, 1.5, 0.0, 1.5, 0.0, 0.0);
    mirrored.worldFromObject.A = glm::dmat3(-1.2, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.0, 1.2);
  }
  first.worldFromObject.t = {0.0, 0.0, 1.0};
  mirrored.worldFromObject.t = {0.0, 0.0, -0.8};
  scene.instances = {first, mirrored};
  return scene;
}

// Nothing hides the plane's lit side, whose cosine-weighted hemisphere integrates to pi in any
// right metric: every variant reflects albedo L under similarities, and those that must agree
// with `world` do under anisotropic transforms too (there `tangent`'s normals and
// `model-euclidean`'s modeling-space norm are wrong, and they differ).
TEST(EnvironmentRender, ALambertianPlaneUnderAUniformEnvironmentReflectsAlbedoTimesRadiance) {
  const double albedo = 0.6, radiance = 0.8, expected = albedo * radiance;
  RenderSettings settings;
  settings.spp = 64;
  for (bool anisotropic : {false, true}) {
    const Scene scene =
        planeUnder(environment(nullptr, 0.0, glm::dvec3(radiance)), albedo, 48, anisotropic);
    Renderer renderer(scene, settings);
    for (const ShadingVariantInfo& variant : registry().all()) {
      SCOPED_TRACE(variant.name + (anisotropic ? ", anisotropic" : ", similarities"));
      const Image image = renderer.render(variant);
      const test::CoveredPixels surface = test::coveredPixels(image, 0);
      const double mean = surface.mean;
      EXPECT_GT(surface.count, 300);
      if (!anisotropic || variant.agreement == Agreement::kAlways) {
        EXPECT_NEAR(mean, expected, 0.01 * expected);
      }
      // Sampled cosine-weighted about the normal, an open Lambertian surface has no noise.
      if (variant.agreement == Agreement::kAlways) {
        for (int y = 0; y < image.height; ++y)
          for (int x = 0; x < image.width; ++x)
            if (image.at(x, y)[3] == 1.f) {
              ASSERT_NEAR(image.at(x, y)[0], expected, 1e-3 * expected) << x << " " << y;
            }
      }
    }
  }
}

// A single texel of radiance Lt, interpolated into its neighbours: a surface facing +y receives
// E, the integral of the interpolated radiance times cos theta, and reflects albedo / pi of it,
// what a directional light from the texel's centre of intensity E / (pi cos) gives.
TEST(EnvironmentRender, ASingleBrightTexelConvergesToItsDirectionalLightEquivalent) {
  const int width = 32, height = 16, tx = 5, ty = 4;
  const double texel = 50.0;
  auto image = blackImage(width, height);
  image->texels[std::size_t(ty) * width + tx] = glm::vec3(float(texel));
  // The irradiance of the interpolated texel (turning about +y does not change it).
  const double irradiance = irradianceFacingUp(EnvironmentLight(environment(image)), *image);
  const double albedo = 0.7, expected = albedo / kPi * irradiance;
  const double rotation = 35.0;

  RenderSettings settings;
  settings.spp = 64;
  const ShadingVariantInfo& world = registry().get("world");
  const Scene lit = planeUnder(environment(image, rotation), albedo);
  const Image fromTexel = Renderer(lit, settings).render(world);
  EXPECT_NEAR(test::coveredPixels(fromTexel, 1).mean, expected, 0.005 * expected);

  // The directional light from the turned texel's centre, of the same irradiance.
  const glm::dvec3 c = texelDirection(*image, tx, ty);
  const double a = glm::radians(rotation);
  const glm::dvec3 toTexel(std::cos(a) * c.x + std::sin(a) * c.z, c.y,
                           -std::sin(a) * c.x + std::cos(a) * c.z);
  Light sun;
  sun.direction = -toTexel;
  sun.intensity = irradiance / (kPi * toTexel.y);
  // Per pixel, within the noise of 64 samples: the light is drawn over the texel's cell and its
  // neighbours' (in proportion to the interpolated luminance's mean there), not in proportion to
  // the interpolated radiance itself, so radiance / pdf is heavy-tailed: the worst pixel is held
  // to 0.4 (measured 0.30 of the expected value at 64 spp), the RMS over the surface to 0.1.
  const Image fromSun = Renderer(planeUnder(sun, albedo), settings).render(world);
  double squares = 0.0;
  int pixels = 0;
  for (int y = 0; y < fromSun.height; ++y)
    for (int x = 0; x < fromSun.width; ++x)
      if (fromSun.at(x, y)[3] == 1.f && fromTexel.at(x, y)[3] == 1.f) {
        const double d = double(fromTexel.at(x, y)[0]) - double(fromSun.at(x, y)[0]);
        ASSERT_LT(std::abs(d), 0.4 * expected) << x << " " << y;
        squares += d * d;
        ++pixels;
      }
  EXPECT_LT(std::sqrt(squares / pixels), 0.1 * expected);
}

TEST(EnvironmentRender, CameraRaysThatMissSeeTheEnvironmentUnlessABackgroundIsSet) {
  Scene scene = planeUnder(environment(nullptr, 0.0, {0.2, 0.4, 0.6}), 0.5, 24);
  scene.camera.lookAt = {0.0, 6.0, 10.0};  // at the sky
  RenderSettings settings;
  settings.spp = 1;
  const ShadingVariantInfo& world = registry().get("world");
  Image sky = Renderer(scene, settings).render(world);
  EXPECT_TRUE(sky.opaqueBackground);
  EXPECT_FLOAT_EQ(sky.at(12, 12)[2], 0.6f);
  EXPECT_EQ(sky.at(12, 12)[3], 0.f) << "alpha still says the ray missed";
  scene.background = glm::dvec3(1.0, 0.0, 0.0);
  sky = Renderer(scene, settings).render(world);
  EXPECT_FLOAT_EQ(sky.at(12, 12)[0], 1.f);
  EXPECT_FLOAT_EQ(sky.at(12, 12)[2], 0.f);
}

TEST(EnvironmentRender, TheImageIsTheSameForEveryThreadCount) {
  Scene scene = planeUnder(environment(skyImage(), 10.0), 0.5, 40);
  scene.prototypes.push_back(Prototype{"ball", PrototypeKind::kTriangles, makeSphere(24, 12), 0});
  Instance ball;
  ball.prototype = 1;
  ball.worldFromObject.t = {0.0, 0.6, 0.0};
  ball.worldFromObject.A = glm::dmat3(0.6);
  scene.instances.push_back(ball);
  const ShadingVariantInfo& world = registry().get("world");
  std::vector<Image> images;
  for (int threads : {3, 1}) {
    RenderSettings settings;
    settings.spp = 8;
    settings.threads = threads;
    settings.tileSize = 8;
    images.push_back(Renderer(scene, settings).render(world));
  }
  ASSERT_EQ(images[0].pixels.size(), images[1].pixels.size());
  EXPECT_EQ(std::memcmp(images[0].pixels.data(), images[1].pixels.data(),
                        images[0].pixels.size() * sizeof(float)),
            0);
}

TEST(EnvironmentRender, ValidatePassesOnTheEnvironmentExampleScene) {
  ValidationSettings settings;
  settings.render.width = 96;
  settings.render.height = 60;
  settings.render.spp = 8;
  const ValidationReport report = test::validateExample("environment.json", settings);
  test::expectExampleVerdict(report, "the naive variants still differ");
}

}  // namespace
}  // namespace covariant
