// ejtune verify: a gain set in the full simulator on a scenario set (SPEC §5, §8). Prints the
// verification object, one entry per scenario.
#include <fstream>
#include <iostream>

#include "cli/common.hpp"
#include "model/input_error.hpp"
#include "tuner/verification.hpp"

namespace ejtune::cli {
namespace {

struct VerifyFlags {
  ArmFlags arm;
  GainFlags gains;
  OutputFlags output;
  std::string scenarios, q0, qd, tol, torque_limit, model = "reduced", max_horizon;
  std::optional<int> random;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  bool progress = false;
};

int run(const VerifyFlags& f) {
  const Arm arm = loadArm(f.arm);
  const int n = arm.dof();
  const GainSet set = resolveGainSet(f.gains, n);
  ScenarioRequest request;
  request.file = f.scenarios;
  request.random = f.random;
  request.seed = f.seed;
  if (!f.q0.empty()) request.q0 = parseVectorFlag(f.q0, n, "--q0");
  if (!f.qd.empty()) request.qd = parseVectorFlag(f.qd, n, "--qd");
  const std::vector<Scenario> scenarios = resolveScenarios(request, arm);

  VerificationOptions options;
  options.progress = f.progress;
  if (!f.tol.empty()) options.run.tolerance = parseScalarFlag(f.tol, "--tol");
  if (!(options.run.tolerance > 0)) throw InputError("--tol", 0, "--tol", "must be positive");
  if (!f.torque_limit.empty()) {
    options.run.torque_limit = parseVectorFlag(f.torque_limit, n, "--torque-limit");
    if ((options.run.torque_limit.array() <= 0).any())
      throw InputError("--torque-limit", 0, "--torque-limit", "limits must be positive");
  }
  if (!f.max_horizon.empty()) options.run.max_horizon = parseScalarFlag(f.max_horizon, "--max-horizon");
  if (!(options.run.max_horizon > 0))
    throw InputError("--max-horizon", 0, "--max-horizon", "must be positive");
  const ElasticJointPlant plant(arm, parseDriveModel(f.model));
  const std::string out = prepareOutDir(f.output);

  ThreadPool pool(f.threads);
  const VerificationResult result = verifyGains(plant, set, scenarios, {}, options, pool);
  const nlohmann::json json = result.toJson();
  if (!out.empty()) {
    std::ofstream(out + "/verification.json") << json.dump(2) << "\n";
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
  sub->add_option("--scenarios", flags->scenarios, "scenario file: a YAML list of {q0, qd}");
  sub->add_option("--random", flags->random, "N random start/target pairs over the joint domain");
  sub->add_option("--seed", flags->seed, "seed of --random (default 1)");
  sub->add_option("--q0", flags->q0, "a start (with --qd), added to the set");
  sub->add_option("--qd", flags->qd, "a target (with --q0), added to the set");
  sub->add_option("--tol", flags->tol, "convergence tolerance on ‖q − q_d‖∞ [rad] (default 1e-3)");
  sub->add_option("--torque-limit", flags->torque_limit, "largest |u_j| the motors give, L1,..,LN [Nm]");
  sub->add_option("--model", flags->model, "reduced|complete (default reduced)");
  sub->add_option("--max-horizon", flags->max_horizon, "longest simulated horizon per scenario [s] (default 240)");
  sub->add_option("--threads", flags->threads, "simulation threads (default: all cores)");
  sub->add_flag("--progress", flags->progress, "one line per scenario on stderr");
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
