#include "reports/interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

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

const char* exit_message = "";
const char* exit_json = "";

void writeAll(int fd, const char* text) {  // async-signal-safe
  std::size_t left = std::strlen(text);
  while (left > 0) {
    const ssize_t n = ::write(fd, text, left);
    if (n <= 0) return;
    text += n;
    left -= static_cast<std::size_t>(n);
  }
}

extern "C" void onInterruptExit(int) {
  writeAll(2, exit_message);
  writeAll(1, exit_json);
  _exit(130);
}

const char* termination_note = "";

extern "C" void onTermination(int) {
  writeAll(2, termination_note);
  _exit(130);
}

}  // namespace

void installTerminationNote(const char* message) {
  termination_note = message;
  std::signal(SIGTERM, onTermination);
}

void interruptOnTermination() {
  (void)installInterruptFlag();
  std::signal(SIGTERM, onTerminationRequest);
}

void installInterruptExit(const char* message, const char* json) {
  exit_message = message;
  exit_json = json;
  std::signal(SIGINT, onInterruptExit);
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
