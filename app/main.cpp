// The `covariant` command: every user error is an exception carrying its location, caught here
// once and turned into the documented exit codes (README).

#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/renderer.h>
#include <covariant/renderer/versions.h>
#include <covariant/util/input_error.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include <covariant/cluster/cluster.h>
#include <covariant/cluster/failure.h>
#include "commands.h"
#include "common_options.h"
#include "interrupt.h"
#include "usage_error.h"

namespace {

// "covariant 0.1.0 (Embree 3.13.5, OpenImageIO 2.4.7)": what a bug report needs to name.
std::string versionLine() {
  const covariant::LibraryVersions v = covariant::libraryVersions();
  return "covariant " + v.covariant + " (Embree " + v.embree + ", OpenImageIO " + v.openImageIO +
         ")";
}

int runCommand(int argc, char** argv, covariant::Cluster& cluster) {
  CLI::App app{
      "covariant: ray traces instanced scenes with Embree and proves which shading spaces agree"};
  app.require_subcommand(1);
  app.set_version_flag("--version", versionLine(),
                       "Print the versions of covariant, Embree and OpenImageIO");
  covariant::CommandAction run;
  covariant::addRenderCommand(app, run);
  covariant::addInfoCommand(app, run);
  covariant::addValidateCommand(app, run, covariant::shellCommandLine(argc, argv));
  covariant::addCullCommand(app, run);
  covariant::addBenchCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other parse error is usage (2),
    // reported by main like every input error (on rank 0 of a distributed run).
    if (e.get_exit_code() != 0)
      throw covariant::InputError("", covariant::usageErrorMessage(app, e));
    return cluster.root() ? app.exit(e) : 0;
  }
  return run(cluster);
}

}  // namespace

int main(int argc, char** argv) {
  std::unique_ptr<covariant::Cluster> cluster;
  int code = 0;
  try {
    // Under mpirun, MPI starts before anything else reads the command line.
    cluster = std::make_unique<covariant::Cluster>(argc, argv, COVARIANT_VERSION,
                                                   &covariant::interruptRequested());
    cluster->checkVersions();
    code = runCommand(argc, argv, *cluster);
  } catch (...) {
    // A distributed run's failure was decided by every rank together; rank 0 prints it.
    const covariant::Failure failure = covariant::describeFailure(std::current_exception());
    if (!cluster || cluster->root()) std::cerr << failure.message << "\n";
    code = failure.code;
  }
  if (cluster && cluster->started()) {
    // MPI is finalized, then the process ends without the exit-time work: Open MPI's libraries
    // keep what they allocated until exit and unload their plugins first, so LeakSanitizer
    // (sanitizer builds) would report leaks that no suppression can name.
    cluster.reset();
    std::cout.flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}
