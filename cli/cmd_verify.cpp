// ejtune verify: a gain set in the full simulator on a scenario set (SPEC §5, §8). Prints the
// verification object, one entry per scenario.
#include <fstream>
#include <iostream>

#include "cli/common.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "tuner/thread_pool.hpp"
#include "tuner/verification.hpp"

namespace ejtune::cli {
namespace {

struct VerifyFlags {
  ArmFlags arm;
  GainFlags gains;
  OutputFlags output;
  ScenarioFlags scenario;
  std::string tol, model = "reduced", max_horizon;
  LimitFlags limits;
  unsigned threads = 0;
  ProgressFlags progress;
};

int run(const VerifyFlags& f) {
  const Arm arm = loadArm(f.arm);
  const int n = arm.dof();
  const GainSet set = resolveGainSet(f.gains, n);
  const std::vector<Scenario> scenarios = resolveScenarioFlags(f.scenario, arm);

  VerificationOptions options;
  options.progress = f.progress.show(false);
  options.run.tolerance = positiveScalarFlag(f.tol, "--tol", options.run.tolerance);
  options.run.limits = resolveLimits(f.limits, arm);
  options.run.max_horizon = positiveScalarFlag(f.max_horizon, "--duration", options.run.max_horizon);
  const ElasticJointPlant plant(arm, parseDriveModel(f.model));
  const std::string out = prepareOutDir(f.output);

  ThreadPool pool(clampThreads(f.threads, "--threads"));
  endRunOnInterrupt("verify", f.output, "before every scenario was run; nothing was written");
  const VerificationResult result = verifyGains(plant, set, scenarios, {}, options, pool);
  restoreInterrupt();
  const nlohmann::json json = result.toJson();
  if (!out.empty()) {
    writeFileAtomically(out + "/verification.json", jsonText(json) + "\n");
    writeScenarioFile(out + "/scenarios.yaml", scenarios);
    std::cerr << "verify: wrote " << out << "/verification.json and scenarios.yaml\n";
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

const Registrar registrar({50, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<VerifyFlags>();
  CLI::App* sub = app.add_subcommand("verify", "run a gain set in the full simulator on a scenario set");
  addArmFlags(sub, flags->arm);
  addGainFlags(sub, flags->gains, true);
  addScenarioFlags(sub, flags->scenario, "seed of --random (default 1)", "a start (with --qd), added to the set",
                   "a target (with --q0), added to the set");
  sub->add_option("--tol", flags->tol, "convergence tolerance on ‖q − q_d‖∞ [rad] (default 1e-3)");
  addLimitFlags(sub, flags->limits, "largest |u_j| the motors give (they saturate there)");
  sub->add_option("--model", flags->model, "reduced|complete (default reduced)");
  sub->add_option("--duration,--max-horizon", flags->max_horizon, "longest simulated horizon per scenario [s] (default 240)");
  sub->add_option("--threads", flags->threads, "simulation threads (default: all cores)");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
