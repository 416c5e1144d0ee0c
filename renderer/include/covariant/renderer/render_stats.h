#pragma once

#include <covariant/renderer/rank_stats.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace covariant {

// What a render did and what it cost.
struct RenderStats {
  int width = 0, height = 0, spp = 0;  // spp: the setting, the cap when inRounds
  // Camera samples taken, summed over the pixels of every trace, and how many pixels that is:
  // samples in rounds (adaptive sampling, a time limit) stop pixels before spp.
  std::uint64_t samplesTaken = 0, pixelsSampled = 0;
  bool inRounds = false;
  std::uint64_t raysPrimary = 0;
  std::uint64_t raysShadow = 0;
  std::uint64_t raysBounce = 0;  // a path's continuation rays (the path integrator)
  double buildSeconds = 0.0;
  double renderSeconds = 0.0;
  std::size_t instances = 0, prototypes = 0;
  std::size_t trianglesUnique = 0, trianglesInstanced = 0;
  std::int64_t embreeBytes = 0;
  std::vector<RankStats> ranks;  // empty unless distributed; rays above are then every rank's
  double meanSamplesPerPixel() const {
    return pixelsSampled > 0 ? double(samplesTaken) / double(pixelsSampled) : 0.0;
  }
  double mraysPerSecond() const {
    return renderSeconds > 0 ? double(raysPrimary + raysShadow + raysBounce) / renderSeconds / 1e6
                             : 0.0;
  }
  // Busy thread time over the thread time the ranks had while rank 0 rendered: 1 when no thread
  // ever waited for a tile or for the network.
  double parallelEfficiency() const;
};

}  // namespace covariant
