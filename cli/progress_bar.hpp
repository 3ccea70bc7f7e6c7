// The command line's progress bar on stderr for long runs (stdout stays clean for --json); only
// the command line draws on a terminal, so it lives here, not in the library. On a terminal it is
// redrawn in place (at most ten times a second); into a file or pipe it prints one line per
// finished round instead, so that logs stay readable.
#pragma once

#include <chrono>
#include <string>

namespace ejtune::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label, bool enabled = true);
  ~ProgressBar();

  /// `done` of `total` in the current step called `what`; `note` is appended (e.g. totals).
  void update(const std::string& what, int done, int total, const std::string& note = "");
  /// Ends the bar's line.
  void finish();

 private:
  std::string label_;
  bool enabled_, tty_;
  bool drawn_ = false;
  std::string last_what_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ejtune::cli
