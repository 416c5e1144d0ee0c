#include <covariant/renderer/scene_info.h>

#include <covariant/geometry/transform_class.h>

namespace covariant {

SceneInfo describeScene(const Scene& scene) {
  SceneInfo info;
  info.prototypes = scene.prototypes.size();
  info.instances = scene.instances.size();
  info.trianglesUnique = scene.trianglesUnique();
  info.trianglesInstanced = scene.trianglesInstanced();
  for (const Prototype& prototype : scene.prototypes)
    info.skippedDegenerate += prototype.skippedDegenerate;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const glm::dmat3& A = scene.instances[i].worldFromObject.A;
    const TransformClass c = classify(A);
    switch (c.metric) {
      case MetricClass::kRigid:
        ++info.rigid;
        break;
      case MetricClass::kSimilarity:
        ++info.similarity;
        break;
      case MetricClass::kAnisotropic:
        ++info.anisotropic;
        break;
    }
    if (c.mirror) ++info.mirror;
    const double condition = conditionNumber(A);
    if (condition > info.worstConditionNumber) {
      info.worstConditionNumber = condition;
      info.worstConditionInstance = i;
    }
  }
  return info;
}

InstanceInfo describeInstanceTransform(const Scene& scene, std::size_t instance) {
  const Instance& in = scene.instances[instance];
  InstanceInfo info;
  info.mesh = scene.prototypes[in.prototype].name;
  info.transform = classify(in.worldFromObject.A);
  info.determinant = glm::determinant(in.worldFromObject.A);
  info.conditionNumber = conditionNumber(in.worldFromObject.A);
  return info;
}

}  // namespace covariant
