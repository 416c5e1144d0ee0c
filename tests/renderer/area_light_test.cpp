// Emitting meshes as area lights (docs/design.md, "Area lights"): a small spherical emitter gives
// the light of its point-light limit, large dim and small bright emitters converge with spp, MIS
// equals each technique alone in expectation, textured emission lights as its texture says, and
// validate passes on the area-lit example scene (anisotropic and mirrored emitters and receivers,
// diffuse, phong and pbr) with the naive variants still differing.

#include <covariant/geometry/shapes.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/scene_loader.h>

#include <gtest/gtest.h>

#include "agreement.h"

#include <cmath>
#include <memory>
#include <vector>

#include "test_scenes.h"

namespace covariant {
namespace {

// A 6 x 6 plate at y = 0 (instance 0) of `material` 0, seen from above at an angle; no lights.
Scene plateScene(const Material& plate) {
  Scene scene;
  scene.camera.eye = {0.0, 3.0, -3.0};
  scene.camera.lookAt = {0.0, 0.0, 0.0};
  scene.camera.fovYDeg = 40.0;
  scene.camera.width = scene.camera.height = 40;
  scene.materials = {plate};
  test::addInstance(scene, test::addPrototype(scene, "plate", makePlane()),
                    Affine{glm::dmat3(3.0), glm::dvec3(0.0)}, 0);
  return scene;
}

Material whiteLambertian() {
  Material m;
  m.albedo = glm::dvec3(1.0);
  return m;
}

// An emitter of radiance `emission` (black otherwise) with `mesh` under `m`.
void addEmitter(Scene& scene, TriangleMesh mesh, const Affine& m, const glm::dvec3& emission) {
  Material light;
  light.albedo = glm::dvec3(0.0);
  light.emission = emission;
  scene.materials.push_back(light);
  test::addInstance(scene, test::addPrototype(scene, "emitter", std::move(mesh)), m,
                    static_cast<std::uint32_t>(scene.materials.size() - 1));
}

Image renderWorld(const Scene& scene, int spp, LightTechniques techniques = LightTechniques::kMis) {
  RenderSettings settings;
  settings.spp = spp;
  settings.aovs = kAovInstance;
  settings.lightTechniques = techniques;
  Renderer renderer(scene, settings);
  return renderer.render(*ShadingRegistry::builtIn().find("world"));
}

// The red channel of every pixel, NaN unless the centres of the pixel and of its eight neighbours
// all see the plate (instance 0): the samples of a pixel at an emitter's edge see the emitter.
std::vector<double> platePixels(const Image& image) {
  const int cI = image.channelIndex("instance");
  const auto plate = [&](int x, int y) {
    return x < 0 || y < 0 || x >= image.width || y >= image.height || image.at(x, y)[cI] == 0.f;
  };
  std::vector<double> out;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      bool inside = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) inside = inside && plate(x + dx, y + dy);
      out.push_back(inside ? double(image.at(x, y)[0]) : std::nan(""));
    }
  return out;
}

// The pixels that see the plate in both images (an emitter hides some of it).
std::vector<std::size_t> common(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k)
    if (!std::isnan(a[k]) && !std::isnan(b[k])) out.push_back(k);
  return out;
}

double meanOver(const std::vector<double>& v, const std::vector<std::size_t>& pixels) {
  double sum = 0.0;
  for (std::size_t k : pixels) sum += v[k];
  return sum / static_cast<double>(pixels.size());
}

// The ratio of the two images' means over their common plate pixels.
double meanRatio(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<std::size_t> pixels = common(a, b);
  EXPECT_GT(pixels.size(), 500u);
  return meanOver(a, pixels) / meanOver(b, pixels);
}

// The root-mean-square difference over the common plate pixels, relative to b's mean there.
double relativeRms(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<std::size_t> pixels = common(a, b);
  double sum = 0.0;
  for (std::size_t k : pixels) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(sum / static_cast<double>(pixels.size())) / meanOver(b, pixels);
}

// A sphere of radius r and radiance L is a point source of intensity pi r^2 L (candela), exactly
// while it is above the horizon; in the renderer's unit of pi cd (scene.h) that is r^2 L. The
// mesh sphere's projected area is 0.3% short of pi r^2.
TEST(AreaLights, ASmallSphericalEmitterLightsAPlateAsItsPointLightLimit) {
  const double r = 0.05, radiance = 100.0, height = 0.8;
  Scene area = plateScene(whiteLambertian());
  addEmitter(area, makeSphere(64, 32), Affine{glm::dmat3(r), {0.0, height, 0.0}},
             glm::dvec3(radiance));
  Scene point = plateScene(whiteLambertian());
  Light bulb;
  bulb.type = LightType::kPoint;
  bulb.position = {0.0, height, 0.0};
  bulb.intensity = r * r * radiance;
  point.lights = {bulb};
  const std::vector<double> a = platePixels(renderWorld(area, 64));
  const std::vector<double> b = platePixels(renderWorld(point, 1));
  EXPECT_NEAR(meanRatio(a, b), 1.0, 0.01);
  EXPECT_LT(relativeRms(a, b), 0.2) << "per pixel, within the noise of 64 samples (0.11)";
}

// Error against a 1024-sample reference at 4 and 64 samples: 1/sqrt(spp) predicts a factor 4.
double errorRatio(const Scene& scene) {
  const std::vector<double> reference = platePixels(renderWorld(scene, 1024));
  const double coarse = relativeRms(platePixels(renderWorld(scene, 4)), reference);
  const double fine = relativeRms(platePixels(renderWorld(scene, 64)), reference);
  EXPECT_LT(fine, 0.1);
  return coarse / fine;
}

TEST(AreaLights, LargeDimAndSmallBrightEmittersConvergeWithSpp) {
  Material glossy;
  glossy.type = MaterialType::kPhong;
  glossy.albedo = glm::dvec3(0.5);
  glossy.specular = glm::dvec3(0.5);
  glossy.shininess = 30.0;
  Scene large = plateScene(glossy);
  addEmitter(large, makePlane(), Affine{glm::dmat3(2.0), {0.0, 1.0, 1.0}}, glm::dvec3(0.5));
  EXPECT_GT(errorRatio(large), 2.5);
  Scene small = plateScene(glossy);
  // Wide enough for a pixel centre to see it (platePixels leaves its pixels out).
  addEmitter(small, makeSphere(24, 12), Affine{glm::dmat3(0.06), {0.5, 0.6, 0.0}},
             glm::dvec3(100.0));
  EXPECT_GT(errorRatio(small), 2.5);
}

// Light sampling alone, BRDF sampling alone and their MIS combination estimate the same image:
// A glossy plate of `type` (pbr or phong), half diffuse.
Material glossyPlate(MaterialType type) {
  Material plate;
  plate.type = type;
  plate.albedo = glm::dvec3(0.6);
  plate.metallic = 0.0;
  plate.roughness = 0.4;
  plate.specular = glm::dvec3(0.4);
  plate.shininess = 20.0;
  return plate;
}

// MIS, the light technique alone and the BRDF technique alone estimate the same plate.
void expectTechniquesAgree(const Scene& scene) {
  const std::vector<double> mis = platePixels(renderWorld(scene, 64));
  EXPECT_NEAR(meanRatio(platePixels(renderWorld(scene, 64, LightTechniques::kLightOnly)), mis), 1.0,
              0.01);
  EXPECT_NEAR(meanRatio(platePixels(renderWorld(scene, 256, LightTechniques::kBrdfOnly)), mis), 1.0,
              0.02);
}

// a glossy pbr plate under a quad emitter, compared by the mean over the plate.
TEST(AreaLights, MisEqualsEachTechniqueAloneInExpectation) {
  for (MaterialType type : {MaterialType::kPbr, MaterialType::kPhong}) {
    Scene scene = plateScene(glossyPlate(type));
    addEmitter(scene, makePlane(), Affine{glm::dmat3(0.7), {0.3, 1.2, 0.8}}, glm::dvec3(2.0));
    expectTechniquesAgree(scene);
  }
}

// The environment light is one more sampled light: its own light sample and the BRDF rays that
// miss, weighted by MIS against each other, estimate what either technique alone does. An
// environment image brighter towards one side, with an area light too, over glossy plates.
TEST(AreaLights, TheEnvironmentIsOneMoreSampledLightInTheMis) {
  auto image = std::make_shared<EnvironmentImage>();
  image->width = 16;
  image->height = 8;
  for (int y = 0; y < image->height; ++y)
    for (int x = 0; x < image->width; ++x)
      image->texels.push_back(glm::vec3(0.2f + 2.f * float(x == 3 && y < 3), 0.4f, 0.6f));
  Light sky;
  sky.type = LightType::kEnvironment;
  sky.image = image;
  for (MaterialType type : {MaterialType::kPbr, MaterialType::kPhong}) {
    Scene scene = plateScene(glossyPlate(type));
    scene.lights = {sky};
    addEmitter(scene, makePlane(), Affine{glm::dmat3(0.5), {0.3, 1.2, 0.8}}, glm::dvec3(2.0));
    expectTechniquesAgree(scene);
  }
}

// A single-sided occluder between the plate and the emitter, facing the plate with the eye
// behind it: camera rays see through it (glTF's back-face culling), but it occludes the light
// from both sides, for the light technique's shadow rays and the BRDF technique's rays alike, so
// that both techniques see the same shadow.
TEST(AreaLights, ASingleSidedOccluderShadowsBothTechniquesAlike) {
  Scene scene = plateScene(glossyPlate(MaterialType::kPbr));
  addEmitter(scene, makePlane(), Affine{glm::dmat3(0.7), {0.3, 1.2, 0.8}}, glm::dvec3(2.0));
  Material cutOut;
  cutOut.albedo = glm::dvec3(0.0);
  cutOut.doubleSided = false;
  scene.materials.push_back(cutOut);
  glm::dmat3 facingDown(0.8);
  facingDown[1][1] = -0.8;  // its front (+y of makePlane) faces the plate, its back the eye
  test::addInstance(scene, test::addPrototype(scene, "occluder", makePlane()),
                    Affine{facingDown, {0.3, 0.6, 0.8}},
                    static_cast<std::uint32_t>(scene.materials.size() - 1));
  expectTechniquesAgree(scene);
}

// An emitter whose emission texture is white on its left half and black on its right lights as
// an untextured emitter of the left half alone.
TEST(AreaLights, TexturedEmissionLightsAsItsTexture) {
  Scene textured = plateScene(whiteLambertian());
  addEmitter(textured, makePlane(), Affine{glm::dmat3(0.8), {0.0, 1.0, 0.0}}, glm::dvec3(3.0));
  TextureSlot& slot = textured.materials.back().emissionTexture;
  slot.texture =
      std::make_shared<Texture>(2, 1, std::vector<glm::vec3>{glm::vec3(1.f), glm::vec3(0.f)});
  slot.nearest = true;
  slot.wrapS = slot.wrapT = TextureWrap::kClampToEdge;
  Scene half = plateScene(whiteLambertian());
  // makePlane's u = (x + 1) / 2: the white texel covers x in [-1, 0] of the plane.
  glm::dmat3 A(0.8);
  A[0][0] = 0.4;
  addEmitter(half, makePlane(), Affine{A, {-0.4, 1.0, 0.0}}, glm::dvec3(3.0));
  const std::vector<double> a = platePixels(renderWorld(textured, 64));
  EXPECT_NEAR(meanRatio(a, platePixels(renderWorld(half, 64))), 1.0, 0.02);
  // And not as the whole quad would.
  Scene whole = plateScene(whiteLambertian());
  addEmitter(whole, makePlane(), Affine{glm::dmat3(0.8), {0.0, 1.0, 0.0}}, glm::dvec3(3.0));
  EXPECT_LT(meanRatio(a, platePixels(renderWorld(whole, 16))), 0.7);
}

// A sheared and a mirrored emitter light the plate as their copies baked into world space do:
// the same world area, normal and power, and the same world points for the same samples.
TEST(AreaLights, ShearedAndMirroredEmittersLightAsTheirBakedCopies) {
  Scene scene = plateScene(whiteLambertian());
  addEmitter(scene, makePlane(), Affine{test::shearMatrix() * 0.6, {-0.8, 1.2, 0.3}},
             glm::dvec3(2.0, 1.0, 0.5));
  addEmitter(scene, makeSphere(16, 8), Affine{test::mirrorMatrix() * 0.2, {0.9, 0.7, -0.2}},
             glm::dvec3(0.5, 1.0, 3.0));
  const Image instanced = renderWorld(scene, 4);
  const Image baked = renderWorld(flattenScene(scene), 4);
  ASSERT_EQ(instanced.pixels.size(), baked.pixels.size());
  double worst = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < instanced.pixels.size(); ++k) {
    worst = std::max(worst, double(std::abs(instanced.pixels[k] - baked.pixels[k])));
    sum += double(instanced.pixels[k]);
  }
  EXPECT_GT(sum, 0.0);
  EXPECT_LT(worst, 1e-3) << "the same samples land on the same world points";
}

// The example's emitters are a sheared, mirrored quad and a small sphere; its receivers are
// diffuse, phong and pbr under anisotropic and mirrored matrices.
TEST(AreaLights, ValidatePassesOnTheAreaLitExampleScene) {
  ValidationSettings settings;
  settings.render.width = 96;
  settings.render.height = 60;
  settings.render.spp = 4;
  const ValidationReport report = test::validateExample("area_light.json", settings);
  test::expectExampleVerdict(report, "the naive variants still differ under area lights");
}

}  // namespace
}  // namespace covariant
