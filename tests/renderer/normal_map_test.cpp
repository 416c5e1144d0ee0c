// Normal maps where other renderers break them: a normal-mapped quad under shear, under the
// mirror scale [-1, 1, 1] and under [3, 0.5, 1]. Every variant that must agree with `world`
// does; the instanced render equals the baked mesh with tangents generated in world space; a
// mirror keeps the bumps the way the texture says (the handedness flips with det A); and a flat
// normal map, (0, 0, 1) everywhere, is no normal map at all.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>
#include <covariant/scenes/gltf_loader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "agreement.h"
#include "scenes/gltf_writer.h"
#include "scratch_folder.h"
#include "test_scenes.h"

namespace covariant {
namespace {

// The textured quad with tangents generated: T = +x, w = 1.
TriangleMesh mappedQuad() {
  TriangleMesh quad = test::texturedQuad();
  generateTangents(quad, 0);
  return quad;
}

// A normal texture of `size`^2 texels whose tangent-space normal is `normal(x, y)`.
template <typename Normal>
std::shared_ptr<const Texture> normalTexture(int size, Normal normal) {
  std::vector<glm::vec3> texels;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) texels.push_back(0.5f * glm::normalize(normal(x, y)) + 0.5f);
  return std::make_shared<Texture>(size, size, std::move(texels));
}

// Bumps in both directions, tilting the normal by up to ~35 degrees.
std::shared_ptr<const Texture> bumps() {
  return normalTexture(16, [](int x, int y) {
    const float k = 2.f * 3.14159265f / 8.f;
    return glm::vec3(0.7f * std::sin(k * float(x)), 0.7f * std::cos(k * float(y)), 1.f);
  });
}

const glm::dmat3 kMirrorX(glm::dvec3(-1.0, 0.0, 0.0), glm::dvec3(0.0, 1.0, 0.0),
                          glm::dvec3(0.0, 0.0, 1.0));
const glm::dmat3 kStretch(glm::dvec3(3.0, 0.0, 0.0), glm::dvec3(0.0, 0.5, 0.0),
                          glm::dvec3(0.0, 0.0, 1.0));

// One normal-mapped phong quad per matrix, side by side.
Scene mappedScene(const std::vector<glm::dmat3>& matrices, std::shared_ptr<const Texture> texture) {
  Scene scene = test::emptyScene(120, 72);
  scene.camera.eye = {0.0, 1.0, -9.0};
  for (Material& material : scene.materials) material.normalTexture.texture = texture;
  const auto quad = test::addPrototype(scene, "quad", mappedQuad());
  for (std::size_t k = 0; k < matrices.size(); ++k) {
    const double x = 3.5 * (double(k) - 0.5 * double(matrices.size() - 1));
    test::addInstance(scene, quad, Affine{0.8 * matrices[k], {x, 0.0, 0.0}}, 1);
  }
  return scene;
}

// Whether every sample of the pixel hit something (an image without alpha: every pixel counts).
bool covered(const Image& image, int x, int y) {
  const int alpha = image.channelIndex("A");
  return alpha < 0 || image.at(x, y)[alpha] == 1.f;
}

// The largest difference of two renders' colours over pixels both cover.
double largestDifference(const Image& a, const Image& b) {
  double worst = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (covered(a, x, y) && covered(b, x, y))
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(double(a.at(x, y)[c]) - double(b.at(x, y)[c])));
  return worst;
}

Image renderWorld(const Scene& scene) {
  return Renderer(scene, RenderSettings{}).render(*ShadingRegistry::builtIn().find("world"));
}

TEST(NormalMaps, EveryVariantThatMustAgreeAgreesUnderShearMirrorAndStretch) {
  const Scene scene = mappedScene({test::shearMatrix(), kMirrorX, kStretch}, bumps());
  const ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), {});
  test::expectAgreement(report);
  for (const VariantComparison& c : report.variants) {
    if (c.expectedEqual) continue;
    EXPECT_GT(c.pixelsOverTolerance, 0u) << c.name;  // the naive ones differ
  }
  // The map is there: without it the image is another.
  Scene plain = scene;
  for (Material& material : plain.materials) material.normalTexture = TextureSlot{};
  EXPECT_GT(largestDifference(report.images[0], renderWorld(plain)), 0.1);
}

// The same quads with a metallic-roughness material and a spot light added: the BRDF's four
// cosines come from each variant's own perturbed frame (`model`'s covector in double through the
// metric factor), so the proof holds for pbr as for phong, and the map still shows.
TEST(NormalMaps, APbrMaterialUnderASpotLightAgreesUnderShearMirrorAndStretch) {
  Scene scene = mappedScene({test::shearMatrix(), kMirrorX, kStretch}, bumps());
  for (Material& material : scene.materials) {
    material.type = MaterialType::kPbr;
    material.metallic = 0.3;
    material.roughness = 0.4;
  }
  Light spot;
  spot.type = LightType::kSpot;
  spot.position = {0.0, 3.0, -4.0};
  spot.direction = glm::normalize(glm::dvec3(0.0, -3.0, 4.0));
  spot.innerCone = 0.3;
  spot.outerCone = 0.9;
  spot.intensity = 20.0;
  scene.lights.push_back(spot);
  const ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), {});
  test::expectAgreement(report);
  Scene plain = scene;
  for (Material& material : plain.materials) material.normalTexture = TextureSlot{};
  EXPECT_GT(largestDifference(report.images[0], renderWorld(plain)), 0.05);
}

// The baked mesh of each instance, with tangents generated from its world-space vertices and
// texture coordinates (as a tool that flattens a scene and regenerates MikkTSpace tangents
// would), renders as the instance does.
TEST(NormalMaps, InstancedEqualsBakedWithTangentsGeneratedInWorldSpace) {
  for (const glm::dmat3& A : {test::shearMatrix(), kMirrorX, kStretch}) {
    const Scene instanced = mappedScene({A}, bumps());
    Scene baked = flattenScene(instanced);
    TriangleMesh& mesh = baked.prototypes.at(0).mesh;
    mesh.tangents.clear();
    ASSERT_TRUE(generateTangents(mesh, 0));
    EXPECT_LT(largestDifference(renderWorld(instanced), renderWorld(baked)), 2e-3)
        << "det A = " << glm::determinant(A);
  }
}

// A normal tilted towards +v everywhere: under the mirror x -> -x, v still runs along the same
// world direction, so the mirrored quad is shaded as the unmirrored one. Without the handedness
// flip for det A < 0 its bitangent would point the other way and the tilt with it.
TEST(NormalMaps, AMirrorKeepsTheTiltTheTextureGives) {
  const auto tilt = normalTexture(2, [](int, int) { return glm::vec3(0.f, 0.6f, 1.f); });
  const Image straight = renderWorld(mappedScene({glm::dmat3(1.0)}, tilt));
  const Image mirrored = renderWorld(mappedScene({kMirrorX}, tilt));
  EXPECT_LT(largestDifference(straight, mirrored), 1e-4);
  const Image flat = renderWorld(mappedScene({glm::dmat3(1.0)}, nullptr));
  EXPECT_GT(largestDifference(straight, flat), 0.05);  // the tilt shows
}

TEST(NormalMaps, AFlatNormalMapEqualsNoNormalMap) {
  const auto flat = normalTexture(2, [](int, int) { return glm::vec3(0.f, 0.f, 1.f); });
  const std::vector<glm::dmat3> matrices{test::shearMatrix(), kMirrorX, kStretch};
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  std::vector<const ShadingVariantInfo*> variants;
  for (const ShadingVariantInfo& info : registry.all()) variants.push_back(&info);
  const Scene mapped = mappedScene(matrices, flat);
  const Scene plain = mappedScene(matrices, nullptr);
  Renderer withMap(mapped, RenderSettings{});
  Renderer without(plain, RenderSettings{});
  const std::vector<Image> a = withMap.render(variants), b = without.render(variants);
  for (std::size_t v = 0; v < variants.size(); ++v)
    EXPECT_LT(largestDifference(a[v], b[v]), 1e-5) << variants[v]->name;
}

// As Khronos' NegativeScaleTest builds it: one normal-mapped, single-sided glTF quad with its own
// TANGENT drawn by a plain node and by a node of scale [-1, 1, 1] beside it. Loaded from the file,
// the mirrored node shows its front (glTF: a negative determinant reverses the winding that makes
// the front), its bumps the way the texture says, and every variant that must agree does.
TEST(NormalMaps, AGltfNodeOfNegativeScaleValidates) {
  test::ScratchFolder dir("gltf_negative_scale");
  std::filesystem::copy_file(
      std::filesystem::path(COVARIANT_SOURCE_DIR) / "scenes/examples/textures/bumps.png",
      dir.path / "bumps.png");
  test::GltfWriter w;
  const int material = w.addMaterial({0.8f, 0.6f, 0.5f, 1.f});
  w.doc["images"] = {{{"uri", "bumps.png"}}};
  w.doc["textures"] = {{{"source", 0}}};
  w.doc["materials"][material]["normalTexture"] = {{"index", 0}, {"scale", 1.5}};
  const TriangleMesh quad = mappedQuad();
  const std::vector<glm::vec3> normals(4, glm::vec3(0.f, 0.f, -1.f));
  nlohmann::json primitive = w.primitive(quad.positions, {0, 2, 1, 0, 3, 2}, normals, material);
  primitive["attributes"]["TEXCOORD_0"] = w.addVec2(quad.texcoords[0]);
  primitive["attributes"]["TANGENT"] = w.addVec4(quad.tangents);
  w.addMesh({primitive});
  w.addNode({{"mesh", 0}, {"translation", {-1.2, 0, 0}}});
  w.addNode({{"mesh", 0}, {"translation", {1.2, 0, 0}}, {"scale", {-1, 1, 1}}});
  w.setScene({0, 1});
  Scene scene = loadGltfScene(dir.write("negative.gltf", w.gltf()).string());
  ASSERT_EQ(scene.instances.size(), 2u);
  EXPECT_FALSE(scene.materials.at(0).doubleSided);
  scene.camera = test::emptyScene().camera;
  scene.camera.eye = {0.0, 0.5, -6.0};
  scene.camera.width = 96;
  scene.camera.height = 48;
  const ValidationReport report = validateShading(scene, ShadingRegistry::builtIn(), {});
  test::expectAgreement(report);
  // Both quads are seen from the front (the background is black): each fills its half.
  const Image& image = report.images[0];
  int left = 0, right = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y)[0] + image.at(x, y)[1] + image.at(x, y)[2] > 0.f)
        ++(x < image.width / 2 ? left : right);
  EXPECT_GT(left, 200);
  EXPECT_GT(right, 200);
}

}  // namespace
}  // namespace covariant
