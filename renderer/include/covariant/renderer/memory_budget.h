#pragma once

// Memory a render will need, estimated before anything is allocated, so that a scene or an image
// too large for the machine fails with ResourceError (exit 3) instead of dying in the middle of a
// build (Linux overcommits: a failing allocation usually means the OOM killer, not bad_alloc).

#include <covariant/scenes/scene_loader.h>
#include <covariant/util/available_memory.h>
#include <cstddef>
#include <cstdint>
#include <string>

namespace covariant {

struct Scene;

// Per-instance transforms, Embree geometry objects and BVHs of one traced scene. `flattened`
// estimates the baked scene instead: a copy of the prototype mesh per instance and an Embree
// triangle geometry for each, so instances x triangles.
std::uint64_t estimateTracedSceneBytes(const Scene& scene, bool flattened);

// What `instances` leaf instances add once traced, by the path their count selects: their records
// and their share of Embree (a geometry each, or a primitive of an instance array).
std::uint64_t estimateInstanceTraceBytes(std::size_t instances);

// Framebuffers of `images` renders with `channels` float channels each, plus the conversion
// buffer of the image writer. Samples are summed per pixel, so spp does not add memory.
std::uint64_t estimateImageBytes(int width, int height, std::size_t channels, std::size_t images);

// LoadLimits{} whose maxBytes is what this machine has available right now.
LoadLimits loadLimitsForAvailableMemory();

}  // namespace covariant
