#pragma once

#include <covariant/renderer/camera.h>
#include <covariant/renderer/embree_scene.h>
#include <vector>

namespace covariant {

// The bare baseline of the traversal benchmark: the camera's pixel-centre rays through
// rtcIntersect1 and nothing else (no hit record, no shading), tiled and threaded exactly like
// the renderer. Writes each distance into `depth` (W*H) so the work cannot be optimised away;
// returns the seconds it took.
double traceBarePrimaryRays(const EmbreeScene& scene, const PinholeCamera& camera, int threads,
                            int tileSize, std::vector<float>& depth);

}  // namespace covariant
