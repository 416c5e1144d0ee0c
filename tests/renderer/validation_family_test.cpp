// `validate` on the family of ill-conditioned scenes users build: phong-glazed boards (a cube
// rotated, scaled thin and rotated again), sheared boxes and smooth ellipsoids, condition numbers
// 10 to 10^7 (the loader's limit), shininess 10 to 500, one directional, one point and one ambient
// light. The default tolerance is derived per scene (validation.h); every variant expected equal
// must pass at it up to condition number 10^3, no scene may fail up to 10^7, and the naive
// `model-euclidean` must stay 100x over it on every anisotropic scene, so that the tolerance
// cannot hide a real error.

#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/transform_class.h>
#include <covariant/renderer/validation.h>

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "test_scenes.h"

namespace covariant {
namespace {

#ifdef COVARIANT_SANITIZE
constexpr int kWidth = 80, kHeight = 60;  // the sanitizer build is ~20x slower
#else
constexpr int kWidth = 160, kHeight = 120;
#endif

enum class Shape { kBoard, kEllipsoid, kShear };

struct FamilyScene {
  Shape shape;
  double condition;  // the condition number asked for; the instance's is checked against it
  double shininess;
  bool mirror = false;
  bool edgeOn = false;  // the largest face seen edge-on (its normal across the view) instead
};

const char* nameOf(Shape shape) {
  return shape == Shape::kBoard ? "board" : shape == Shape::kEllipsoid ? "ellipsoid" : "shear";
}

std::string label(const FamilyScene& f) {
  char text[96];
  std::snprintf(text, sizeof text, "%s%s%s cond %.0e shininess %.0f", nameOf(f.shape),
                f.mirror ? " (mirrored)" : "", f.edgeOn ? " (edge-on)" : "", f.condition,
                f.shininess);
  return text;
}

// A fixed rotation per scene and slot: the family is the same on every run and platform (no
// library random distribution, whose output is implementation-defined).
glm::dmat3 fixedRotation(int index, int slot) {
  const double k = index * 2.0 + slot;
  const glm::dvec3 axis(std::cos(1.7 * k), 1.0 + std::sin(0.9 * k), std::cos(2.3 * k + 0.4));
  const double degrees = 20.0 + std::fmod(37.0 * k, 140.0);
  return rotation(glm::normalize(axis), degrees).A;
}

// x += k y with k = sqrt(c) - 1/sqrt(c) has the singular values sqrt(c) and 1/sqrt(c) (det 1), so
// the condition number is exactly c; z is stretched by 0.6 sqrt(c) (between the two, so c stays)
// and the whole scaled by 1.5/sqrt(c): a sheared board about 3 x 1.8, 3/c thick.
glm::dmat3 shearOfCondition(double c) {
  glm::dmat3 shear(1.0);
  shear[1][0] = std::sqrt(c) - 1.0 / std::sqrt(c);
  shear[2][2] = 0.6 * std::sqrt(c);
  return shear * (1.5 / std::sqrt(c));
}

// The rotation taking the unit vector `from` to the unit vector `to`.
glm::dmat3 aligning(const glm::dvec3& from, const glm::dvec3& to) {
  const glm::dvec3 axis = glm::cross(from, to);
  if (glm::length(axis) < 1e-12) return glm::dmat3(glm::dot(from, to) > 0.0 ? 1.0 : -1.0);
  const double degrees = glm::degrees(std::acos(std::clamp(glm::dot(from, to), -1.0, 1.0)));
  return rotation(axis, degrees).A;
}

// Scale (or shear) between two rotations. The second one turns the largest face (the
// ellipsoid's flat side) to face the half vector of the directional light and the eye at the
// object's centre, and then about that vector by a fixed angle: every scene has a highlight.
// Edge-on, the face is turned across the view instead, lit, 5 degrees from edge-on: the rim,
// where the normal map is worst conditioned, fills the picture.
glm::dmat3 linearPart(const FamilyScene& f, int index, const glm::dvec3& toLight,
                      const glm::dvec3& toEye) {
  const glm::dvec3 half = glm::normalize(toLight + toEye);
  glm::dmat3 middle;
  if (f.shape == Shape::kShear)
    middle = shearOfCondition(f.condition);
  else  // thinnest axis 1.6 / c, the others 1.6 and 1.0: condition number c
    middle = glm::dmat3(glm::dvec3(1.6, 0.0, 0.0), glm::dvec3(0.0, 1.6 / f.condition, 0.0),
                        glm::dvec3(0.0, 0.0, 1.0));
  if (f.mirror) middle[0] = -middle[0];
  const glm::dmat3 first = middle * fixedRotation(index, 0);
  glm::dvec3 face(0.0, 1.0, 0.0);  // the ellipsoid's flat side
  if (f.shape != Shape::kEllipsoid) {
    // The cube face of largest world area: the longest column of cof(A) (eq. 10).
    const glm::dmat3 cof = orientedCofactor(first);
    for (int j = 0; j < 3; ++j)
      if (glm::length(cof[j]) >= glm::length(cof[0]) && glm::length(cof[j]) >= glm::length(cof[1]))
        face = glm::normalize(cof[j]);
  }
  // Edge-on: the face turned to the light as far as it can while 5 degrees off edge-on to the eye.
  const glm::dvec3 across = glm::normalize(toLight - glm::dot(toLight, toEye) * toEye);
  const glm::dvec3 target =
      f.edgeOn ? glm::normalize(across + std::tan(glm::radians(5.0)) * toEye) : half;
  return rotation(target, 25.0 * index).A * aligning(face, target) * first;
}

Scene familyScene(const FamilyScene& f, int index) {
  Scene scene = test::emptyScene(kWidth, kHeight);
  scene.camera.eye = {0.0, 2.5, -5.0};
  scene.materials[1].shininess = f.shininess;
  const auto mesh = f.shape == Shape::kEllipsoid
                        ? test::addPrototype(scene, "sphere", makeSphere(48, 24))
                        : test::addPrototype(scene, "cube", makeCube());
  const glm::dvec3 centre(0.0, 0.2, 0.0);
  const glm::dvec3 toLight = glm::normalize(-scene.lights[0].direction);
  const glm::dvec3 toEye = glm::normalize(scene.camera.eye - centre);
  test::addInstance(scene, mesh, Affine{linearPart(f, index, toLight, toEye), centre}, 1);
  return scene;
}

// The 45 scenes of the family (boards and ellipsoids at seven condition numbers and three
// shininesses, shears at three), then condition numbers up to the loader's limit and mirrors.
std::vector<FamilyScene> family() {
  std::vector<FamilyScene> scenes;
  for (const Shape shape : {Shape::kBoard, Shape::kEllipsoid})
    for (const double c : {10.0, 40.0, 100.0, 1e3, 1e4, 1e5, 1e6})
      for (const double s : {10.0, 50.0, 500.0}) scenes.push_back({shape, c, s});
  for (const double c : {10.0, 1e3, 1e6}) scenes.push_back({Shape::kShear, c, 50.0});
  // Condition number 1e7, the loader's limit: beyond it (seen at 9.9e7) float's rounding of A is
  // of the order of sigma_min, Embree's float inverse of the instance matrix overflows and its
  // ray-validity assertion stops the program, so the loader refuses such matrices.
  for (const Shape shape : {Shape::kBoard, Shape::kEllipsoid, Shape::kShear})
    scenes.push_back({shape, 1e7, 500.0});
  for (const Shape shape : {Shape::kBoard, Shape::kEllipsoid, Shape::kShear})
    for (const double c : {40.0, 1e3}) scenes.push_back({shape, c, 100.0, true});
  for (const Shape shape : {Shape::kBoard, Shape::kEllipsoid})
    for (const double c : {1e2, 1e4, 1e6}) scenes.push_back({shape, c, 50.0, false, true});
  return scenes;
}

struct Worst {
  int failing = 0;
  double maxAbsError = 0.0;
  double overTolerance = 0.0;  // max_abs_error / tolerance
};

TEST(ValidationFamily, EveryVariantExpectedEqualPassesAndTheNaiveOneStaysFarOver) {
  const std::vector<FamilyScene> scenes = family();
  const ShadingRegistry& registry = ShadingRegistry::builtIn();
  std::map<std::string, Worst> worst;
  double lowestNaiveRatio = INFINITY;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const FamilyScene& f = scenes[i];
    SCOPED_TRACE(label(f));
    const Scene scene = familyScene(f, static_cast<int>(i));
    const double condition = conditionNumber(scene.instances[0].worldFromObject.A);
    ASSERT_NEAR(condition / f.condition, 1.0, 1e-6);
    const ValidationReport report = validateShading(scene, registry, {});
    std::string errors;
    for (const VariantComparison& c : report.variants) {
      char text[48];
      std::snprintf(text, sizeof text, " %s %.2e", c.name.c_str(), c.maxAbsError);
      errors += text;
    }
    std::printf("%s: tolerance %.3g = %s;%s\n", label(f).c_str(), report.tolerance,
                report.toleranceBasis.c_str(), errors.c_str());
    EXPECT_TRUE(report.pass) << validationTable(report);
    for (const VariantComparison& c : report.variants) {
      if (c.expectedEqual) {
        EXPECT_EQ(c.status, VariantStatus::kPass) << c.name;
      }
      Worst& w = worst[c.name];
      w.failing += c.status == VariantStatus::kFail;
      w.maxAbsError = std::max(w.maxAbsError, c.maxAbsError);
      w.overTolerance = std::max(w.overTolerance, c.maxAbsError / report.tolerance);
      if (c.name != "model-euclidean") continue;
      EXPECT_FALSE(c.expectedEqual);
      EXPECT_GE(c.maxAbsError, 100.0 * report.tolerance) << validationTable(report);
      lowestNaiveRatio = std::min(lowestNaiveRatio, c.maxAbsError / report.tolerance);
    }
  }
  std::printf("%zu scenes; variant, scenes failing, worst max_abs_error, worst error/tolerance:\n",
              scenes.size());
  for (const auto& [name, w] : worst)
    std::printf("  %-16s %3d  %.3e  %.3g\n", name.c_str(), w.failing, w.maxAbsError,
                w.overTolerance);
  std::printf("model-euclidean: at least %.3g x the tolerance\n", lowestNaiveRatio);
}

}  // namespace
}  // namespace covariant
