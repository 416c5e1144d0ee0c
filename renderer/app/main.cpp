// The `covariant` command: every user error is an exception carrying its location, caught here
// once and turned into the SPEC exit codes.

#include <covariant/geometry/input_error.h>
#include <covariant/renderer/embree_scene.h>
#include <covariant/renderer/renderer.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <new>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "covariant: ray traces instanced scenes with Embree and proves which shading spaces agree"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "covariant 0.1.0");
  covariant::CommandAction run;
  covariant::addRenderCommand(app, run);
  covariant::addInfoCommand(app, run);
  covariant::addValidateCommand(app, run);
  covariant::addCullCommand(app, run);
  covariant::addBenchCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other parse error is usage (2).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return run();
  } catch (const covariant::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const covariant::RenderCancelled& e) {
    std::cerr << "interrupted: nothing was written\n";
    return 130;  // 128 + SIGINT, as the shell reports an interrupted command
  } catch (const covariant::ResourceError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const covariant::EmbreeError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  }
}
