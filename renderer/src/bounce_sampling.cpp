#include "bounce_sampling.h"

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/geometry/shading_math.h>

#include "space_bounce.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace covariant {

glm::vec3 brdfDirection(const PreparedMaterial& m, const SurfacePoint& point, const glm::vec3& n,
                        const glm::vec3& v, float pSpecular, const glm::vec2& u, float lobe) {
  const SamplingFrame<glm::vec3> axes = worldSamplingFrame(n);
  const glm::vec3 vLocal = toEuclideanSamplingFrame(axes, v);
  return fromSamplingFrame(axes, localBrdfDirection(m, point, vLocal, pSpecular, u, lobe));
}

BounceSample euclideanBounce(const ShadingContext& context, const SurfacePoint& point,
                             const Normal3f& normal, const glm::vec3& toFrom, const BounceRandom& u,
                             const glm::mat3& worldAxes) {
  const EuclideanFrame<float> frame(normal, toFrom);
  const SamplingFrame<glm::vec3> axes =
      euclideanSamplingFrame(worldAxes, normalize(normal).asVector());
  const glm::vec3 vLocal = toEuclideanSamplingFrame(axes, glm::normalize(toFrom));
  return bounceInSpace(context, point, frame, vLocal, axes.seam, u,
                       [&](const glm::vec3& local, glm::vec3& l, glm::dvec3& direction) {
                         l = glm::normalize(fromSamplingFrame(axes, local));
                         direction = glm::dvec3(l);
                       });
}

}  // namespace covariant
