// Subcommands register themselves here, one file each (cmd_*.cpp), so that main.cpp stays
// the same when a subcommand is added.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace ejtune::cli {

/// Exit statuses (SPEC §8).
enum ExitCode { kSuccess = 0, kInternalError = 1, kBadInput = 2, kNoSolution = 3, kInterrupted = 130 };

/// Thrown by a subcommand when there is no solution (e.g. strict tuning infeasible): exit 3.
struct NoSolution : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Subcommand {
  int order;  ///< position in --help
  /// Adds the subcommand to app and returns what runs it once flags are parsed.
  std::function<std::function<int()>(CLI::App& app)> install;
};

std::vector<Subcommand>& subcommands();

struct Registrar {
  explicit Registrar(Subcommand s) { subcommands().push_back(std::move(s)); }
};

}  // namespace ejtune::cli
