// How the library says what it is doing (STYLE: the library calls back, the command line decides
// what reaches a terminal). An options struct holds a ProgressLine; the library calls it with one
// whole line, without its newline, exactly as the command line prints it ("alpha: certified: 3 s,
// ...", "tune: stage 1 run 2: ..."), so a caller that prints each line to stderr shows what
// ejtune shows. Unset, the library is silent: it never writes to a stream itself.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace ejtune {

/// Receives one line; may be called from worker threads (each options struct says whether the
/// calls are serialized).
using ProgressLine = std::function<void(const std::string& line)>;

/// Calls `sink` with `line` when it is set.
inline void sayLine(const ProgressLine& sink, const std::string& line) {
  if (sink) sink(line);
}

/// A printf-formatted line (the progress lines keep the formats they were printed with).
template <class... Args>
std::string formatLine(const char* format, Args... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, args...);
  return buffer;
}

}  // namespace ejtune
