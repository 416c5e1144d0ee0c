#pragma once

#include <covariant/geometry/normal.h>
#include <covariant/renderer/environment_light.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/scenes/scene.h>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace covariant {

// Directional lights and the environment: no position, no falloff.
inline bool isAtInfinity(LightType type) {
  return type == LightType::kDirectional || type == LightType::kEnvironment;
}

// A light as the shading code sees it: world space, float, radiance = colour * intensity. The
// environment's direction and radiance change from sample to sample: LightVisibility holds them.
struct PreparedLight {
  LightType type = LightType::kDirectional;
  glm::vec3 toLight{0.f, 1.f, 0.f};  // directional: unit vector towards the light, -direction
  glm::vec3 position{0.f};           // point, spot
  glm::vec3 radiance{1.f};
  bool shadows = true;
  // Spot only: the unit world direction the light travels, and the cone's scale and offset
  // (punctual_light.h's spotCone).
  glm::vec3 spotAxis{0.f, -1.f, 0.f};
  float coneScale = 1.f;
  float coneOffset = 0.f;
};

struct PreparedMaterial {
  MaterialType type = MaterialType::kDiffuse;
  glm::vec3 albedo{0.8f};
  glm::vec3 specular{0.f};
  float shininess = 1.f;
  glm::vec3 emission{0.f};
  // --- pbr (brdf.h): albedo is the base colour; the point's texture values multiply these.
  float metallic = 1.f;
  float roughness = 1.f;
  bool unlit = false;
};

// Per render, shared by every variant: the traced scene with its per-instance transforms.
struct ShadingContext {
  const Scene* scene = nullptr;
  const std::vector<InstanceTransforms>* transforms = nullptr;
  std::vector<PreparedLight> lights;
  std::vector<PreparedMaterial> materials;
  // The scene's environment light (one at most), built from its image; null without one.
  std::shared_ptr<const EnvironmentLight> environment;
  glm::vec3 eye{0.f};
  glm::mat4 clipFromWorld{1.f};  // C V
  // Whether the scene has sampled lights (the environment, emitting meshes: docs/design.md
  // "Area lights"): the light loops, specialised on it, then add the environment's sample and
  // LightVisibility::emitterSamples(); without them they are the loop of punctual lights alone.
  bool sampledLights = false;
};

// `environment`: the scene's environment light if it is built already (the traces of one
// Renderer share it), else null and it is built here from the scene's light.
ShadingContext makeShadingContext(const Scene& scene,
                                  const std::vector<InstanceTransforms>& transforms,
                                  const glm::vec3& eye, const glm::mat4& clipFromWorld,
                                  std::shared_ptr<const EnvironmentLight> environment = nullptr);

// One hit of a path, in the object space Embree reports it in, plus the world hit point.
struct SurfacePoint {
  std::uint32_t instance = 0;
  std::uint32_t primitive = 0;  // triangle index in the prototype (baking keeps the order)
  glm::vec3 pWorld{0.f};
  // Where the ray that found the point started (the camera's eye for the camera's hit): the
  // variants take their view vector from it, so that a bounce is seen from the previous vertex.
  glm::vec3 from{0.f};
  // 0 for the camera's hit, k for the k-th bounce of a path (path_tracer.h): from depth 1 on,
  // shade() leaves out the emission of sampled lights, which next-event estimation counted.
  int depth = 0;
  glm::vec3 pObject{0.f};  // A^{-1} (p_w - t)
  Normal3f nObject;        // shading normal: interpolated vertex normal, or ngObject; not unit
  Normal3f ngObject;       // geometric normal, outward, not unit
  // The vertex colour times the albedo texture at the hit (1 without either): the albedo is the
  // material's times this, the same for every variant.
  glm::vec3 color{1.f};
  glm::vec3 emissive{1.f};  // the emission texture at the hit: it multiplies the emission
  // --- pbr: the metallic-roughness texture's B and G at the hit (1 without it), and the ambient
  // occlusion 1 + strength (R - 1) of the occlusion texture (1 without it).
  float metallic = 1.f;
  float roughness = 1.f;
  float occlusion = 1.f;

  // Normal mapping (docs/design.md, "Normal maps"): the interpolated tangent T_m (xyz, a vector
  // of object space, not unit) and its handedness w = +-1, zero where the material has no normal
  // map; and the unit tangent-space normal (x, y, z) its normal texture gives at the hit. Each
  // variant perturbs its own normal with them (normal_map.h).
  glm::vec4 tObject{0.f};
  glm::vec3 mapNormal{0.f, 0.f, 1.f};
  bool normalMapped() const { return tObject.w != 0.f; }
};

// The environment light's sample for the current camera sample, drawn once and shared by every
// variant: the unit world direction towards it, and what it delivers in the unit of
// PreparedLight::radiance, L / (pi pdf) (a directional light of that radiance, for this sample).
struct EnvironmentSample {
  glm::vec3 toLight{0.f, 1.f, 0.f};
  glm::vec3 radiance{0.f};
  // Its solid-angle pdf, for the power heuristic against the BRDF technique (whose rays that
  // miss see the environment, light_sampler.h); unweighted where that technique is off.
  float pdf = 0.f;
  bool weighted = false;
};

// A point of a sampled light that one of the two sampling techniques of a surface point drew:
// the light technique (a point of an emitting triangle, chosen by power, uniform by area) or the
// BRDF technique (a world direction drawn from the material's lobes, traced to the emitter it
// hits). World space, decided once and shared by every variant, which computes the direction,
// the cosines, the BRDF, both pdfs and the MIS weight in its own space (light_loop.h).
struct EmitterSample {
  enum class Technique : unsigned char { kLight, kBrdf };
  bool present = false;  // reaches the surface point unoccluded with radiance > 0
  Technique technique = Technique::kLight;
  // The world point on the emitter; for a light at infinity (the environment) the unit world
  // direction towards it.
  glm::dvec3 position{0.0};
  glm::vec3 normal{0.f};    // the emitter's unit world geometric normal there (finite only)
  glm::vec3 radiance{0.f};  // its emitted radiance (emission times the emission texture)
  // The light technique's density at this point: in area measure for an emitter (the selection
  // probability of its triangle over the triangle's world area), which each variant turns into
  // solid angle; in solid angle for a light at infinity.
  float lightPdf = 0.f;
  bool atInfinity = false;
  // False where this sample's technique is the only one (RenderSettings::lightTechniques): its
  // weight is then 1, not the power heuristic's.
  bool weighted = true;
};

// The two samples of one surface point, light technique first.
struct EmitterSamples {
  EmitterSample light;
  EmitterSample brdf;
};

// Whether light `k` reaches the surface point, and the point's samples of the sampled lights.
// Answered once per point from world-space rays and shared by every variant, so variants differ
// only in their arithmetic.
class LightVisibility {
 public:
  virtual ~LightVisibility() = default;
  virtual bool visible(std::size_t light) = 0;
  // Drawn and traced on first use; only asked for where ShadingContext::sampledLights.
  virtual const EmitterSamples& emitterSamples() = 0;
  const EnvironmentSample& environment() const { return environment_; }
  // The unit world vector towards a directional light or the environment (its sample).
  const glm::vec3& towardsInfinity(const PreparedLight& light) const {
    return light.type == LightType::kEnvironment ? environment_.toLight : light.toLight;
  }

 protected:
  EnvironmentSample environment_;
};

// The random numbers of one bounce of a path, from the pixel's Sobol sequence at the vertex's
// depth (sobol_sampler.h): the direction within the lobe, the lobe, and Russian roulette's.
struct BounceRandom {
  glm::dvec2 direction{0.0};
  double lobe = 0.0;
  double survive = 0.0;
};

// A variant's continuation of a path from a surface point, drawn in its own space.
struct BounceSample {
  bool present = false;       // false: the path ends here (no lobe, below the horizon)
  glm::dvec3 direction{0.0};  // the unit WORLD direction of the next ray
  glm::vec3 weight{0.f};      // f cos / pdf, computed in the variant's own space
  float pdf = 0.f;            // solid-angle density of the direction
  // How close the sample came to a decision boundary (lobe choice |lobe - pSpecular|, the
  // sampling frame's seam, the horizon): validate counts a fork below its tolerance as a tie.
  double margin = std::numeric_limits<double>::infinity();
};

// One way of computing the same lighting. Built per render from the ShadingContext, so it can
// precompute per-instance data (the metric, Q = C V M ...) in its constructor.
class ShadingVariant {
 public:
  virtual ~ShadingVariant() = default;
  // The point's emission and direct light (next-event estimation, docs/design.md).
  virtual glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const = 0;
  // The direction a path goes on in from the point, drawn from the material's lobes in the
  // variant's own space with the numbers `u` (path_tracer.h).
  virtual BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const = 0;
};

enum class Agreement {
  kAlways,          // equals `world` for every transform
  kSimilarityOnly,  // equals `world` only when every instance is a similarity
};

// A registry entry (shading_registry.h): what the variant is, for help, `validate` and its report.
struct ShadingVariantInfo {
  std::string name;
  std::string description;                   // one line
  std::vector<int> equations;                // the derivation's equations it implements, by number
  Agreement agreement = Agreement::kAlways;  // its expected relation to `world`
  bool tracesFlattenedScene = false;         // renders the baked scene instead of the instanced one
  std::function<std::unique_ptr<ShadingVariant>(const ShadingContext&)> create;
};

// The entry of a variant class constructible from a ShadingContext.
template <class Variant>
ShadingVariantInfo makeShadingVariantInfo(std::string name, std::string description,
                                          std::vector<int> equations, Agreement agreement) {
  return {std::move(name),
          std::move(description),
          std::move(equations),
          agreement,
          false,
          [](const ShadingContext& context) { return std::make_unique<Variant>(context); }};
}

// "eq. 9, 14": the equations of `info`, for messages and reports.
std::string equationList(const ShadingVariantInfo& info);

// What equation `number` of the derivation states, written out ("normals map by the inverse
// transpose: n_w = A⁻ᵀ n_m", UTF-8), as the table of docs/design.md states it; empty for a
// number the table does not have.
std::string_view equationFormula(int number);

// "always" or "similarities only".
std::string_view toString(Agreement agreement);

}  // namespace covariant
