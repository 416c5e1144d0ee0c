#pragma once

// validate --integrator path's measure of the reference's own sensitivity (docs/design.md, "The
// sensitivity of a path"): the reference variant with every continuation direction turned by a
// fixed small angle about a direction drawn from the bounce's random numbers, its weight and pdf
// kept (a rounding-sized change of the path, not another estimator). Validation only.

#include <covariant/renderer/shading_variant.h>

namespace covariant {

// `inner` with every bounce direction rotated by `angle` radians; `stream` picks one of
// independent, deterministic perturbations (the same for any thread count, tile or rank).
ShadingVariantInfo perturbedVariantInfo(const ShadingVariantInfo& inner, double angle,
                                        std::uint64_t stream);

// `direction` (unit) turned by `angle` towards the perpendicular at `turn` (in [0, 1), a full turn)
// of an orthonormal pair around it.
glm::dvec3 rotatedDirection(const glm::dvec3& direction, double angle, double turn);

}  // namespace covariant
