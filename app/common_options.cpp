#include "common_options.h"

#include <covariant/renderer/limits.h>
#include <covariant/renderer/render_settings.h>
#include <covariant/util/nearest_name.h>

#include <charconv>
#include <cstddef>
#include <limits>
#include <type_traits>

namespace covariant {

namespace {

template <class Number>
std::string parseProblem(const std::string& text, const char* what) {
  Number value{};
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error == std::errc::result_out_of_range)
    return "'" + text + "' is out of range (" +
           (text[0] == '-' ? "at least " + std::to_string(std::numeric_limits<Number>::lowest())
                           : "at most " + std::to_string(std::numeric_limits<Number>::max())) +
           ")";
  if (text.empty() || error != std::errc() || stop != end) return "'" + text + "' is not " + what;
  return {};
}

}  // namespace

template <class Integer>
std::string wholeNumberProblem(const std::string& text) {
  return parseProblem<Integer>(
      text, std::is_signed_v<Integer> ? "a whole number" : "a whole number of 0 or more");
}
template std::string wholeNumberProblem<int>(const std::string&);
template std::string wholeNumberProblem<std::size_t>(const std::string&);

std::string numberProblem(const std::string& text) {
  return parseProblem<double>(text, "a number");
}

void addThreadsOption(CLI::App& command, int& threads) {
  command
      .add_option("--threads", threads,
                  "Worker threads, 0.." + std::to_string(kMaxThreads) + " (0 = all cores)")
      ->capture_default_str()
      ->check(wholeNumberProblem<int>, "");
}

void addResolutionOption(CLI::App& command, std::string& resolution) {
  command.add_option("--resolution", resolution,
                     "WxH, each side 1.." + std::to_string(kMaxImageSide) +
                         ", at most 2^26 pixels (default: the camera's resolution)");
}

void addGltfSceneOption(CLI::App& command, int& gltfScene) {
  command
      .add_option("--gltf-scene", gltfScene,
                  "glTF: use the file's scene N instead of its default scene")
      ->check(wholeNumberProblem<int>, "")
      ->check(
          [](const std::string& text) {
            return text[0] == '-' ? "'" + text + "' is not a scene index (0 or more)"
                                  : std::string();
          },
          "");
}

void addSppOption(CLI::App& command, int& spp) {
  command
      .add_option("--spp", spp,
                  "Samples per pixel, 1.." + std::to_string(kMaxSamplesPerPixel) +
                      ", stratified and deterministic (1 = the pixel centre)")
      ->capture_default_str()
      ->check(wholeNumberProblem<int>, "");
}

void addIntegratorOptions(CLI::App& command, std::string& integrator, int& maxBounces) {
  command
      .add_option("--integrator", integrator,
                  "Light transport: path (path tracing: global illumination) or direct (direct "
                  "light only, faster and noiseless where lights are punctual)")
      ->capture_default_str()
      ->check(
          [](const std::string& text) {
            return parseIntegrator(text)
                       ? std::string()
                       : "unknown integrator '" + text + "' " + nameHint(text, integratorNames());
          },
          "");
  command
      .add_option("--max-bounces", maxBounces,
                  "Path tracing: bounces after the camera's hit, 0.." +
                      std::to_string(kMaxBounces) +
                      " (0: direct light alone; the default is Cycles')")
      ->capture_default_str()
      ->check(wholeNumberProblem<int>, "");
}

void addSceneArgument(CLI::App& command, std::string& scene) {
  command.add_option("SCENE", scene, "Scene file (JSON, or glTF .gltf/.glb)")->required();
}

std::string shellCommandLine(int argc, const char* const* argv) {
  std::string line;
  for (int k = 0; k < argc; ++k) {
    const std::string argument = argv[k];
    const bool plain =
        !argument.empty() && argument.find_first_not_of(
                                 "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                 "0123456789-_./:=,+@%") == std::string::npos;
    std::string quoted = "'";
    for (const char c : argument) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += (k ? " " : "") + (plain ? argument : quoted + "'");
  }
  return line;
}

}  // namespace covariant
