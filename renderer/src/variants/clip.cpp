#include <covariant/geometry/sampling_frame.h>
#include <covariant/geometry/shading_math.h>
#include <covariant/renderer/shading_variant.h>
#include "light_loop.h"
#include "space_bounce.h"

#include <vector>

#include "mapped_normal.h"

namespace covariant {

namespace {

// Shading with the numerator in clipping space (eq. 21): Q = C V M per instance, the normal as
// the covector Q^{-T} (n_m, 0), light and half vector as Q (l_m, 0) = C V (l_w, 0). The dot
// product is invariant; the normalisation uses world norms, |A^{-T} n_m| and the unit world l, h.
//
// Computed in double, unlike the other variants: under a perspective C the 4-component dot
// product cancels two terms of size |n| |l| d / (2 z_near) (d: the eye's distance from the plane
// through the object's origin), which costs float about log2(d / (2 z_near)) bits; with the
// camera's z_near = 0.01 and d ~ 10 that is a 500-fold error, ~1e-3 on a phong highlight.
class ClipShading final : public ShadingVariant {
 public:
  explicit ClipShading(const ShadingContext& context)
      : context_(context),
        clipFromWorld_(glm::dmat4(context.clipFromWorld)),
        worldFromClip_(glm::inverse(glm::dmat4(context.clipFromWorld))) {
    // Q is built from the same (float) C V that maps the lights, so that Q^{-T} and C V are
    // exact inverses of each other up to double rounding.
    const glm::dmat4 clipFromWorld(context.clipFromWorld);
    normalClipFromObject_.reserve(context.scene->instances.size());
    normalWorldFromObject_.reserve(context.scene->instances.size());
    for (const Instance& instance : context.scene->instances) {
      normalClipFromObject_.push_back(
          normalClipFromObject(clipFromWorld, instance.worldFromObject.toMat4()));
      normalWorldFromObject_.push_back(inverseTranspose(instance.worldFromObject.A));
    }
  }

  glm::vec3 shade(const SurfacePoint& point, LightVisibility& visibility) const override {
    Normal3d nObject, nWorld;
    normals(point, nObject, nWorld);
    const ClipFrame<double> frame(normalClipFromObject_[point.instance], clipFromWorld_, nObject,
                                  nWorld, glm::dvec3(point.from - point.pWorld));
    return shadeWorldLights(context_, point, frame, visibility);
  }

  // Drawn in clipping space (docs/design.md, "Every bounce in every space"): the world sampling
  // frame built from C V's columns and the clip normal covector (eq. 36), the view's local
  // coordinates from the frame's covectors, the direction a combination of clip vectors mapped
  // back with (C V)^{-1}, its cosines in clipping space as shade()'s.
  BounceSample sampleBounce(const SurfacePoint& point, const BounceRandom& u) const override {
    Normal3d nObject, nWorld;
    normals(point, nObject, nWorld);
    const glm::dvec3 v = glm::normalize(glm::dvec3(point.from - point.pWorld));
    const ClipFrame<double> frame(normalClipFromObject_[point.instance], clipFromWorld_, nObject,
                                  nWorld, v);
    const ClipSamplingFrame<double> axes =
        clipSamplingFrame(clipFromWorld_, worldFromClip_, frame.normal());
    const glm::dvec3 vLocal = toClipSamplingFrame(axes, clipFromWorld_ * v);
    return bounceInSpace(
        context_, point, frame, vLocal, axes.frame.seam, u,
        [&](const glm::dvec3& local, glm::dvec3& l, glm::dvec3& world) {
          world = glm::normalize(glm::dvec3(worldFromClip_ * fromSamplingFrame(axes.frame, local)));
          l = world;  // ClipFrame maps it to clipping space with C V
        });
  }

 private:
  // The object-space normal covector and its world normal (unit or not), as shade() takes them.
  void normals(const SurfacePoint& point, Normal3d& nObject, Normal3d& nWorld) const {
    nObject = Normal3d(point.nObject);
    nWorld = mapNormal(normalWorldFromObject_[point.instance], nObject);
    if (!point.normalMapped()) return;
    // The tangent frame is all norms and cross products, which clipping space has none of: it
    // is built with the world norms clip normalises with, and its normal pulled back to the
    // covector A^T n'_w (the normal map of A^{-1}, whose inverse is A), which then maps by
    // Q^{-T} as any normal does.
    const glm::dmat3& A = context_.scene->instances[point.instance].worldFromObject.A;
    nWorld = worldMappedNormal(A, point, nWorld);
    nObject = mapNormalWithInverse(A, nWorld);
  }

  const ShadingContext& context_;
  glm::dmat3x4 clipFromWorld_;                      // C V on directions
  glm::dmat4 worldFromClip_;                        // (C V)^{-1}
  std::vector<glm::dmat3x4> normalClipFromObject_;  // Q^{-T} on covectors (n, 0)
  // A^{-T} in double: the world norm |A^{-T} n_m| that unit cosines divide by. The float record's
  // put a relative error ~eps cond on every cosine, which sin^2(n, h) = 1 - cos^2 turns into
  // 2 eps cond absolute: 0.3 % of a GGX peak at roughness 0.05 (pbr.json's ceramic).
  std::vector<glm::dmat3> normalWorldFromObject_;
};

}  // namespace

ShadingVariantInfo clipShading() {
  return makeShadingVariantInfo<ClipShading>(
      "clip", "numerator in clipping space with Q^{-T} and Q = C V M, world norms", {21, 34, 36},
      Agreement::kAlways);
}

}  // namespace covariant
