#pragma once

#include <atomic>

namespace covariant {

// Ctrl-C (SIGINT) during a command: the handler only raises a flag, which long work polls (the
// renderer between rows); the command then stops without writing anything and the process
// exits with 130, as a shell reports a process stopped by SIGINT. A second Ctrl-C is not
// caught, so it ends a command that is not polling (loading, building) at once; neither leaves
// a partial output, since outputs are written to a temporary file and renamed into place.
void installInterruptHandler();

// True once SIGINT has arrived.
const std::atomic<bool>& interruptRequested();

}  // namespace covariant
