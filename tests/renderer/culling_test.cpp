// Back-face culling on whole scenes: the classification of `cull` against world-space geometry,
// and `render --cull`: closed meshes seen from outside look the same, open ones seen from behind
// disappear, and shadows are never culled.

#include <covariant/renderer/cull_filter.h>
#include <covariant/renderer/culling.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "geometry/random_matrices.h"
#include "test_scenes.h"

namespace covariant {
namespace {

using test::describe;
using test::kAllMatrixKinds;
using test::randomMatrix;
using test::randomUniform;
using test::randomUnitVector;
using test::seedTrace;
using test::testSeed;

constexpr CullTiming kNoTiming{1, 0.0};

glm::dvec3 randomPoint(std::mt19937_64& rng, double half) {
  return {randomUniform(rng, -half, half), randomUniform(rng, -half, half),
          randomUniform(rng, -half, half)};
}

// A matrix of the class, scaled so that its largest singular value is at most `size`.
glm::dmat3 boundedMatrix(std::mt19937_64& rng, test::MatrixKind kind, bool mirror, double size) {
  const glm::dmat3 A = randomMatrix(rng, kind, mirror);
  double frobenius = 0.0;
  for (int c = 0; c < 3; ++c) frobenius += glm::dot(A[c], A[c]);
  return A * (size / std::sqrt(frobenius));  // sigma_max <= |A|_F
}

// Instances of every class (with and without mirror) of closed meshes, or of every shape when
// `open` is set, in [-3, 3]^3; the eye on a sphere of radius 14 around them, outside everything.
Scene randomScene(std::mt19937_64& rng, bool open, int width = 96, int height = 72) {
  Scene scene = test::emptyScene(width, height);
  std::vector<std::uint32_t> shapes = {test::addPrototype(scene, "cube", makeCube()),
                                       test::addPrototype(scene, "sphere", makeSphere(24, 12))};
  if (open) {
    shapes.push_back(test::addPrototype(scene, "plane", makePlane()));
    shapes.push_back(
        test::addPrototype(scene, "patch", makeBezierPatch(defaultBezierControlPoints(), 6)));
  }
  for (const auto kind : kAllMatrixKinds)
    for (const bool mirror : {false, true}) {
      const std::uint32_t shape = shapes[rng() % shapes.size()];
      test::addInstance(scene, shape,
                        Affine{boundedMatrix(rng, kind, mirror, 1.4), randomPoint(rng, 3.0)},
                        std::uint32_t(rng() % 2));
    }
  scene.camera.eye = 14.0 * randomUnitVector(rng);
  scene.camera.lookAt = randomPoint(rng, 1.0);
  return scene;
}

std::string describeScene(const Scene& scene) {
  std::string text = "eye " + describe(scene.camera.eye);
  for (const Instance& instance : scene.instances)
    text += "\n  " + scene.prototypes[instance.prototype].name + " " +
            describe(instance.worldFromObject.A) + " t " + describe(instance.worldFromObject.t);
  return text;
}

// The back-face flags of the baked scene: world-space vertices, planes from world winding (which
// flattenScene reverses for mirrors). 1 back, 0 front, 2 too close to call in float geometry.
std::vector<std::uint8_t> bakedReference(const Scene& scene) {
  const Scene baked = flattenScene(scene);
  const glm::dvec4 eye(scene.camera.eye, 1.0);
  std::vector<std::uint8_t> flags;
  for (const Instance& instance : baked.instances) {
    const Prototype& prototype = baked.prototypes[instance.prototype];
    if (prototype.kind != PrototypeKind::kTriangles) continue;
    for (const glm::uvec3& tri : prototype.mesh.triangles) {
      const glm::dvec3 p0(prototype.mesh.positions[tri.x]), p1(prototype.mesh.positions[tri.y]),
          p2(prototype.mesh.positions[tri.z]);
      const Plane plane = planeOfTriangle(p0, p1, p2);
      const double value = glm::dot(plane, eye);
      const double scale = glm::length(glm::dvec3(plane)) * (glm::length(eye) + glm::length(p0));
      flags.push_back(std::abs(value) <= 1e-4 * scale ? 2 : (facesEye(plane, eye) ? 0 : 1));
    }
  }
  return flags;
}

TEST(Culling, EverySpaceMatchesTheBakedWorldGeometry) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  std::size_t compared = 0, close = 0;
  for (int round = 0; round < 40; ++round) {
    const Scene scene = randomScene(rng, true);
    SCOPED_TRACE("round " + std::to_string(round) + ": " + describeScene(scene));
    const CullCamera camera = cullCameraOf(scene.camera);
    const CullWorkload workload(scene);
    const std::vector<std::uint8_t> reference = bakedReference(scene);
    ASSERT_EQ(workload.triangles(), reference.size());
    ASSERT_EQ(workload.triangles(), scene.trianglesInstanced());
    const std::vector<std::uint8_t> ties = workload.ties(camera);
    for (const CullSpace space : kAllCullSpaces) {
      SCOPED_TRACE(std::string(toString(space)));
      std::vector<std::uint8_t> flags;
      workload.classify(space, camera, flags);
      ASSERT_EQ(flags.size(), reference.size());
      for (std::size_t t = 0; t < flags.size(); ++t) {
        if (reference[t] == 2 || ties[t]) {
          ++close;
          continue;
        }
        ++compared;
        ASSERT_EQ(flags[t], reference[t]) << "triangle " << t;
      }
    }
    const CullReport report = classifyBackFaces(scene, camera, kNoTiming);
    EXPECT_EQ(report.disagreements, 0u);
    EXPECT_EQ(report.triangles, scene.trianglesInstanced());
    ASSERT_EQ(report.spaces.size(), 4u);
    for (const CullSpaceResult& space : report.spaces) {
      EXPECT_LE(space.backFacing, report.spaces[0].backFacing + report.ties);
      EXPECT_GE(space.backFacing + report.ties, report.spaces[0].backFacing);
    }
  }
  EXPECT_LE(close, compared / 1000) << "near-ties must be rare with random eyes";
}

TEST(Culling, EyeOnAFacePlaneIsATieNotADisagreement) {
  Scene scene = test::emptyScene();
  test::addInstance(scene, test::addPrototype(scene, "cube", makeCube()),
                    translation({2.0, 0.0, 0.0}));
  scene.camera.eye = {3.0, 0.4, -7.0};  // in the plane x = 3 of the cube's +x face
  const CullReport report = classifyBackFaces(scene, cullCameraOf(scene.camera), kNoTiming);
  EXPECT_EQ(report.ties, 2u);
  EXPECT_EQ(report.disagreements, 0u);
  EXPECT_EQ(report.triangles, 12u);
  // Away from the tie only the -z face looks at the eye: 8 back-facing, and the 2 tied either way.
  for (const CullSpaceResult& space : report.spaces) {
    EXPECT_GE(space.backFacing, 8u);
    EXPECT_LE(space.backFacing, 10u);
  }
}

TEST(Culling, AnalyticSpheresAreSkippedAndCounted) {
  Scene scene = test::emptyScene();
  Prototype ball;
  ball.name = "ball";
  ball.kind = PrototypeKind::kAnalyticSphere;
  scene.prototypes.push_back(ball);
  test::addInstance(scene, 0, scaling({1.0, 2.0, 1.0}));
  test::addInstance(scene, test::addPrototype(scene, "cube", makeCube()),
                    translation({3.0, 0.0, 0.0}));
  const CullReport report = classifyBackFaces(scene, cullCameraOf(scene.camera), kNoTiming);
  EXPECT_EQ(report.skippedInstances, 1u);
  EXPECT_EQ(report.instances, 1u);
  EXPECT_EQ(report.triangles, 12u);
}

TEST(Culling, ReportJsonHasTheSpecKeys) {
  std::mt19937_64 rng(testSeed());
  const Scene scene = randomScene(rng, true);
  const CullReport report = classifyBackFaces(scene, cullCameraOf(scene.camera), {2, 0.001});
  for (const CullSpaceResult& space : report.spaces) EXPECT_GT(space.nsPerTriangle, 0.0);
  const std::string json = cullReportJson(report);
  for (const char* key :
       {"\"triangles\"", "\"spaces\"", "\"name\": \"modeling\"", "\"name\": \"world\"",
        "\"name\": \"viewing\"", "\"name\": \"clipping\"", "\"back_facing\"", "\"ns_per_triangle\"",
        "\"disagreements\"", "\"ties\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
}

Image renderWith(const Scene& scene, const char* shading, std::optional<CullSpace> cull) {
  RenderSettings settings;
  settings.spp = 1;
  settings.aovs = kAovInstance | kAovNormal | kAovDepth | kAovPosition;
  if (cull) settings.primaryFilter = backFaceCullingFilter(*cull);
  Renderer renderer(scene, settings);
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  return renderer.render(*registry.find(shading));
}

TEST(Culling, ClosedMeshesSeenFromOutsideRenderIdentically) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (int round = 0; round < 3; ++round) {
    const Scene scene = randomScene(rng, false);
    SCOPED_TRACE("round " + std::to_string(round) + ": " + describeScene(scene));
    for (const char* shading : {"world", "flattened"}) {
      SCOPED_TRACE(shading);
      const Image plain = renderWith(scene, shading, std::nullopt);
      const int cI = plain.channelIndex("instance");
      int covered = 0;
      for (int y = 0; y < plain.height; ++y)
        for (int x = 0; x < plain.width; ++x) covered += plain.at(x, y)[cI] >= 0.f;
      ASSERT_GT(covered, plain.width * plain.height / 50) << "the instances are in view";
      for (const CullSpace space : kAllCullSpaces) {
        SCOPED_TRACE(std::string(toString(space)));
        const Image culled = renderWith(scene, shading, space);
        ASSERT_EQ(culled.pixels.size(), plain.pixels.size());
        std::size_t different = 0;
        for (std::size_t i = 0; i < plain.pixels.size(); ++i)
          different += plain.pixels[i] != culled.pixels[i];
        EXPECT_EQ(different, 0u) << "of " << plain.pixels.size() << " channel values";
      }
    }
  }
}

// One plane seen from below: its outward side (+y) faces away from the eye.
Scene planeFromBelow(const Affine& m) {
  Scene scene = test::emptyScene(64, 64);
  scene.camera.eye = {0.3, -4.0, -1.0};
  scene.camera.lookAt = {0.0, 0.0, 0.0};
  test::addInstance(scene, test::addPrototype(scene, "plane", makePlane()), m);
  return scene;
}

int pixelsOf(const Image& image, int instance) {
  const int cI = image.channelIndex("instance");
  int count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) count += image.at(x, y)[cI] == float(instance);
  return count;
}

TEST(Culling, OpenMeshSeenFromBehindDisappears) {
  const Scene scene = planeFromBelow(Affine{glm::dmat3(2.0), glm::dvec3(0.0)});
  for (const char* shading : {"world", "flattened"}) {
    SCOPED_TRACE(shading);
    const Image plain = renderWith(scene, shading, std::nullopt);
    ASSERT_GT(pixelsOf(plain, 0), 500);
    for (const CullSpace space : kAllCullSpaces) {
      SCOPED_TRACE(std::string(toString(space)));
      const Image culled = renderWith(scene, shading, space);
      EXPECT_EQ(pixelsOf(culled, -1), culled.width * culled.height) << "instance -1 everywhere";
    }
  }
}

// A mirror turns an open surface over: y -> -y makes the outward side -y, which faces the eye
// below. The covector plane says so without any flip; a sheared mirror too.
TEST(Culling, MirroredOpenMeshTurnsItsFrontToTheEye) {
  glm::dmat3 flip(2.0);
  flip[1][1] = -2.0;
  glm::dmat3 shearFlip = flip;
  shearFlip[0][1] = 0.5;  // y += 0.5 x: tilts the plane
  for (const glm::dmat3& A : {flip, shearFlip}) {
    SCOPED_TRACE(describe(A));
    const Scene scene = planeFromBelow(Affine{A, glm::dvec3(0.0)});
    for (const char* shading : {"world", "flattened"}) {
      SCOPED_TRACE(shading);
      const Image plain = renderWith(scene, shading, std::nullopt);
      ASSERT_GT(pixelsOf(plain, 0), 500);
      for (const CullSpace space : kAllCullSpaces) {
        SCOPED_TRACE(std::string(toString(space)));
        const Image culled = renderWith(scene, shading, space);
        EXPECT_EQ(culled.pixels, plain.pixels);
      }
    }
  }
}

// A roof seen from below is culled for primary rays but still casts its shadow on the floor.
TEST(Culling, ShadowRaysAreNotCulled) {
  Scene scene = test::emptyScene(96, 96);
  scene.lights.clear();
  Light sun;
  sun.direction = {0.0, -1.0, 0.0};
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 0.05;
  scene.lights = {sun, ambient};
  scene.camera.eye = {0.0, -0.2, -6.0};
  scene.camera.lookAt = {0.0, -0.8, 0.0};
  const auto plane = test::addPrototype(scene, "plane", makePlane());
  test::addInstance(scene, plane, Affine{glm::dmat3(8.0), {0.0, -1.5, 0.0}});  // floor
  glm::dmat3 roofScale(1.5);
  test::addInstance(scene, plane, Affine{roofScale, {0.0, 1.0, 0.0}});  // roof, above the eye
  const Image plain = renderWith(scene, "world", std::nullopt);
  ASSERT_GT(pixelsOf(plain, 1), 50) << "the roof is in view from below";
  for (const CullSpace space : kAllCullSpaces) {
    SCOPED_TRACE(std::string(toString(space)));
    const Image culled = renderWith(scene, "world", space);
    EXPECT_EQ(pixelsOf(culled, 1), 0);
    // Floor pixels under the roof are in its shadow: ambient only, darker than the lit floor.
    const int cI = culled.channelIndex("instance"), cP = culled.channelIndex("P.X");
    double shadowed = 0.0, lit = 0.0;
    int nShadowed = 0, nLit = 0;
    for (int y = 0; y < culled.height; ++y)
      for (int x = 0; x < culled.width; ++x) {
        const float* px = culled.at(x, y);
        if (px[cI] != 0.f) continue;
        const bool under = std::abs(px[cP]) < 1.4f && std::abs(px[cP + 2]) < 1.4f;
        (under ? shadowed : lit) += double(px[0]);
        ++(under ? nShadowed : nLit);
        // Floor pixels seen in both renders are the same, shadow included.
        if (plain.at(x, y)[cI] == 0.f) {
          for (std::size_t c = 0; c < culled.channelCount(); ++c)
            ASSERT_EQ(px[c], plain.at(x, y)[c]) << x << "," << y;
        }
      }
    ASSERT_GT(nShadowed, 20);
    ASSERT_GT(nLit, 20);
    EXPECT_LT(shadowed / nShadowed, 0.25 * (lit / nLit));
  }
}

}  // namespace
}  // namespace covariant
