#include <covariant/scenes/instance_record.h>

#include <covariant/geometry/normal_matrix.h>
#include <covariant/geometry/transform_class.h>

namespace covariant {

InstanceRecord makeInstanceRecord(const Affine& worldFromObject) {
  InstanceRecord m;
  m.objectFromWorld = glm::mat3(objectFromWorldOf(worldFromObject.A, classify(worldFromObject.A)));
  m.translation = glm::vec3(worldFromObject.t);
  return m;
}

}  // namespace covariant
