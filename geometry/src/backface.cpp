#include <covariant/geometry/backface.h>

#include <covariant/geometry/shading_math.h>

namespace covariant {

std::string_view toString(CullSpace space) {
  switch (space) {
    case CullSpace::kModeling:
      return "modeling";
    case CullSpace::kWorld:
      return "world";
    case CullSpace::kViewing:
      return "viewing";
    case CullSpace::kClipping:
      return "clipping";
  }
  return "?";
}

std::optional<CullSpace> parseCullSpace(std::string_view name) {
  for (CullSpace space : kAllCullSpaces)
    if (toString(space) == name) return space;
  return std::nullopt;
}

std::string cullSpaceNames() {
  std::string names;
  for (CullSpace space : kAllCullSpaces) {
    if (!names.empty()) names += '|';
    names += toString(space);
  }
  return names;
}

CullCamera makeCullCamera(const glm::dvec3& eyeWorld, const glm::dmat4& viewFromWorld,
                          const glm::dmat4& clipFromView) {
  CullCamera camera;
  camera.eyeWorld = eyeWorld;
  camera.viewFromWorld = partitionView(viewFromWorld);
  // The projection is not affine, so this is a general 4x4 inverse, paid once per frame.
  camera.planeClipFromView = glm::transpose(glm::inverse(clipFromView));
  camera.eyeClip = eyeInClippingSpace(clipFromView);
  return camera;
}

// (eq. 25) M^{-1} (e_w, 1) = (A^{-1} (e_w - t), 1).
glm::dvec4 eyeInObjectSpace(const Affine& worldFromObject, const glm::dvec3& eyeWorld) {
  return glm::dvec4(
      objectFromWorldPoint(glm::inverse(worldFromObject.A), worldFromObject.t, eyeWorld), 1.0);
}

// (eq. 26) (M^{-1})^T with M^{-1} = [A^{-1}, -A^{-1} t; 0 1].
glm::dmat4 inverseTransposeOf(const Affine& pointMap) {
  const glm::dmat3 inv = glm::inverse(pointMap.A);
  const glm::dvec3 back = -(inv * pointMap.t);
  const glm::dmat3 invT = glm::transpose(inv);
  // GLM is column-major: column j of M^{-T} is row j of M^{-1}, i.e. (A^{-T} column j, back_j).
  return glm::dmat4(glm::dvec4(invT[0], back.x), glm::dvec4(invT[1], back.y),
                    glm::dvec4(invT[2], back.z), glm::dvec4(0.0, 0.0, 0.0, 1.0));
}

// (eq. 31) V = [B s; 0 1]: the upper 3x4 block of an affine viewing matrix.
Affine partitionView(const glm::dmat4& viewFromWorld) {
  return Affine::fromMat4(viewFromWorld);
}

// (eq. 32) [B s] [A t] = [B A, B t + s].
Affine viewFromObject(const Affine& viewFromWorld, const Affine& worldFromObject) {
  return viewFromWorld * worldFromObject;
}

// C (0,0,0,1)^T is C's last column.
glm::dvec4 eyeInClippingSpace(const glm::dmat4& clipFromView) {
  return clipFromView[3];
}

ObjectSpaceCull setupObjectSpaceCull(const Affine& worldFromObject, const CullCamera& camera) {
  return {eyeInObjectSpace(worldFromObject, camera.eyeWorld)};
}

WorldSpaceCull setupWorldSpaceCull(const Affine& worldFromObject, const CullCamera& camera) {
  return {inverseTransposeOf(worldFromObject), glm::dvec4(camera.eyeWorld, 1.0)};
}

ViewingSpaceCull setupViewingSpaceCull(const Affine& worldFromObject, const CullCamera& camera) {
  return {inverseTransposeOf(viewFromObject(camera.viewFromWorld, worldFromObject))};
}

// (C V M)^{-T} = C^{-T} (V M)^{-T}: C^{-T} comes from the camera, so no 4x4 inverse here.
ClippingSpaceCull setupClippingSpaceCull(const Affine& worldFromObject, const CullCamera& camera) {
  return {camera.planeClipFromView *
              inverseTransposeOf(viewFromObject(camera.viewFromWorld, worldFromObject)),
          camera.eyeClip};
}

}  // namespace covariant
