#include <covariant/scenes/instance_record.h>

#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/transform_class.h>

namespace covariant {

InstanceRecord makeInstanceRecord(std::uint32_t prototype, std::uint32_t material,
                                  const Affine& worldFromObject) {
  InstanceRecord m;
  m.worldFromObject = glm::mat3(worldFromObject.A);
  m.objectFromWorld = glm::mat3(objectFromWorldOf(worldFromObject.A, classify(worldFromObject.A)));
  m.translation = glm::vec3(worldFromObject.t);
  m.prototype = prototype;
  m.material = material;
  return m;
}

}  // namespace covariant
