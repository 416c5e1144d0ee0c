#pragma once

#include <covariant/geometry/transform_class.h>
#include <covariant/scenes/scene.h>
#include <cstddef>
#include <string>

namespace covariant {

// What `covariant info` prints: sizes, and how the instance matrices are distributed.
struct SceneInfo {
  std::size_t prototypes = 0;
  std::size_t instances = 0;
  std::size_t trianglesUnique = 0;
  std::size_t trianglesInstanced = 0;
  std::size_t rigid = 0, similarity = 0, anisotropic = 0;  // partition the instances
  std::size_t mirror = 0;                                  // det A < 0, any of the above
  std::size_t skippedDegenerate = 0;
  double worstConditionNumber = 1.0;
  std::size_t worstConditionInstance = 0;
  bool allSimilarity() const { return anisotropic == 0; }
};

SceneInfo describeScene(const Scene& scene);

// One row of `covariant info --instances`: what the instance's matrix does.
struct InstanceInfo {
  std::string mesh;  // its prototype's name
  TransformClass transform;
  double determinant = 1.0;
  double conditionNumber = 1.0;
};

InstanceInfo describeInstanceTransform(const Scene& scene, std::size_t instance);

}  // namespace covariant
