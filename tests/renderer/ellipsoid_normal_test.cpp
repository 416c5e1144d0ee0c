// `ellipsoid-exact`: Embree's analytic unit sphere under an instance matrix is the ellipsoid
// (p - t)^T A^{-T} A^{-1} (p - t) = 1, and its rendered normal AOV must be that surface's
// gradient direction, A^{-T} A^{-1} (p - t), normalised, on every pixel it covers.

#include <covariant/geometry/normal_matrix.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/shading_registry.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "test_scenes.h"

namespace covariant {
namespace {

std::uint32_t addAnalyticSphere(Scene& scene) {
  Prototype prototype;
  prototype.name = "egg";
  prototype.kind = PrototypeKind::kAnalyticSphere;
  scene.prototypes.push_back(std::move(prototype));
  return static_cast<std::uint32_t>(scene.prototypes.size() - 1);
}

struct Check {
  int pixels = 0;
  double worstNormal = 0.0;   // |N - analytic gradient direction|, also for Ng
  double worstSurface = 0.0;  // |(p - t)^T A^{-T} A^{-1} (p - t) - 1|
};

Check checkEllipsoid(const Image& image, const Affine& m, int instance) {
  const int cN = image.channelIndex("N.X"), cNg = image.channelIndex("Ng.X");
  const int cP = image.channelIndex("P.X"), cI = image.channelIndex("instance");
  const glm::dmat3 objectFromWorld = glm::inverse(m.A);
  const glm::dmat3 gradient = glm::transpose(objectFromWorld) * objectFromWorld;  // A^{-T} A^{-1}
  Check check;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float* px = image.at(x, y);
      if (px[cI] != float(instance)) continue;
      ++check.pixels;
      const glm::dvec3 d = glm::dvec3(px[cP], px[cP + 1], px[cP + 2]) - m.t;
      check.worstSurface = std::max(check.worstSurface, std::abs(glm::dot(d, gradient * d) - 1.0));
      const glm::dvec3 expected = glm::normalize(gradient * d);
      for (int c : {cN, cNg}) {
        const glm::dvec3 got(px[c], px[c + 1], px[c + 2]);
        check.worstNormal = std::max(check.worstNormal, glm::length(got - expected));
      }
    }
  return check;
}

void expectGradientNormals(const glm::dmat3& A) {
  Scene scene = test::emptyScene(160, 160);
  const auto egg = addAnalyticSphere(scene);
  const Affine m{A, {0.2, -0.1, 0.3}};
  test::addInstance(scene, egg, m, 1);
  RenderSettings settings;
  settings.spp = 1;
  settings.aovs = kAovNormal | kAovGeometricNormal | kAovPosition | kAovInstance;
  Renderer renderer(scene, settings);
  const Image image = renderer.render(*ShadingRegistry::builtIn().find("world"));
  const Check check = checkEllipsoid(image, m, 0);
  EXPECT_GT(check.pixels, 2000);
  EXPECT_LT(check.worstSurface, 2e-5);  // the hit lies on the ellipsoid (float hit point)
  EXPECT_LT(check.worstNormal, 1e-5);   // measured <= 2e-6
}

TEST(EllipsoidNormal, AnisotropicEllipsoidHasTheGradientNormal) {
  expectGradientNormals(glm::dmat3(glm::scale(glm::dmat4(1.0), glm::dvec3(1.8, 0.6, 1.1))));
}

TEST(EllipsoidNormal, ShearedAndRotatedEllipsoidHasTheGradientNormal) {
  expectGradientNormals(test::shearMatrix() * 1.5);
}

TEST(EllipsoidNormal, MirroredEllipsoidKeepsTheOutwardGradient) {
  ASSERT_LT(glm::determinant(test::mirrorMatrix()), 0.0);
  expectGradientNormals(test::mirrorMatrix() * 1.4);
}

TEST(EllipsoidNormal, TheTangentMappedNormalIsNotTheGradient) {
  // The check can fail: A n_m (the classic bug) is not the gradient on a sheared ellipsoid.
  const glm::dmat3 A = test::shearMatrix();
  const glm::dvec3 q = glm::normalize(glm::dvec3(0.3, 0.8, -0.5));  // a point of the unit sphere
  const glm::dvec3 gradient = glm::transpose(glm::inverse(A)) * q;  // A^{-T} A^{-1} (A q)
  EXPECT_GT(glm::length(glm::normalize(A * q) - glm::normalize(gradient)), 0.1);
}

}  // namespace
}  // namespace covariant
