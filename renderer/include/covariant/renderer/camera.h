#pragma once

#include <covariant/renderer/embree_scene.h>
#include <covariant/scenes/scene.h>
#include <glm/glm.hpp>

namespace covariant {

// The pinhole of docs/scene-format.md: f = normalize(look_at - eye), r = normalize(f x up), u = r x
// f; pixel (i, j) with offset (sx, sy) looks along f + (2(i+sx)/W - 1) tan(fov/2) (W/H) r + (1 -
// 2(j+sy)/H) tan(fov/2) u.
class PinholeCamera {
 public:
  PinholeCamera(const Camera& camera, int width, int height);

  Ray generateRay(int i, int j, double sx, double sy) const;
  glm::dvec3 directionThrough(int i, int j, double sx, double sy) const;

  const glm::dvec3& eye() const { return eye_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // V: world to viewing space (eye at the origin, looking down -z, right-handed).
  glm::dmat4 viewFromWorld() const;
  // C: viewing to clipping space, an OpenGL-style perspective with the camera's fov and aspect.
  glm::dmat4 clipFromView(double zNear = 0.01, double zFar = 1000.0) const;

 private:
  glm::dvec3 eye_, forward_, right_, up_;
  double tanHalfFov_ = 0.0;
  double aspect_ = 1.0;
  double fovY_ = 0.0;
  int width_ = 0, height_ = 0;
};

}  // namespace covariant
