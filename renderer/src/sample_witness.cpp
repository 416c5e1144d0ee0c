#include <covariant/renderer/sample_witness.h>

#include <covariant/renderer/light_loop.h>

#include <cmath>
#include <stdexcept>

namespace covariant {

namespace {

class SampleWitness final : public ShadingVariant {
 public:
  explicit SampleWitness(const ShadingContext& context) : context_(context) {}

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    const InstanceTransforms& m = (*context_.transforms)[point.instance];
    const glm::vec3 n = normalWorldFromObject(m, point.nObject);
    unsigned lit = 0;
    for (std::size_t k = 0; k < context_.lights.size(); ++k) {
      const PreparedLight& light = context_.lights[k];
      if (light.type == LightType::kAmbient) continue;
      glm::vec3 l;
      float distanceSquared;
      worldLightDirection(light, point.pWorld, l, distanceSquared);
      if (glm::dot(n, l) > 0.f && visibility.visible(k)) lit += 1u << (k % 8);
    }
    const glm::vec3 ng = normalWorldFromObject(m, point.ngObject);
    const float incidence = std::abs(glm::dot(ng, glm::normalize(context_.eye - point.pWorld)));
    const unsigned surface = point.instance % 1024u + 1u + 1024u * (point.primitive % 4096u);
    return {float(surface), float(lit), incidence < kGrazingCosine ? 1.f : 0.f};
  }

 private:
  const ShadingContext& context_;
};

}  // namespace

ShadingVariantInfo sampleWitness(bool tracesFlattenedScene) {
  ShadingVariantInfo info = makeShadingVariantInfo<SampleWitness>(
      tracesFlattenedScene ? "(witness, baked scene)" : "(witness)",
      "which surface and which lights each sample sees, for the tie rule", {}, Agreement::kAlways);
  info.tracesFlattenedScene = tracesFlattenedScene;
  return info;
}

std::vector<std::uint8_t> geometricTies(const Image& witnessA, const Image& witnessB) {
  if (witnessA.width != witnessB.width || witnessA.height != witnessB.height ||
      witnessA.channelCount() != witnessB.channelCount())
    throw std::invalid_argument("geometricTies: witness images of different shapes");
  const std::size_t pixels = static_cast<std::size_t>(witnessA.width) * witnessA.height;
  const std::size_t channels = witnessA.channelCount();
  std::vector<std::uint8_t> ties(pixels, 0);
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* a = &witnessA.pixels[p * channels];
    const float* b = &witnessB.pixels[p * channels];
    ties[p] = a[0] != b[0] || a[1] != b[1] || a[2] > 0.f || b[2] > 0.f;
  }
  return ties;
}

}  // namespace covariant
