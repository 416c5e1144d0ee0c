#include <covariant/renderer/instance_transforms.h>

#include <covariant/geometry/normal_matrix.h>
#include <covariant/scenes/scene.h>
#include <tbb/parallel_for.h>

namespace covariant {

InstanceTransforms makeInstanceTransforms(const Affine& worldFromObject) {
  const glm::dmat3& A = worldFromObject.A;
  const glm::dmat3 inverseA = glm::inverse(A);
  InstanceTransforms m;
  m.worldFromObject = glm::mat3(A);
  m.objectFromWorld = glm::mat3(inverseA);
  m.normalWorldFromObject = glm::mat3(inverseTranspose(A));
  m.translation = glm::vec3(worldFromObject.t);
  m.detSign = glm::determinant(A) < 0.0 ? -1.f : 1.f;
  m.transformClass = classify(A);
  return m;
}

std::vector<InstanceTransforms> makeInstanceTransforms(const Scene& scene) {
  std::vector<InstanceTransforms> result(scene.instances.size());
  tbb::parallel_for(std::size_t(0), result.size(), [&](std::size_t i) {
    result[i] = makeInstanceTransforms(scene.instances[i].worldFromObject);
  });
  return result;
}

}  // namespace covariant
