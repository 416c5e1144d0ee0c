#pragma once

#include <covariant/scenes/instance_record.h>
#include <vector>

namespace covariant {

struct Scene;

// What the per-hit code reads for an instance: its compact record (instance_record.h), computed
// once at build time in double precision and stored in float, so that no hit inverts a matrix.
// Shading variants that need more (the metric G = A^T A, say) derive it in their own setup.
using InstanceTransforms = InstanceRecord;

// One record per leaf instance of the scene, in the scene's order.
std::vector<InstanceRecord> makeInstanceTransforms(const Scene& scene);

}  // namespace covariant
