#include "bounce_sampling.h"

#include <covariant/geometry/brdf_sampling.h>
#include <covariant/geometry/shading_math.h>

#include "light_loop.h"
#include "lighting.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace covariant {

glm::vec3 brdfDirection(const PreparedMaterial& m, const SurfacePoint& point, const glm::vec3& n,
                        const glm::vec3& v, float pSpecular, const glm::vec2& u, float lobe) {
  if (!(lobe < pSpecular)) return fromLocal(n, cosineHemisphereDirection(u));
  glm::vec3 t, b;
  orthonormalBasis(n, t, b);
  const glm::vec3 vLocal(glm::dot(v, t), glm::dot(v, b), glm::dot(v, n));
  if (!(vLocal.z > 0.f)) return glm::vec3(0.f);
  const glm::vec3 h = m.type == MaterialType::kPbr
                          ? ggxVisibleNormal(metallicRoughnessAt(m, point).alpha, vLocal, u)
                          : blinnPhongHalfVector(m.shininess, u);
  if (!(glm::dot(vLocal, h) > 0.f)) return glm::vec3(0.f);
  return fromLocal(n, reflectAbout(vLocal, h));
}

namespace {

// pi f cos towards the unit l and the mixture's density there, from the frame's cosines, as
// the light loop evaluates the BRDF technique (light_loop.h).
glm::vec3 reflectedTowards(const PreparedMaterial& m, const SurfacePoint& point,
                           const EuclideanFrame<float>& frame, const glm::vec3& l, float pSpecular,
                           float cosNL, float& pdf) {
  if (m.type != MaterialType::kPbr) {
    float cosNH;
    pdf = phongTechniquePdf(frame, l, m, pSpecular, cosNL, cosNH);
    return reflectance(m, cosNL, cosNH);
  }
  const MetallicRoughness<float> brdf = metallicRoughnessAt(m, point);
  const float cosNV = frame.viewCosine();
  float cosNH, cosVH;
  frame.halfCosines(l, cosNH, cosVH);
  pdf = metallicRoughnessPdf(brdf, pSpecular, cosNL, cosNV, cosNH, cosVH);
  return metallicRoughnessReflectance(brdf, cosNL, cosNV, cosNH, cosVH);
}

}  // namespace

BounceSample euclideanBounce(const ShadingContext& context, const SurfacePoint& point,
                             const Normal3f& normal, const glm::vec3& toFrom,
                             const BounceRandom& u) {
  BounceSample out;
  const PreparedMaterial m = materialAt(context, point);
  if (m.unlit) return out;  // unlit surfaces show their colour and reflect nothing
  const EuclideanFrame<float> frame(normal, toFrom);
  const glm::vec3 n = normalize(normal).asVector();
  const float pSpecular = specularProbability(m, point);
  // The frame (orthonormalBasis) turns over where n.z changes sign.
  out.margin = std::abs(double(n.z));
  if (pSpecular > 0.f && pSpecular < 1.f)
    out.margin = std::min(out.margin, std::abs(u.lobe - double(pSpecular)));
  const glm::vec3 l = brdfDirection(m, point, n, glm::normalize(toFrom), pSpecular,
                                    glm::vec2(u.direction), float(u.lobe));
  if (!(glm::dot(l, l) > 0.f)) return out;
  const glm::vec3 d = glm::normalize(l);
  const float cosNL = frame.cosine(d);
  out.margin = std::min(out.margin, std::abs(double(cosNL)));
  if (!(cosNL > 0.f)) return out;
  float pdf = 0.f;
  const glm::vec3 piFCos = reflectedTowards(m, point, frame, d, pSpecular, cosNL, pdf);
  if (!(pdf > 0.f)) return out;
  out.present = true;
  out.direction = glm::dvec3(d);
  out.pdf = pdf;
  out.weight = piFCos / (glm::pi<float>() * pdf);  // lighting.h's pi f cos, over pi pdf
  return out;
}

}  // namespace covariant
