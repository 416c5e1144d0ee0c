#pragma once

// Runs the `covariant` command as a user would and captures its exit code and output.

#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scratch_folder.h"

namespace covariant::test {

// Whether this build runs under AddressSanitizer, which cannot start under `ulimit -v`.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

// `args` is passed to the shell as written: quote paths with spaces yourself. `runner`, when
// given, goes before the command (`setpriv ... --`); the redirections stay the caller's.
inline CliResult runCli(const std::string& args, const std::filesystem::path& scratch,
                        const std::string& runner = "") {
  const auto out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string command = runner + (runner.empty() ? "" : " ") + "'" + COVARIANT_CLI + "' " +
                              args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(out);
  result.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace covariant::test
