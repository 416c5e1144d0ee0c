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

// The command line as a shell would take it back: the arguments joined by blanks, each one that
// holds anything but letters, digits and -_./:=,+@% in single quotes.
std::string shellCommandLine(int argc, const char* const* argv);

}  // namespace covariant
