#pragma once

// validate's comparison of paths (hit_records.h, PathForks): the reference's path from every
// camera sample is kept as it is traced, and every other variant's path from the same sample is
// compared with it bounce by bounce, in the same trace or in a later one (the baked scene's).

#include <covariant/renderer/hit_records.h>
#include <covariant/renderer/shading_variant.h>

#include "path_tracer.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace covariant {

// The bounce (0: the camera's hit) at which path `b` first leaves path `a`, both `length`
// bounces long (the camera's hit first, then PathRecord's): another instance or triangle, or one
// ended there and the other did not; -1 where they never part. `tie`: whether a margin of `a` (the
// reference) up to that bounce was below `tieMargin`, or a vertex of `a` grazed or lay on a
// triangle's edge, or the camera's hits differ (two traces), or at the fork the two rays'
// directions agree to within `tieMargin` and either found its vertex grazing or on an edge.
int firstFork(const PathBounce* a, const PathBounce* b, int length, double tieMargin, bool& tie);

// The bytes a PathForkTally of these dimensions keeps: every sample's reference path.
std::uint64_t pathForkBytes(int width, int height, int spp, int maxBounces);

class PathForkTally {
 public:
  // `variants`: the render's, in its order; `forks`: the result, with its reference and margin.
  PathForkTally(PathForks& forks, const std::vector<const ShadingVariantInfo*>& variants, int width,
                int height, int spp, int maxBounces);

  // The path of variant `variant` (the render's index) from sample `s` of pixel (i, j): `camera`
  // its camera hit, `record` its bounces. The reference's is kept; any other is compared with the
  // reference's of the same sample, which must have been added before. Pixels may be added from
  // several threads, each pixel by one.
  void add(std::size_t variant, int i, int j, int s, const PathBounce& camera,
           const PathRecord& record);
  // Moves the counts into the result.
  void finish();
  bool isReference(std::size_t variant) const { return variant == reference_; }
  // The order a sample's paths must be added in: the reference's, the perturbed references',
  // then the others'.
  int order(std::size_t variant) const {
    return variant == reference_ ? 0 : isPerturbed(variant) ? 1 : 2;
  }

 private:
  std::size_t slot(int i, int j, int s) const {
    return ((std::size_t(j) * width_ + i) * spp_ + s) * length_;
  }
  bool isPerturbed(std::size_t variant) const {
    return std::find(perturbed_.begin(), perturbed_.end(), variant) != perturbed_.end();
  }
  PathForks& forks_;
  std::size_t reference_;
  int width_, spp_, length_;
  std::vector<PathBounce> kept_;        // the reference's, length_ per sample
  std::vector<std::size_t> perturbed_;  // the perturbed references' indices
  std::vector<float> spread_;       // per sample and bounce: the perturbed rays' largest difference
  std::vector<std::uint8_t> left_;  // per sample: the first bounce a perturbed path left at
  std::unique_ptr<std::atomic<std::uint64_t>[]> counts_;  // [variant][bounce][fork, tie]
  std::size_t variants_;
};

// A trace's share of the tally: the render's index of each of the trace's variants.
struct TracePaths {
  PathForkTally* tally = nullptr;
  std::vector<std::size_t> variants;
};

}  // namespace covariant
