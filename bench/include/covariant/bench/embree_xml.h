#pragma once

// A scene in Embree's XML format, as the tutorials' `viewer -i scene.xml` reads it, so that bench
// can time Embree's own viewer on the scene it times covariant on.

#include <covariant/scenes/scene.h>
#include <ostream>

namespace covariant {

// One <Transform> per instance (its AffineSpace: the 3x4 matrix [A | t] row by row, in float as
// the records hold it) around the instance's prototype: a <TriangleMesh id="meshN"> where the
// prototype is first used, a <ref id="meshN"/> after that, so that `--instancing geometry` makes
// one Embree scene per prototype. Each prototype's material is an OBJ material of its albedo.
// Analytic spheres have no counterpart here: an std::invalid_argument names the instance.
void writeEmbreeXml(const Scene& scene, std::ostream& out);

}  // namespace covariant
