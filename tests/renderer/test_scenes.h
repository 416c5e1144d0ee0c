#pragma once

// Scenes built in code for renderer tests: no JSON, so each test states its matrices exactly.

#include <covariant/geometry/shapes.h>
#include <covariant/scenes/scene.h>

#include <glm/gtc/matrix_transform.hpp>

namespace covariant::test {

inline Scene emptyScene(int width = 96, int height = 96) {
  Scene scene;
  scene.camera.eye = {0.0, 1.5, -7.0};
  scene.camera.lookAt = {0.0, 0.0, 0.0};
  scene.camera.fovYDeg = 45.0;
  scene.camera.width = width;
  scene.camera.height = height;
  Light key;
  key.type = LightType::kDirectional;
  key.direction = {-1.0, -2.0, 1.5};
  Light fill;
  fill.type = LightType::kPoint;
  fill.position = {3.0, 4.0, -4.0};
  fill.intensity = 15.0;
  Light ambient;
  ambient.type = LightType::kAmbient;
  ambient.intensity = 0.05;
  scene.lights = {key, fill, ambient};
  Material clay;
  clay.name = "clay";
  clay.albedo = {0.8, 0.6, 0.5};
  Material glaze;
  glaze.name = "glaze";
  glaze.type = MaterialType::kPhong;
  glaze.albedo = {0.2, 0.3, 0.8};
  glaze.specular = {0.5, 0.5, 0.5};
  glaze.shininess = 40.0;
  scene.materials = {clay, glaze};
  return scene;
}

// The square [-1, 1]^2 at z = 0 facing -z (the cameras here look along +z), uv (0, 0) at its top
// left (x = -1, y = 1), as glTF's images: u along +x, v along -y.
inline TriangleMesh texturedQuad() {
  TriangleMesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.texcoords[0] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  quad.triangles = {{0, 2, 1}, {0, 3, 2}};
  return quad;
}

inline std::uint32_t addPrototype(Scene& scene, std::string name, TriangleMesh mesh) {
  Prototype prototype;
  prototype.name = std::move(name);
  prototype.mesh = std::move(mesh);
  scene.prototypes.push_back(std::move(prototype));
  return static_cast<std::uint32_t>(scene.prototypes.size() - 1);
}

inline void addInstance(Scene& scene, std::uint32_t prototype, const Affine& m,
                        std::uint32_t material = 0) {
  Instance instance;
  instance.prototype = prototype;
  instance.material = material;
  instance.worldFromObject = m;
  if (scene.instanceSources.empty()) scene.instanceSources = {{"/instances", "/", ""}};
  instance.element = static_cast<std::uint32_t>(scene.instances.size());
  scene.instances.push_back(instance);
}

inline Affine affineFrom(const glm::dmat3& A, const glm::dvec3& t) {
  return Affine{A, t};
}

// The transform classes every renderer test goes through.
inline glm::dmat3 shearMatrix() {
  glm::dmat3 A(1.0);
  A[1][0] = 0.8;   // x += 0.8 y
  A[2][1] = -0.4;  // y -= 0.4 z
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), 0.6, glm::dvec3(0.3, 1.0, 0.2))) * A *
         glm::dmat3(glm::scale(glm::dmat4(1.0), glm::dvec3(1.2, 0.6, 0.9)));
}

inline glm::dmat3 mirrorMatrix() {
  return glm::dmat3(glm::rotate(glm::dmat4(1.0), -0.5, glm::dvec3(0.0, 1.0, 0.3))) *
         glm::dmat3(glm::scale(glm::dmat4(1.0), glm::dvec3(-1.1, 0.7, 1.3)));
}

}  // namespace covariant::test
