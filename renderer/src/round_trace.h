#pragma once

// Rendering in rounds of samples (adaptive sampling, a time limit): every tile takes a round of
// samples, then the whole image decides which pixels go on (adaptive_sampling.h).

#include <covariant/renderer/tile_schedule.h>

#include "tile_tracer.h"

#include <atomic>
#include <cstdint>
#include <functional>

namespace covariant {

struct RoundCounts {
  std::atomic<std::uint64_t> primary{0}, shadow{0}, bounce{0};
  std::uint64_t samples = 0;  // camera samples taken over every pixel, once the rounds are done
  void add(const TileTracer& tracer) {
    primary += tracer.primaryRays();
    shadow += tracer.shadowRays();
    bounce += tracer.bounceRays();
  }
};

// Every tile of `grid` in this process, round after round until no pixel is active, the cap is
// reached or the time limit is past; then the images are written. `progress` gets the fraction
// of the most work left; false from `cancelled` ends the render early (the images are then
// incomplete: the caller throws).
void traceInRounds(const TraceJob& job, const TileGrid& grid, RoundCounts& counts,
                   const std::function<void(double)>& progress,
                   const std::function<bool()>& cancelled);

// One tile alone, with a halo of one pixel around it rendered only to decide its border pixels
// (a distributed run, where neighbouring tiles are on other processes): the same pixels stop
// after the same samples as in traceInRounds. Adds the samples its pixels took to `samples`
// (the halo's not). False when cancelled part-way.
bool renderTileInRounds(const TraceJob& job, const TileGrid::Rect& rect, TileTracer& tracer,
                        std::uint64_t& samples);

}  // namespace covariant
