// The normal AOV of instanced cubes under shear and under a mirror equals the analytic face
// normals normalize(A^{-T} e_k) on every pixel they cover.

#include <covariant/geometry/normal_matrix.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>
#include <cmath>

#include "test_scenes.h"

namespace covariant {
namespace {

struct Coverage {
  int pixels = 0;
  int checked = 0;
  double worst = 0.0;
};

Coverage checkCube(const Image& image, const Affine& m, int instance) {
  const int cN = image.channelIndex("N.X"), cNg = image.channelIndex("Ng.X");
  const int cP = image.channelIndex("P.X"), cI = image.channelIndex("instance");
  const glm::dmat3 normalMatrix = inverseTranspose(m.A);
  const Affine objectFromWorld = inverse(m);
  Coverage result;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float* px = image.at(x, y);
      if (px[cI] != float(instance)) continue;
      ++result.pixels;
      // Which face was hit: the object-space coordinate closest to +-1.
      const glm::dvec3 p = objectFromWorld.applyPoint(glm::dvec3(px[cP], px[cP + 1], px[cP + 2]));
      const glm::dvec3 a = glm::abs(p);
      const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
      const double second =
          std::max({axis == 0 ? 0 : a.x, axis == 1 ? 0 : a.y, axis == 2 ? 0 : a.z});
      if (a[axis] - second < 1e-3) continue;  // on an edge: either face is right
      glm::dvec3 e(0.0);
      e[axis] = p[axis] > 0 ? 1.0 : -1.0;
      const glm::dvec3 expected = glm::normalize(normalMatrix * e);
      for (int c : {cN, cNg}) {
        const glm::dvec3 got(px[c], px[c + 1], px[c + 2]);
        result.worst = std::max(result.worst, glm::length(got - expected));
      }
      ++result.checked;
    }
  return result;
}

void expectAnalyticNormals(const glm::dmat3& A) {
  Scene scene = test::emptyScene(128, 128);
  const auto cube = test::addPrototype(scene, "cube", makeCube());
  const Affine m{A, {0.0, 0.0, 0.0}};
  test::addInstance(scene, cube, m);
  RenderSettings settings;
  settings.spp = 1;
  settings.aovs = kAovNormal | kAovGeometricNormal | kAovPosition | kAovInstance;
  Renderer renderer(scene, settings);
  const ShadingRegistry registry = ShadingRegistry::builtIn();
  const Image image = renderer.render(*registry.find("world"));
  const Coverage coverage = checkCube(image, m, 0);
  EXPECT_GT(coverage.pixels, 1000);
  EXPECT_GT(coverage.checked, coverage.pixels * 9 / 10);
  EXPECT_LT(coverage.worst, 1e-5);
}

TEST(NormalAov, ShearedCubeHasInverseTransposeFaceNormals) {
  expectAnalyticNormals(test::shearMatrix());
}

TEST(NormalAov, MirroredCubeHasOutwardInverseTransposeFaceNormals) {
  ASSERT_LT(glm::determinant(test::mirrorMatrix()), 0.0);
  expectAnalyticNormals(test::mirrorMatrix());
}

TEST(NormalAov, RigidAndNonUniformScaleToo) {
  expectAnalyticNormals(glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.7, glm::dvec3(1.0, 1.0, 0.0))));
  expectAnalyticNormals(glm::dmat3(glm::scale(glm::dmat4(1.0), glm::dvec3(1.6, 0.4, 1.0))));
}

TEST(NormalAov, TheClassicBugWouldBeCaught) {
  // Sanity of the check itself: A n differs from A^{-T} n on a sheared cube.
  const glm::dmat3 A = test::shearMatrix();
  const glm::dvec3 e(0.0, 1.0, 0.0);
  EXPECT_GT(glm::length(glm::normalize(A * e) - glm::normalize(inverseTranspose(A) * e)), 0.1);
}

TEST(NormalAov, MissesAreMarked) {
  Scene scene = test::emptyScene(16, 16);
  test::addInstance(scene, test::addPrototype(scene, "cube", makeCube()),
                    translation({50.0, 0.0, 0.0}));
  RenderSettings settings;
  settings.spp = 1;
  settings.aovs = kAovInstance | kAovDepth;
  Renderer renderer(scene, settings);
  const Image image = renderer.render(*ShadingRegistry::builtIn().find("world"));
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      EXPECT_EQ(image.at(x, y)[image.channelIndex("instance")], -1.f);
      EXPECT_TRUE(std::isinf(image.at(x, y)[image.channelIndex("Z")]));
      EXPECT_EQ(image.at(x, y)[0], 0.f);
    }
}

}  // namespace
}  // namespace covariant
