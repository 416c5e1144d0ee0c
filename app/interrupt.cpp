#include "interrupt.h"

#include <csignal>

namespace covariant {

namespace {

// A lock-free atomic is the one thing besides volatile sig_atomic_t a handler may touch.
std::atomic<bool> interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT flag must be lock-free");

extern "C" void onInterrupt(int) {
  interrupted.store(true, std::memory_order_relaxed);
}

}  // namespace

void installInterruptHandler(bool terminateToo) {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second SIGINT gets the default action
  sigaction(SIGINT, &action, nullptr);
  if (terminateToo) sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>& interruptRequested() {
  return interrupted;
}

}  // namespace covariant
