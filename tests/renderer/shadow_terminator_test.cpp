// The shadow terminator of a coarse smooth-shaded sphere (segments [12, 6]) under a grazing light,
// against a finely tessellated sphere: with shadow rays from the flat triangles the lit side ends
// in steps; from the smooth surface (Hanika 2021) the error left is what the interpolated normals
// alone make, measured on the same coarse sphere without shadows.

#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/scenes/scene_loader.h>

#include <gtest/gtest.h>
#include <cmath>
#include <string>

namespace covariant {
namespace {

// Light from the right and slightly behind: the terminator crosses the sphere's visible face.
const glm::vec3 kToLight = glm::normalize(glm::vec3(1.f, 0.35f, 0.3f));

std::string sphereScene(const std::string& segments, const std::string& rotation, bool shadows) {
  return R"({
    "camera": {"eye": [0, 0, -3.2], "look_at": [0, 0, 0], "fov_y_deg": 45,
               "resolution": [128, 128]},
    "lights": [{"type": "directional", "direction": [-1, -0.35, -0.3], "shadows": )" +
         std::string(shadows ? "true" : "false") + R"(}],
    "materials": {"white": {"type": "diffuse", "albedo": [1, 1, 1]}},
    "meshes": {"ball": {"shape": "sphere", "segments": )" +
         segments + R"(}},
    "instances": [{"mesh": "ball", "material": "white", "transform": {"rotate": )" +
         rotation + R"(}}]})";
}

Image render(const std::string& json, bool smoothShadowStart, unsigned aovs = 0) {
  RenderSettings settings;
  settings.spp = 1;
  settings.smoothShadowStart = smoothShadowStart;
  settings.aovs = aovs;
  Renderer renderer(loadSceneFromString(json, "terminator.json"), settings);
  return renderer.render(*ShadingRegistry::builtIn().find("world"));
}

// Mean |coarse - fine| of R over the terminator band: pixels on both spheres whose fine normal
// is within cos 0.35 of perpendicular to the light.
double bandError(const Image& coarse, const Image& fine) {
  const int nx = fine.channelIndex("N.X");
  double sum = 0.0;
  int count = 0;
  for (int y = 0; y < fine.height; ++y)
    for (int x = 0; x < fine.width; ++x) {
      const float* f = fine.at(x, y);
      const float* c = coarse.at(x, y);
      if (f[3] < 1.f || c[3] < 1.f) continue;
      const float cosine = glm::dot(glm::vec3(f[nx], f[nx + 1], f[nx + 2]), kToLight);
      if (std::abs(cosine) > 0.35f) continue;
      sum += double(std::abs(c[0] - f[0]));
      ++count;
    }
  EXPECT_GT(count, 500) << "the band is in view";
  return count ? sum / count : 0.0;
}

TEST(ShadowTerminator, SmoothShadowStartRemovesTheSteps) {
  double excessBefore = 0.0, excessAfter = 0.0;
  for (const char* rotation :
       {R"({"axis": [0, 1, 0], "degrees": 0})", R"({"axis": [0, 1, 0], "degrees": 17})",
        R"({"axis": [1, 0, 0], "degrees": 23})", R"({"axis": [1, 1, 0], "degrees": 41})",
        R"({"axis": [0, 0, 1], "degrees": 64})"}) {
    SCOPED_TRACE(rotation);
    const Image fine = render(sphereScene("[768, 384]", rotation, true), true, kAovNormal);
    const double normalsAlone =
        bandError(render(sphereScene("[12, 6]", rotation, false), true), fine);
    const double before = bandError(render(sphereScene("[12, 6]", rotation, true), false), fine);
    const double after = bandError(render(sphereScene("[12, 6]", rotation, true), true), fine);
    std::printf("rotate %s: band error %.4f flat start, %.4f smooth start, %.4f no shadows\n",
                rotation, before, after, normalsAlone);
    EXPECT_GT(before, normalsAlone) << "the steps are there to remove";
    excessBefore += before - normalsAlone;
    excessAfter += after - normalsAlone;
  }
  std::printf("error beyond the normals' own: %.4f before, %.4f after (%.1fx)\n", excessBefore,
              excessAfter, excessBefore / std::max(excessAfter, 1e-9));
  EXPECT_LE(4.0 * excessAfter, excessBefore);
}

// Geometry without vertex normals (cube, plane) keeps its shadow rays exactly; other objects
// still shadow a smooth sphere.
TEST(ShadowTerminator, FlatGeometryUnchangedAndObjectsStillCastShadows) {
  const std::string scene = R"({
    "camera": {"eye": [0, 2, -6], "look_at": [0, 0.5, 0], "resolution": [96, 72]},
    "lights": [{"type": "directional", "direction": [0, -1, 0.2]}],
    "materials": {"white": {"type": "diffuse", "albedo": [1, 1, 1]}},
    "meshes": {"floor": {"shape": "plane"}, "box": {"shape": "cube"},
               "ball": {"shape": "sphere", "segments": [16, 8]}},
    "instances": [
      {"mesh": "floor", "material": "white", "transform": {"scale": 5}},
      {"mesh": "box", "material": "white",
       "transform": [{"translate": [1.5, 0.5, 0]}, {"rotate": {"axis": [0, 1, 0], "degrees": 30}},
                     {"scale": 0.5}]},
      {"mesh": "ball", "material": "white", "transform": {"translate": [-1.2, 0.8, 0]}},
      {"mesh": "box", "material": "white",
       "transform": [{"translate": [-1.2, 2.4, -0.3]}, {"scale": [0.3, 0.05, 0.3]}]}]})";
  const Image flat = render(scene, false, kAovInstance | kAovNormal);
  const Image smooth = render(scene, true, kAovInstance | kAovNormal);
  const int id = flat.channelIndex("instance"), nx = flat.channelIndex("N.X");
  const glm::vec3 toLight = glm::normalize(glm::vec3(0.f, 1.f, -0.2f));
  int ballPixels = 0, slabShadowOnBall = 0;
  for (int y = 0; y < flat.height; ++y)
    for (int x = 0; x < flat.width; ++x) {
      const float* a = flat.at(x, y);
      const float* b = smooth.at(x, y);
      if (a[id] != 2.f) {
        EXPECT_EQ(a[0], b[0]) << "flat geometry: pixel " << x << ", " << y;
        continue;
      }
      ++ballPixels;
      // The ball's top faces the light squarely, far from its terminator: dark only in the
      // slab's shadow.
      const float facing = glm::dot(glm::vec3(b[nx], b[nx + 1], b[nx + 2]), toLight);
      slabShadowOnBall += facing > 0.8f && b[0] == 0.f;
    }
  EXPECT_GT(ballPixels, 200);
  EXPECT_GT(slabShadowOnBall, 20) << "the slab still shadows the smooth ball";
}

}  // namespace
}  // namespace covariant
