#include <covariant/renderer/camera.h>

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace covariant {

PinholeCamera::PinholeCamera(const Camera& camera, int width, int height)
    : eye_(camera.eye), width_(width), height_(height) {
  const CameraFrame frame = cameraFrame(camera);
  forward_ = frame.forward;
  right_ = frame.right;
  up_ = frame.up;
  fovY_ = camera.fovYDeg * glm::pi<double>() / 180.0;
  tanHalfFov_ = std::tan(fovY_ / 2.0);
  aspect_ = double(width) / double(height);
}

glm::dvec3 PinholeCamera::directionThrough(int i, int j, double sx, double sy) const {
  const double x = (2.0 * (i + sx) / width_ - 1.0) * tanHalfFov_ * aspect_;
  const double y = (1.0 - 2.0 * (j + sy) / height_) * tanHalfFov_;
  return glm::normalize(forward_ + x * right_ + y * up_);
}

Ray PinholeCamera::generateRay(int i, int j, double sx, double sy) const {
  Ray ray;
  ray.origin = glm::vec3(eye_);
  ray.direction = glm::vec3(directionThrough(i, j, sx, sy));
  return ray;
}

glm::dmat4 PinholeCamera::viewFromWorld() const {
  return glm::lookAtRH(eye_, eye_ + forward_, up_);
}

glm::dmat4 PinholeCamera::clipFromView(double zNear, double zFar) const {
  return glm::perspectiveRH_NO(fovY_, aspect_, zNear, zFar);
}

}  // namespace covariant
