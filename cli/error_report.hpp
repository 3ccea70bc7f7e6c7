// How main() reports a failure: the message on stderr as always and, under --json, one JSON
// object on stdout, {"error": {"message", "file", "line", "field"}, "exit": status}, so that a
// script always has something to parse (SPEC §8).
#pragma once

#include <string>

namespace ejtune::cli {

/// True when argv holds `--json` as a flag (before a `--` that ends the flags).
bool jsonRequested(int argc, char** argv);

struct ErrorReport {
  std::string message;  ///< the whole message, as on stderr (without the "ejtune: " prefix)
  std::string file;     ///< the file at fault; empty for a flag or when none is known
  std::string flag;     ///< the flag at fault, when it is one
  int line = 0;         ///< 1-based, 0 when there is no line
  std::string field;    ///< the key or flag, when known
};

/// Prints `prefix + message` on stderr and, when `json`, the JSON object on stdout; returns `status`.
int reportError(const ErrorReport& error, int status, bool json, const std::string& prefix);

}  // namespace ejtune::cli
