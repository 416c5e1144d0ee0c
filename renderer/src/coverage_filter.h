#pragma once

// Alpha and sidedness during traversal (docs/design.md, "Alpha"): which candidate hits a
// material's coverage lets count, decided inside Embree's intersection filter, so that camera and
// shadow rays see the same cut-outs. The decisions depend only on the material, the hit's
// surface (instance, triangle, texture coordinates) and the ray's key, so every shading variant,
// and the baked scene of `flattened`, makes the same ones.

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/instance_transforms.h>
#include <covariant/scenes/scene.h>

#include <vector>

namespace covariant {

enum class RayKind {
  kCamera,  // single-sided materials are invisible from behind
  kShadow,  // every other ray: both sides of every surface count; only alpha lets light through
};

// The filter of `kind` over `traced`: mask keeps hits whose alpha (the material's times its
// alpha texture at the hit) is at least alphaCutoff, blend those whose ray draws a unit number
// below alpha (surfaceUnit of the ray's key, instance and triangle). Only instances that need a
// test pay for more than a look-up: alpha always does, sidedness (camera rays) except on a mesh
// that encloses solids outward (enclosesOutward) with the eye outside its box, where no camera
// ray's nearest hit is a back face. Empty when no instance needs a test, so that such scenes
// (opaque closed meshes, glTF's single-sided default included) trace as fast as without the filter.
// Keeps references to the scene and the transforms, which must outlive it.
HitFilter coverageFilter(const Scene& traced, const std::vector<InstanceTransforms>& transforms,
                         RayKind kind);

// Both filters: a hit counts when both count it; either may be empty.
HitFilter bothFilters(HitFilter a, HitFilter b);

}  // namespace covariant
