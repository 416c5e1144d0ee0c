#pragma once

// The scene format's "transform": one operation (translate, rotate, scale, shear, matrix) or a
// list of them composed left to right.

#include <covariant/geometry/affine.h>
#include <covariant/scenes/scene_loader.h>

#include <string>

#include "json_node.h"

namespace covariant {

// The "transform" member of `object`: the identity when it is omitted, T1 * T2 * ... * Tn for a
// list. Fails at the member when the result cannot be rendered (transform_check.h).
Affine parseOwnTransform(const JsonNode& object, const LoadLimits& limits);

// InputError at the "transform" member of `object` when `m`, its own transform composed with
// its enclosing groups', cannot be rendered.
void checkComposedTransform(const Affine& m, const LoadLimits& limits, const JsonNode& object);

}  // namespace covariant
