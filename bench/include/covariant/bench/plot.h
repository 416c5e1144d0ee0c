#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace covariant {

// Draws the scaling rows (Mrays/s and build seconds against instance count, log axes) with
// gnuplot into `pngPath`, atomically. Returns false, after saying why on stderr, when gnuplot
// is not installed; throws on other failures.
bool plotScaling(const nlohmann::ordered_json& scalingRows, const std::string& pngPath);

}  // namespace covariant
