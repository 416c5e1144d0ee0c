#pragma once

#include <covariant/renderer/renderer.h>
#include <cstdint>
#include <string>

namespace covariant {

// Peak resident set size of this process so far.
std::int64_t peakRssBytes();

// The `render --stats` JSON of SPEC, pretty-printed.
std::string renderStatsJson(const RenderStats& stats);

}  // namespace covariant
