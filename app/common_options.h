#pragma once

// Options that several commands share, with one wording of their help and defaults.

#include <CLI/CLI.hpp>
#include <string>

namespace covariant {

// Checks of an option's text, run by CLI11 before it converts, so that a bad number is said in
// the command's words ("render: --spp: 'abc' is not a whole number") rather than CLI11's
// ("Could not convert: --spp = abc"). Empty when the text is fine.
template <class Integer>
std::string wholeNumberProblem(const std::string& text);  // int, std::size_t
std::string numberProblem(const std::string& text);       // double

void addThreadsOption(CLI::App& command, int& threads);
void addResolutionOption(CLI::App& command, std::string& resolution);
void addGltfSceneOption(CLI::App& command, int& gltfScene);
void addSppOption(CLI::App& command, int& spp);
// --integrator NAME and --max-bounces N, with `integrator`'s value as the default.
void addIntegratorOptions(CLI::App& command, std::string& integrator, int& maxBounces);

// SCENE, required: a scene file or a glTF file.
void addSceneArgument(CLI::App& command, std::string& scene);

// The command line as a shell would take it back: the arguments joined by blanks, each one that
// holds anything but letters, digits and -_./:=,+@% in single quotes.
std::string shellCommandLine(int argc, const char* const* argv);

}  // namespace covariant
