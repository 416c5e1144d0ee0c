#include <covariant/scenes/instance_record.h>

namespace covariant {

InstanceRecord makeInstanceRecord(std::uint32_t prototype, std::uint32_t material,
                                  const Affine& worldFromObject) {
  InstanceRecord m;
  m.worldFromObject = glm::mat3(worldFromObject.A);
  m.objectFromWorld = glm::mat3(glm::inverse(worldFromObject.A));
  m.translation = glm::vec3(worldFromObject.t);
  m.prototype = prototype;
  m.material = material;
  m.transformClass = classify(worldFromObject.A);
  return m;
}

}  // namespace covariant
