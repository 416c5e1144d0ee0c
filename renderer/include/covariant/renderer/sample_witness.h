#pragma once

#include <covariant/renderer/image.h>
#include <covariant/renderer/shading_variant.h>

#include <cstdint>
#include <vector>

namespace covariant {

// Below this |cos| between the geometric normal and the view ray a hit counts as grazing. A
// float-rounding change of the triangle moves a hit along the surface by the change over the
// cosine: at 0.05 (within 2.9 degrees of grazing) that is a 20-fold amplification, and on the
// scenes in scenes/ every flattened-vs-instanced difference above 2e-5 came from hits below it.
inline constexpr float kGrazingCosine = 0.05f;

// A pseudo shading variant that records what each sample saw instead of shading it, per sample:
//   R = (instance mod 1024) + 1 + 1024 (triangle index mod 4096)  (baking keeps triangle order)
//   G = the sum of 2^(k mod 8) over the lights k that the surface faces (world cosine > 0, the
//       test every variant makes before asking for a shadow ray) and that its shadow ray reaches
//   B = 1 for a grazing hit (kGrazingCosine), else 0.
// Misses add nothing. A pixel holds the mean over its samples, formed in the same order in every
// trace, so R and G of two traces are bit-identical when every sample hit the same triangle of
// the same instance and saw the same lights, and (barring an exact cancellation) differ
// otherwise. It asks only for the shadow rays `world` asks for, so it traces nothing extra.
ShadingVariantInfo sampleWitness(bool tracesFlattenedScene);

// The pixels two traces of the same samples cannot be expected to agree on (1), from their
// witness images: a sample hit another triangle or instance, or saw another set of lights, or
// hit at a grazing angle in either trace. These are ties decided by float rounding of the
// geometry, not shading results.
std::vector<std::uint8_t> geometricTies(const Image& witnessA, const Image& witnessB);

}  // namespace covariant
