#include <covariant/geometry/punctual_light.h>
#include <covariant/renderer/shading_variant.h>

namespace covariant {

ShadingContext makeShadingContext(const Scene& scene,
                                  const std::vector<InstanceTransforms>& transforms,
                                  const glm::vec3& eye, const glm::mat4& clipFromWorld,
                                  std::shared_ptr<const EnvironmentLight> environment) {
  ShadingContext context;
  context.scene = &scene;
  context.transforms = &transforms;
  context.eye = eye;
  context.clipFromWorld = clipFromWorld;
  for (const Light& light : scene.lights) {
    PreparedLight prepared;
    prepared.type = light.type;
    // A directional light's `direction` is where the light travels; shading wants the way back.
    if (light.type == LightType::kDirectional)
      prepared.toLight = glm::vec3(-glm::normalize(light.direction));
    if (light.type == LightType::kEnvironment) {
      context.environment =
          environment ? std::move(environment) : std::make_shared<const EnvironmentLight>(light);
      context.sampledLights = true;
    }
    prepared.position = glm::vec3(light.position);
    prepared.radiance = glm::vec3(light.color * light.intensity);
    prepared.shadows = light.shadows;
    if (light.type == LightType::kSpot) {
      prepared.spotAxis = glm::vec3(glm::normalize(light.direction));
      const SpotCone cone = spotCone(light.innerCone, light.outerCone);
      prepared.coneScale = static_cast<float>(cone.scale);
      prepared.coneOffset = static_cast<float>(cone.offset);
    }
    context.lights.push_back(prepared);
  }
  for (const Material& material : scene.materials) {
    PreparedMaterial prepared;
    prepared.type = material.type;
    prepared.albedo = glm::vec3(material.albedo);
    prepared.specular = glm::vec3(material.specular);
    prepared.shininess = static_cast<float>(material.shininess);
    prepared.emission = glm::vec3(material.emission);
    prepared.metallic = static_cast<float>(material.metallic);
    prepared.roughness = static_cast<float>(material.roughness);
    prepared.unlit = material.unlit;
    context.materials.push_back(prepared);
  }
  return context;
}

}  // namespace covariant
