#include "reports/interrupt.hpp"

#include <csignal>

namespace ejtune {
namespace {

std::atomic<bool> interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

extern "C" void onInterrupt(int) {
  interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

extern "C" void onTerminationRequest(int) {
  interrupted.store(true);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void interruptOnTermination() {
  (void)installInterruptFlag();
  std::signal(SIGTERM, onTerminationRequest);
}

const std::atomic<bool>& installInterruptFlag() {
  static const bool installed = [] {
    std::signal(SIGINT, onInterrupt);
    return true;
  }();
  (void)installed;
  return interrupted;
}

bool interruptRequested() { return interrupted.load(); }

}  // namespace ejtune
