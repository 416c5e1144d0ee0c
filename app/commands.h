#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace covariant {

class Cluster;

// Each command adds its subcommand and sets `run` to what it does when chosen, in the cluster
// main() started; run returns the exit code (README: 0 success, 1 validation disagreement;
// errors are exceptions caught in main).
using CommandAction = std::function<int(Cluster&)>;

void addRenderCommand(CLI::App& app, CommandAction& run);
void addInfoCommand(CLI::App& app, CommandAction& run);
// `commandLine` is shown in validate's HTML report (shellCommandLine of main's arguments).
void addValidateCommand(CLI::App& app, CommandAction& run, std::string commandLine);
void addCullCommand(CLI::App& app, CommandAction& run);
void addBenchCommand(CLI::App& app, CommandAction& run);

}  // namespace covariant
