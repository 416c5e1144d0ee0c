#pragma once

#include <atomic>

namespace covariant {

// Ctrl-C (SIGINT) during `render` or `validate`, the commands that poll: the handler only raises
// a flag, which the renderer checks between rows; the command then stops without writing
// anything and the process exits with 130, as a shell reports a process stopped by SIGINT. A
// second Ctrl-C is not caught, so it ends at once a command that is not polling yet (loading,
// building). The other commands (info, cull, bench) do not install it: SIGINT ends them at once,
// as it would any program. Either way no output is partial: each is written to a temporary file
// and renamed into place whole.
// terminateToo: SIGTERM as well, which is how mpirun passes Ctrl-C on to every rank.
void installInterruptHandler(bool terminateToo = false);

// True once SIGINT has arrived.
const std::atomic<bool>& interruptRequested();

}  // namespace covariant
