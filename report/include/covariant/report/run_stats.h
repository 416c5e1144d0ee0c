#pragma once

#include <covariant/renderer/renderer.h>
#include <cstdint>
#include <string>

namespace covariant {

// A duration with the digits that mean something: "13.9 s", "0.61 s", "0.41 ms", "0 ms" (below
// 10 ms in milliseconds, so that a fast build never reads "0.000 s"); 3 significant digits.
std::string formatSeconds(double seconds);

// Peak resident set size of this process so far.
std::int64_t peakRssBytes();

// ", 2 ranks, parallel efficiency 0.97" after a distributed run's summary line; empty for one
// process.
std::string distributedSummary(const RenderStats& stats);

// The `render --stats` JSON (README), pretty-printed.
std::string renderStatsJson(const RenderStats& stats);

}  // namespace covariant
