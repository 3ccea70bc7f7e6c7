// ejtune: the command line. A thin layer: it parses flags into options, runs the analysis and
// prints the result (SPEC §8). Errors in the user's input exit 2 before anything is written.
#include <algorithm>
#include <iostream>

#include "cli/subcommand.hpp"
#include "model/input_error.hpp"

namespace ejtune::cli {
std::vector<Subcommand>& subcommands() {
  static std::vector<Subcommand> list;
  return list;
}
}  // namespace ejtune::cli

int main(int argc, char** argv) {
  using namespace ejtune::cli;
  CLI::App app{"ejtune: iterative gravity learning for elastic-joint robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ejtune 0.1.0");
  auto& list = subcommands();
  std::sort(list.begin(), list.end(), [](const Subcommand& a, const Subcommand& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> runs;
  for (auto& s : list) {
    const size_t before = app.get_subcommands({}).size();
    auto run = s.install(app);
    auto all = app.get_subcommands({});
    if (all.size() > before) runs.emplace_back(all.back(), std::move(run));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kSuccess : kBadInput;
  }
  try {
    for (auto& [sub, run] : runs)
      if (sub->parsed()) return run();
    return kBadInput;
  } catch (const ejtune::InputError& e) {
    std::cerr << "ejtune: " << e.what() << "\n";
    return kBadInput;
  } catch (const NoSolution& e) {
    std::cerr << "ejtune: no solution: " << e.what() << "\n";
    return kNoSolution;
  } catch (const std::exception& e) {
    std::cerr << "ejtune: internal error: " << e.what() << "\n";
    return kInternalError;
  }
}
