#pragma once

// What `covariant info` prints and writes: the counts, the world bounds and the camera, and
// optionally one row per instance. Rows are printed as they are made, so that a scene with
// millions of instances never builds its table in memory.

#include <covariant/renderer/scene_info.h>

#include <cstdio>
#include <string>

namespace covariant {

void printSceneSummary(std::FILE* out, const std::string& path, const Scene& scene,
                       const SceneInfo& info);
void printInstanceTable(std::FILE* out, const Scene& scene);

// The same as JSON; the instances only with `instances`.
std::string infoJson(const std::string& path, const Scene& scene, const SceneInfo& info,
                     bool instances);

}  // namespace covariant
