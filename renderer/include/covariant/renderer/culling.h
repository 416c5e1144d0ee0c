#pragma once

// Back-face classification of every triangle of every instance, from the camera's eye, in the
// four spaces of the derivation; what `covariant cull` prints and `covariant bench` times.

#include <covariant/geometry/backface.h>
#include <covariant/scenes/scene.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace covariant {

// V, C and the eye of the pinhole of `camera` (docs/scene-format.md, camera), at the camera's own
// resolution (the aspect changes C but not the sign of any test: every space computes pi_m . e_m).
CullCamera cullCameraOf(const Camera& camera);

// The triangles to classify: every triangle of every triangle-mesh instance, instances in scene
// order and triangles in mesh order; analytic spheres have no planes and are skipped. Each
// prototype's modeling-space planes (eq. 22-23) are computed once here, shared by all spaces.
// Keeps a reference to `scene`.
class CullWorkload {
 public:
  explicit CullWorkload(const Scene& scene);
  explicit CullWorkload(Scene&&) = delete;  // it would outlive a temporary
  explicit CullWorkload(const Scene&&) = delete;

  std::size_t triangles() const { return triangles_; }
  std::size_t instances() const { return instances_.size(); }
  std::size_t skippedInstances() const { return skipped_; }

  // One pass in `space`: each instance's setup, then each of its triangles' test.
  // backFacing[k] becomes 1 where the k-th triangle is back-facing, 0 where it faces the eye.
  void classify(CullSpace space, const CullCamera& camera,
                std::vector<std::uint8_t>& backFacing) const;

  // The per-instance setup of `space` alone, for every instance (to split setup from tests).
  void setupOnly(CullSpace space, const CullCamera& camera) const;

  // 1 where the k-th triangle is a tie (backface.h: the eye on its plane to within rounding).
  std::vector<std::uint8_t> ties(const CullCamera& camera) const;

 private:
  const Scene& scene_;
  std::vector<std::vector<Plane>> planes_;  // per prototype, modeling space
  std::vector<std::uint32_t> instances_;    // triangle-mesh instances
  std::size_t triangles_ = 0;
  std::size_t skipped_ = 0;
};

// How classifyBackFaces times each space: `samples` samples (median reported), each repeating
// the whole pass until it has run for at least `minSampleSeconds`; spaces take turns.
struct CullTiming {
  int samples = 7;
  double minSampleSeconds = 0.005;
};

struct CullSpaceResult {
  CullSpace space = CullSpace::kModeling;
  std::size_t backFacing = 0;
  double nsPerTriangle = 0.0;       // the whole pass, per-instance setup included
  double setupNsPerInstance = 0.0;  // the setup alone
};

struct CullReport {
  std::size_t triangles = 0;
  std::size_t instances = 0;            // triangle-mesh instances classified
  std::size_t skippedInstances = 0;     // analytic spheres
  std::vector<CullSpaceResult> spaces;  // kAllCullSpaces order
  std::size_t disagreements = 0;        // triangles whose spaces disagree, ties excepted
  std::size_t ties = 0;                 // triangles within kTieEpsilon of the eye in some space
};

CullReport classifyBackFaces(const Scene& scene, const CullCamera& camera,
                             const CullTiming& timing = {});

// The `cull --json` object the README documents, with the extra keys "ties", "tie_epsilon",
// "instances", "skipped_instances" and, per space, "setup_ns_per_instance".
std::string cullReportJson(const CullReport& report);

}  // namespace covariant
