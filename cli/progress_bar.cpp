#include "cli/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace ejtune::cli {

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_ - std::chrono::seconds(1)) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(const std::string& what, int done, int total, const std::string& note) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (!tty_) {
    if (done == total) std::fprintf(stderr, "%s: %s %d/%d %s (%.1f s)\n", label_.c_str(), what.c_str(), done, total, note.c_str(), elapsed);
    return;
  }
  if (what == last_what_ && done != total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_what_ = what;
  last_draw_ = now;
  constexpr int width = 30;
  const int filled = total > 0 ? width * done / total : width;
  std::string bar(filled, '#');
  bar += std::string(width - filled, '.');
  std::fprintf(stderr, "\r\033[K%s: %s [%s] %d/%d %s %.1f s", label_.c_str(), what.c_str(), bar.c_str(), done, total,
               note.c_str(), elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (enabled_ && tty_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace ejtune::cli
