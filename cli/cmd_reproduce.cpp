// ejtune reproduce: the seed report's five simulations re-run, with its figures (SPEC §7, §8).
#include <iostream>

#include "cli/common.hpp"
#include "model/input_error.hpp"
#include "reports/interrupt.hpp"
#include "reports/reproduce.hpp"
#include "parallel/thread_pool.hpp"

namespace ejtune::cli {
namespace {

struct ReproduceFlags {
  OutputFlags output;
  ProgressFlags progress;
  int threads = 2;
};

int run(const ReproduceFlags& f) {
  if (f.threads < 1) throw InputError("--threads", 0, "--threads", "must be at least 1");
  const std::string out = checkOutDir(f.output);
  ReproduceOptions options;
  options.threads = static_cast<int>(clampThreads(static_cast<unsigned>(f.threads), "--threads", stderrLines()));
  options.on_note = stderrLines();
  options.record_series = true;  // the last-period measures need the series, figures or not
  options.cancel = &installInterruptFlag();
  if (f.progress.show(true))
    std::cerr << "reproduce: running the 5 seed scenarios (iterative and PD) on " << options.threads << " threads\n";
  const ReproduceResult result = reproduceSeedScenarios(options);
  if (result.interrupted) {
    return reportInterrupted(f.output, "reproduce: interrupted (Ctrl-C); nothing written");
  }
  nlohmann::json json = result.toJson();
  if (!out.empty()) {
    makeOutDir(out);
    const auto figures = writeReproduceReport(result, out);
    if (interruptRequested()) {
      return reportInterrupted(f.output, "reproduce: interrupted (Ctrl-C) while rendering the figures; the scenario JSON "
                                         "files and the figures rendered so far are in " + out);
    }
    int rendered = 0;
    for (const auto& fig : figures) {
      rendered += fig.rendered;
      if (!fig.rendered) std::cerr << "reproduce: " << fig.name << ": " << fig.error << "\n";
    }
    json["figures"] = {{"written", figures.size()}, {"rendered", rendered}};
    json["index"] = out + "/index.html";
    std::cerr << "reproduce: wrote " << out << "/index.html, report.md, 5 scenario JSON files and " << rendered
              << " figures\n";
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

const Registrar registrar({90, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<ReproduceFlags>();
  CLI::App* sub = app.add_subcommand("reproduce", "re-run the seed report's five simulations with its figures");
  sub->add_option("--threads", flags->threads, "simulations run in parallel (default 2)");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
