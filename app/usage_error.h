#pragma once

// CLI11's parse errors as the command's own: one `error:` line naming the command, with the
// nearest known name for a mistyped command or option.

#include <CLI/CLI.hpp>
#include <string>

namespace covariant {

// The message for a failed parse of `app` (without "error: "): "unknown command 'rendr' (did
// you mean 'render'?)", "render: unknown option '--sp' (did you mean '--spp'?)", or CLI11's own
// message after the name of the command it concerns.
std::string usageErrorMessage(const CLI::App& app, const CLI::ParseError& error);

}  // namespace covariant
