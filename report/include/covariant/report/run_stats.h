#pragma once

#include <covariant/renderer/renderer.h>
#include <cstdint>
#include <string>

namespace covariant {

// Peak resident set size of this process so far.
std::int64_t peakRssBytes();

// ", 2 ranks, parallel efficiency 0.97" after a distributed run's summary line; empty for one
// process.
std::string distributedSummary(const RenderStats& stats);

// The `render --stats` JSON (README), pretty-printed.
std::string renderStatsJson(const RenderStats& stats);

}  // namespace covariant
