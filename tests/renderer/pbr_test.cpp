// Physical lights and the metallic-roughness material in the renderer: a glTF point light of 1 cd
// at 1 m on a white Lambertian plate gives the radiance glTF's convention says, a spot light's
// cone falls off as KHR_lights_punctual writes it in every variant that must agree, and validate
// passes on the pbr example scene (anisotropic and mirrored instances, spot light, textures).

#include <covariant/renderer/validation.h>
#include <covariant/scenes/gltf_loader.h>
#include <covariant/scenes/scene_loader.h>

#include <gtest/gtest.h>

#include "agreement.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

#include "../scenes/gltf_writer.h"
#include "../scratch_folder.h"
#include "colour_at_hit.h"
#include "test_scenes.h"

namespace covariant {
namespace {

// The variants that must equal `world` whatever the transform (the others are measured only).
bool alwaysAgrees(const std::string& name) {
  static const ShadingRegistry registry = ShadingRegistry::builtIn();
  return registry.get(name).agreement == Agreement::kAlways;
}

// A 4 x 4 m square at y = 0 facing +y, and a KHR_lights_punctual point light of 1 cd 1 m above
// its centre.
std::string plateUnderOneCandela() {
  test::GltfWriter w;
  const std::vector<glm::vec3> corners = {{-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2}};
  const std::vector<glm::vec3> up(4, glm::vec3(0, 1, 0));
  const int white = w.addMaterial({1.f, 1.f, 1.f, 1.f}, "white");
  w.addMesh({w.primitive(corners, {0, 3, 2, 0, 2, 1}, up, white)}, "plate");
  w.doc["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 1.0}}};
  w.doc["extensionsUsed"] = {"KHR_lights_punctual"};
  w.addNode({{"mesh", 0}});
  w.addNode(
      {{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}, {"translation", {0, 1, 0}}});
  w.setScene({0, 1});
  return w.gltf();
}

TEST(PhysicalLights, AGltfPointLightOfOneCandelaAtOneMetreLightsALambertianPlateByOneOverPi) {
  test::ScratchFolder scratch("pbr_plate");
  Scene scene = loadGltfScene(scratch.write("plate.gltf", plateUnderOneCandela()).string());
  ASSERT_EQ(scene.lights.size(), 1u);
  // A white Lambertian plate (the glTF material has a specular lobe too): irradiance E = I cos /
  // d^2 = 1 / d^3 lux at distance d from the light, radiance albedo E / pi.
  Material lambertian;
  lambertian.albedo = glm::dvec3(1.0);
  scene.materials = {lambertian};
  for (Instance& instance : scene.instances) instance.material = 0;
  scene.camera.width = scene.camera.height = 48;
  int compared = 0;
  for (const test::HitComparison& c :
       test::compareAtHits(scene, Affine{}, [](const glm::dvec3& p) -> std::optional<glm::dvec3> {
         const double d = std::sqrt(1.0 + p.x * p.x + p.z * p.z);
         return glm::dvec3(1.0 / (glm::pi<double>() * d * d * d));
       })) {
    SCOPED_TRACE(c.variant);
    EXPECT_GT(c.compared, 300);
    EXPECT_LT(c.worst, 1e-5);
    compared += c.compared;
  }
  EXPECT_GT(compared, 0);
}

// A diffuse white plate under a spot light straight down, 2 units up, cone 20 to 40 degrees.
Scene plateUnderSpot(const Affine& plate) {
  Scene scene = test::emptyScene(64, 64);
  scene.camera.eye = {0.5, 6.0, -3.0};
  Light spot;
  spot.type = LightType::kSpot;
  spot.position = {0.0, 2.0, 0.0};
  spot.direction = {0.0, -1.0, 0.0};
  spot.innerCone = glm::radians(20.0);
  spot.outerCone = glm::radians(40.0);
  spot.intensity = 3.0;
  scene.lights = {spot};
  scene.materials[0].albedo = glm::dvec3(1.0);
  test::addInstance(scene, test::addPrototype(scene, "plate", makePlane()), plate);
  return scene;
}

// KHR_lights_punctual's smooth falloff, written here from the extension's text.
double expectedSpot(const glm::dvec3& pWorld) {
  const glm::dvec3 toLight = glm::dvec3(0.0, 2.0, 0.0) - pWorld;
  const double d2 = glm::dot(toLight, toLight);
  const double cosAxis = 2.0 / std::sqrt(d2);  // the angle to straight down = the incidence
  const double cosInner = std::cos(glm::radians(20.0)), cosOuter = std::cos(glm::radians(40.0));
  const double t = std::clamp((cosAxis - cosOuter) / (cosInner - cosOuter), 0.0, 1.0);
  return 3.0 * cosAxis / d2 * t * t;
}

TEST(PhysicalLights, ASpotLightFallsOffBetweenItsConesInEveryVariant) {
  // The plate's matrices keep it in the plane y = 0: sheared and scaled within the plane, and
  // mirrored; `model` computes the cone through the metric there.
  glm::dmat3 shear(1.0);
  shear[0] = {2.0, 0.0, 0.2};
  shear[2] = {0.5, 0.0, 0.7};
  shear[1] = {0.3, 1.0, 0.4};
  glm::dmat3 mirror(1.0);
  mirror[0][0] = -3.0;
  mirror[2][2] = 2.5;
  for (const Affine& plate : {Affine{shear * 2.0, glm::dvec3(0.0)}, Affine{mirror, {}}}) {
    const Scene scene = plateUnderSpot(plate);
    int inside = 0, between = 0, outside = 0;
    for (const test::HitComparison& c :
         test::compareAtHits(scene, plate, [&](const glm::dvec3& p) -> std::optional<glm::dvec3> {
           const glm::dvec3 w = plate.applyPoint(p);
           const double expected = expectedSpot(w);
           inside += expected > 0.0 && std::sqrt(w.x * w.x + w.z * w.z) < 0.7;
           between += expected > 0.0;
           outside += expected == 0.0;
           return glm::dvec3(expected);
         })) {
      SCOPED_TRACE(c.variant);
      EXPECT_GT(c.compared, 500);
      if (alwaysAgrees(c.variant)) {
        EXPECT_LT(c.worst, 2e-4);
      }
    }
    EXPECT_GT(inside, 0);
    EXPECT_GT(between, inside) << "pixels in the falloff band";
    EXPECT_GT(outside, 0) << "pixels outside the outer cone";
  }
}

TEST(Validation, PassesOnThePbrExampleScene) {
  ValidationSettings settings;
  settings.render.width = 120;
  settings.render.height = 75;
  const ValidationReport report = test::validateExample("pbr.json", settings);
  test::expectExampleVerdict(report, "the naive variants still differ under the GGX lobe");
}

}  // namespace
}  // namespace covariant
