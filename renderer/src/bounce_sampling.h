#pragma once

// Directions drawn from a material's lobes (brdf_sampling.h), for the BRDF technique of direct
// light (light_sampler.h) and for the continuation of a path (path_tracer.h).

#include <covariant/geometry/normal.h>
#include <covariant/geometry/sampling_frame.h>
#include <covariant/renderer/shading_variant.h>

#include <glm/glm.hpp>

namespace covariant {

// A direction drawn from the material's lobes around the unit normal n, seen from the unit v
// (both in one Euclidean space): the specular lobe with probability pSpecular (Blinn-Phong half
// vectors, GGX visible normals), else the cosine lobe. Zero where the drawn lobe makes no
// direction (a half vector facing away from v, a view below the surface for GGX), as
// brdf_sampling.h's pdfs count it.
glm::vec3 brdfDirection(const PreparedMaterial& m, const SurfacePoint& point, const glm::vec3& n,
                        const glm::vec3& v, float pSpecular, const glm::vec2& u, float lobe);

// A path's continuation drawn in a Euclidean space (world for world, adjoint, tangent and
// flattened; modeling space for model-euclidean) around the variant's shading normal `normal`
// (not unit), seen along `toFrom` (towards SurfacePoint::from, in that space): the direction in
// that space (the caller maps it to world), its weight f cos / pdf and density from that space's
// cosines, and the margin to the lobe choice, the horizon and the frame's seam.
// `axes`: the world axes the sampling frame is built against (sampling_frame.h) as vectors of
// that space, the columns of samplingAxes() in world space.
BounceSample euclideanBounce(const ShadingContext& context, const SurfacePoint& point,
                             const Normal3f& normal, const glm::vec3& toFrom, const BounceRandom& u,
                             const glm::mat3& axes = samplingAxes<float>());

}  // namespace covariant
