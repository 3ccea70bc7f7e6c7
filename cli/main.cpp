// ejtune: the command line. A thin layer: it parses flags into options, runs the analysis and
// prints the result (SPEC §8). Errors in the user's input exit 2 before anything is written;
// under --json every error is also a JSON object on stdout (cli/error_report.hpp).
#include <algorithm>
#include <iostream>
#include <new>

#include <unistd.h>

#include "cli/error_report.hpp"
#include "ejtune/version.hpp"
#include "cli/flag_values.hpp"
#include "cli/subcommand.hpp"
#include "model/input_error.hpp"
#include "model/output_file.hpp"
#include "parallel/task_executor.hpp"

namespace ejtune::cli {
std::vector<Subcommand>& subcommands() {
  static std::vector<Subcommand> list;
  return list;
}

namespace {

ErrorReport plain(const std::string& message) {
  ErrorReport r;
  r.message = message;
  return r;
}

ErrorReport fromInputError(const ejtune::InputError& e) {
  ErrorReport r;
  r.message = e.what();
  // A flag is named where a file would be (InputError("--kp", 0, "--kp", ...)).
  if (!e.where().empty() && e.where()[0] == '-') r.flag = e.where();
  else r.file = e.where();
  r.line = e.line();
  r.field = e.field();
  return r;
}

// Under mpirun every rank runs the command (SPMD); those that do not share their work with a task
// executor run only on rank 0.
bool sharesWork(const std::string& subcommand) {
  return subcommand == "region" || subcommand == "verify" || subcommand == "tune";
}

// The command line, parsed and run. `failure` gets an error the other ranks of an MPI run may not
// share: on rank 0 any error (the others may be waiting for its next batch, e.g. after a journal
// only rank 0 reads was refused), elsewhere one of the rank's own (not bad input or no solution,
// which every rank meets alike, and rank 0 reports).
int runCommandLine(int argc, char** argv, std::string& failure) {
  const bool rank0 = ejtune::processRank() == 0;
  const bool json = jsonRequested(argc, argv);
  CLI::App app{"ejtune: iterative gravity learning for elastic-joint robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("ejtune ") + ejtune::kVersion);
  auto& list = subcommands();
  std::sort(list.begin(), list.end(), [](const Subcommand& a, const Subcommand& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> runs;
  for (auto& s : list) {
    const size_t before = app.get_subcommands({}).size();
    auto run = s.install(app);
    auto all = app.get_subcommands({});
    if (all.size() > before) runs.emplace_back(all.back(), std::move(run));
  }
  for (auto& [sub, run] : runs) refuseFlagsAsValues(sub);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // CLI11's own text ("run with --help"), and the JSON object when asked for.
    ErrorReport r;
    r.message = e.what();
    reportError(r, kBadInput, json, "");
    std::cerr << "Run with --help for more information.\n";
    return kBadInput;
  }
  try {
    for (auto& [sub, run] : runs)
      if (sub->parsed()) return rank0 || sharesWork(sub->get_name()) ? run() : kSuccess;
    return kBadInput;
  } catch (const ejtune::RunAborted& e) {  // rank 0 failed and said why
    return e.code();
  } catch (const ejtune::RankFailure& e) {  // a task failed on some rank: rank 0 says which
    if (!rank0) return kInternalError;
    return reportError(plain(e.what()), kInternalError, json, "");
  } catch (const ejtune::InputError& e) {
    if (rank0) failure = e.what();
    return reportError(fromInputError(e), kBadInput, json, "");
  } catch (const NoSolution& e) {
    if (rank0) failure = e.what();
    // The subcommand has printed its result (JSON too): it says why there is no solution.
    return reportError(plain(e.what()), kNoSolution, false, "no solution: ");
  } catch (const ejtune::OutputError& e) {
    // Not the user's input and not a bug: the file system refused (full, missing, limited).
    failure = e.what();
    ErrorReport r = plain(e.what());
    r.file = e.path();
    return reportError(r, kInternalError, json, "");
  } catch (const std::bad_alloc&) {
    failure = "out of memory";
    return reportError(plain("out of memory"), kInternalError, json, "internal error: ");
  } catch (const std::exception& e) {
    failure = e.what();
    return reportError(plain(e.what()), kInternalError, json, "internal error: ");
  }
}

// A rank's own failure on its terminal, even on a rank whose stderr the MPI start silenced.
void sayOnTerminal(const std::string& text) {
  const std::string line = text + "\n";
  [[maybe_unused]] const ssize_t n = ::write(ejtune::terminalStderr(), line.data(), line.size());
}

}  // namespace
}  // namespace ejtune::cli

int main(int argc, char** argv) {
  using namespace ejtune::cli;
  try {
    ejtune::startMessagePassing(&argc, &argv);  // only under mpirun
  } catch (const std::exception& e) {
    return reportError(plain(e.what()), kInternalError, jsonRequested(argc, argv), "");
  }
  std::string failure;
  int status = runCommandLine(argc, argv, failure);
  // What went to stdout must have arrived: a full device or a closed pipe is a failed write
  // (SPEC: no silent failure), said on stderr since stdout is what failed.
  std::cout.flush();
  if (!std::cout && status != kBadInput) {
    std::cerr << "ejtune: could not write the result to standard output (a full device or a closed pipe?)\n";
    if (status == kSuccess) status = kInternalError, failure = "could not write to standard output";
  }
  ejtune::endRankRun(status, failure, sayOnTerminal);
  return status;
}
