#pragma once

// Options that several commands share, with one wording of their help and defaults.

#include <CLI/CLI.hpp>
#include <string>

namespace covariant {

void addThreadsOption(CLI::App& command, int& threads);
void addResolutionOption(CLI::App& command, std::string& resolution);
void addGltfSceneOption(CLI::App& command, int& gltfScene);
void addSppOption(CLI::App& command, int& spp);

// SCENE, required: a scene file or a glTF file.
void addSceneArgument(CLI::App& command, std::string& scene);

}  // namespace covariant
