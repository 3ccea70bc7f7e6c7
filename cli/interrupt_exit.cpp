#include "cli/interrupt_exit.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

namespace ejtune::cli {
namespace {

const char* exit_message = "";
const char* exit_json = "";
const char* termination_note = "";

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

extern "C" void onTermination(int) {
  writeAll(2, termination_note);
  _exit(130);
}

}  // namespace

void installInterruptExit(const char* message, const char* json) {
  exit_message = message;
  exit_json = json;
  std::signal(SIGINT, onInterruptExit);
}

void installTerminationNote(const char* message) {
  termination_note = message;
  std::signal(SIGTERM, onTermination);
}

}  // namespace ejtune::cli
