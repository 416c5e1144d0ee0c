#include <covariant/renderer/instance_transforms.h>

#include <covariant/scenes/scene.h>
#include <tbb/parallel_for.h>

namespace covariant {

std::vector<InstanceRecord> makeInstanceTransforms(const Scene& scene) {
  std::vector<InstanceRecord> result(scene.instances.size());
  tbb::parallel_for(std::size_t(0), result.size(), [&](std::size_t i) {
    result[i] = makeInstanceRecord(scene.instances[i].worldFromObject);
  });
  return result;
}

}  // namespace covariant
