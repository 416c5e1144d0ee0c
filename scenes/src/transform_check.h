#pragma once

#include <covariant/geometry/affine.h>
#include <covariant/scenes/scene_loader.h>

#include <string>

namespace covariant {

// Why an instance matrix cannot be rendered (non-finite, singular, nearly singular beyond
// limits.maxConditionNumber, or scaled/translated beyond what single precision in Embree
// keeps), or an empty string if it can. `what` names the matrix at the start of the message.
// Shared by the scene-file and glTF loaders so that both accept the same matrices.
std::string transformProblem(const Affine& m, const LoadLimits& limits, const std::string& what);

}  // namespace covariant
