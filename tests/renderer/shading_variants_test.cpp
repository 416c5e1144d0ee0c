// Every built-in variant through ShadingVariant::shade, against `world`, on random surface points
// of instances of every transform class: diffuse and phong materials, directional and point
// lights, ambient, and shadows from a fake LightVisibility that answers the same for every
// variant (the renderer's contract: one shadow test per point and light, shared).

#include <covariant/geometry/transform_class.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/renderer/shading_registry.h>
#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <random>

#include "geometry/random_matrices.h"
#include "test_scenes.h"

namespace covariant {
namespace {

using test::describe;
using test::kAllMatrixKinds;
using test::MatrixKind;
using test::randomMatrix;
using test::randomUniform;
using test::randomUnitVector;
using test::seedTrace;
using test::testSeed;

// Light k of point `point` is visible unless (point + k) % 3 == 0: deterministic, so every
// variant sees the same shadows, and each light is shadowed somewhere.
class PatternVisibility final : public LightVisibility {
 public:
  explicit PatternVisibility(std::size_t point) : point_(point) {}
  bool visible(std::size_t light) override { return (point_ + light) % 3 != 0; }
  const EmitterSamples& emitterSamples() override { return samples; }

  EmitterSamples samples;  // none unless a test sets them

 private:
  std::size_t point_;
};

struct Fixture {
  Scene scene;
  std::vector<InstanceTransforms> transforms;
  ShadingContext context;
  std::vector<SurfacePoint> points;
};

// One instance per matrix (materials alternate diffuse / phong) and `perInstance` random surface
// points on each: p_m on the unit sphere, a random normal facing roughly outward.
Fixture makeFixture(const std::vector<glm::dmat3>& matrices, std::mt19937_64& rng,
                    int perInstance = 200) {
  Fixture f;
  f.scene = test::emptyScene();
  Light second;  // a second point light, no shadows, close by: the falloff matters
  second.type = LightType::kPoint;
  second.position = {-2.0, 1.0, -3.0};
  second.intensity = 6.0;
  second.shadows = false;
  f.scene.lights.push_back(second);
  const auto sphere = test::addPrototype(f.scene, "sphere", makeSphere(8, 4));
  for (std::size_t i = 0; i < matrices.size(); ++i) {
    const glm::dvec3 t(randomUniform(rng, -2.0, 2.0), randomUniform(rng, -1.0, 1.0),
                       randomUniform(rng, -2.0, 2.0));
    test::addInstance(f.scene, sphere, Affine{matrices[i], t}, std::uint32_t(i % 2));
  }
  f.transforms = makeInstanceTransforms(f.scene);
  const glm::dvec3 eye = f.scene.camera.eye;
  const glm::dmat4 clipFromWorld = glm::perspective(glm::radians(45.0), 1.0, 0.01, 1000.0) *
                                   glm::lookAt(eye, f.scene.camera.lookAt, f.scene.camera.up);
  f.context = makeShadingContext(f.scene, f.transforms, glm::vec3(eye), glm::mat4(clipFromWorld));
  for (std::size_t i = 0; i < matrices.size(); ++i) {
    const Affine& m = f.scene.instances[i].worldFromObject;
    for (int j = 0; j < perInstance; ++j) {
      SurfacePoint p;
      p.instance = static_cast<std::uint32_t>(i);
      const glm::dvec3 pObject = randomUnitVector(rng);
      p.pObject = glm::vec3(pObject);
      p.pWorld = glm::vec3(m.applyPoint(pObject));
      p.from = glm::vec3(eye);
      p.nObject = Normal3f(glm::vec3(glm::normalize(pObject + 0.3 * randomUnitVector(rng))));
      p.ngObject = p.nObject;
      f.points.push_back(p);
    }
  }
  return f;
}

// Two emitter samples for a point, as the light sampler would hand them to every variant: a point
// of a tilted emitter above it (light technique) and, to its side, an emitter point or a light at
// infinity (BRDF technique).

EmitterSamples emitterSamplesAt(const glm::vec3& p, std::size_t i) {
  EmitterSamples s;
  const double a = 0.7 * double(i % 11);
  s.light.present = s.brdf.present = true;
  s.light.technique = EmitterSample::Technique::kLight;
  s.light.position = glm::dvec3(p) + glm::dvec3(std::cos(a), 3.0, std::sin(a));
  s.light.normal = glm::normalize(glm::vec3(0.3f, -1.f, 0.2f));
  s.light.radiance = glm::vec3(2.f, 1.5f, 1.f);
  s.light.lightPdf = 0.4f;
  s.brdf.technique = EmitterSample::Technique::kBrdf;
  s.brdf.radiance = glm::vec3(1.f, 1.f, 3.f);
  if (i % 2) {  // an emitter's point, or every other point a light at infinity
    s.brdf.position = glm::dvec3(p) + glm::dvec3(-2.0, 1.0 + std::sin(a), -1.5);
    s.brdf.normal = glm::normalize(glm::vec3(1.f, -0.5f, 0.6f));
    s.brdf.lightPdf = 0.4f;
  } else {
    s.brdf.atInfinity = true;
    s.brdf.position = glm::normalize(glm::dvec3(-1.0, 2.0 + std::sin(a), 0.5));
    s.brdf.lightPdf = 0.2f;
  }
  return s;
}

// Largest |variant - world| over the fixture's points, per instance.
std::vector<double> worstDifference(const Fixture& f, const ShadingVariantInfo& variant) {
  const auto world = ShadingRegistry::builtIn().get("world").create(f.context);
  const auto other = variant.create(f.context);
  std::vector<double> worst(f.scene.instances.size(), 0.0);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    PatternVisibility a(i), b(i);
    if (f.context.sampledLights) a.samples = b.samples = emitterSamplesAt(f.points[i].pWorld, i);
    const glm::vec3 reference = world->shade(f.points[i], a);
    const glm::vec3 got = other->shade(f.points[i], b);
    const double scale = std::max(1.0, double(std::max({reference.r, reference.g, reference.b})));
    double& w = worst[f.points[i].instance];
    for (int c = 0; c < 3; ++c) w = std::max(w, std::abs(double(got[c] - reference[c])) / scale);
  }
  return worst;
}

// Random matrices of every class and mirror flag, with cond(A) <= 4 like a scene's (the float
// error of `model` grows with cond(A)^2: shading_math_test.cpp covers the rest).
std::vector<glm::dmat3> sceneLikeMatrices(std::mt19937_64& rng, MatrixKind kind, bool mirror) {
  std::vector<glm::dmat3> matrices;
  while (matrices.size() < 12) {
    const glm::dmat3 A = randomMatrix(rng, kind, mirror);
    if (conditionNumber(A) <= 4.0) matrices.push_back(A);
  }
  return matrices;
}

TEST(ShadingVariants, RegistryHoldsTheSpecVariantsInOrder) {
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  EXPECT_EQ(registry.names(), "world|adjoint|model|model-euclidean|tangent|clip|flattened");
  for (const char* name : {"world", "adjoint", "model", "clip", "flattened"})
    EXPECT_EQ(registry.find(name)->agreement, Agreement::kAlways) << name;
  for (const char* name : {"model-euclidean", "tangent"})
    EXPECT_EQ(registry.find(name)->agreement, Agreement::kSimilarityOnly) << name;
  for (const ShadingVariantInfo& info : registry.all()) {
    EXPECT_EQ(info.tracesFlattenedScene, info.name == "flattened") << info.name;
    // What help and the validate report show: a line and the derivation's equations.
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_EQ(info.description.find('\n'), std::string::npos) << info.name;
    EXPECT_FALSE(info.equations.empty()) << info.name;
    for (int equation : info.equations)
      EXPECT_FALSE(equationFormula(equation).empty()) << info.name;
  }
  EXPECT_EQ(equationList(registry.get("model")), "eq. 15, 16, 17, 18, 19, 34, 35");
  EXPECT_EQ(toString(registry.get("tangent").agreement), "similarities only");
  EXPECT_THROW(registry.get("no-such-variant"), std::out_of_range);
}

TEST(ShadingVariants, AlwaysVariantsEqualWorldForEveryClass) {
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  for (MatrixKind kind : kAllMatrixKinds)
    for (bool mirror : {false, true}) {
      SCOPED_TRACE(test::describe(kind, mirror));
      Fixture f = makeFixture(sceneLikeMatrices(rng, kind, mirror), rng);
      for (const ShadingVariantInfo& info : registry.all()) {
        if (info.agreement != Agreement::kAlways) continue;
        for (bool emitters : {false, true}) {  // with area-light samples too
          f.context.sampledLights = emitters;
          const std::vector<double> worst = worstDifference(f, info);
          for (std::size_t i = 0; i < worst.size(); ++i) {
            SCOPED_TRACE(describe(f.scene.instances[i].worldFromObject.A));
            EXPECT_LT(worst[i], kDefaultRelativeTolerance) << info.name << " " << emitters;
          }
        }
      }
    }
}

TEST(ShadingVariants, NaiveVariantsEqualWorldForSimilaritiesOnly) {
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  const std::uint64_t seed = testSeed();
  SCOPED_TRACE(seedTrace(seed));
  std::mt19937_64 rng(seed);
  for (MatrixKind kind : kAllMatrixKinds)
    for (bool mirror : {false, true}) {
      SCOPED_TRACE(test::describe(kind, mirror));
      const bool similarity = kind == MatrixKind::kRigid || kind == MatrixKind::kSimilarity;
      Fixture f = makeFixture(sceneLikeMatrices(rng, kind, mirror), rng);
      for (const ShadingVariantInfo& info : registry.all()) {
        if (info.agreement != Agreement::kSimilarityOnly) continue;
        for (bool emitters : {false, true}) {
          f.context.sampledLights = emitters;
          const std::vector<double> worst = worstDifference(f, info);
          for (std::size_t i = 0; i < worst.size(); ++i) {
            SCOPED_TRACE(describe(f.scene.instances[i].worldFromObject.A));
            if (similarity)
              EXPECT_LT(worst[i], kDefaultRelativeTolerance) << info.name << " " << emitters;
            else
              EXPECT_GT(worst[i], 1e-2) << info.name;  // over 200 points: clearly visible
          }
        }
      }
    }
}

TEST(ShadingVariants, FlattenedShadesLikeWorldOnTheBakedScene) {
  // Its arithmetic is world's; what differs is the scene the Renderer traces for it.
  std::mt19937_64 rng(testSeed());
  const Fixture f = makeFixture({test::shearMatrix(), test::mirrorMatrix()}, rng);
  for (double w : worstDifference(f, ShadingRegistry::builtIn().get("flattened")))
    EXPECT_EQ(w, 0.0);
}

}  // namespace
}  // namespace covariant
