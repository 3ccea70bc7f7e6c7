// ejtune verify: a gain set in the full simulator on a scenario set (SPEC §5, §8). Prints the
// verification object, one entry per scenario.
#include <cstddef>
#include <fstream>
#include <iostream>

#include "cli/common.hpp"
#include "cli/sampling_flags.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "parallel/task_executor.hpp"
#include "parallel/thread_pool.hpp"
#include "tuner/plant_verification.hpp"
#include "tuner/verification.hpp"
#include "tuner/workspace_summary.hpp"

namespace ejtune::cli {
namespace {

struct VerifyFlags {
  ArmFlags arm;
  SamplingFlags sampling;
  GainFlags gains;
  OutputFlags output;
  ScenarioFlags scenario;
  std::string tol, model = "reduced", max_horizon;
  LimitFlags limits;
  unsigned threads = 0;
  ProgressFlags progress;
  UncertaintyFlags uncertainty;
  int plants = 0;              ///< --plants N: also on N plants of the uncertain arm
  std::uint64_t plant_seed = 1;
};

// Plants of an uncertain arm are at most this many: each is a whole verification.
constexpr int kMaxPlants = 1000;
// Runs of --plants N over the scenario set, each kept with its outcome and listed in the JSON (issue
// 25: 1000 plants × 1000 pairs would keep 10^6 of them, some 10 GB with the JSON).
constexpr std::size_t kMaxPlantRuns = 100000;

int run(const VerifyFlags& f) {
  Arm arm = loadArm(f.arm);
  applySamplingFlags(f.sampling, arm);
  applyUncertaintyFlags(f.uncertainty, arm);
  const int n = arm.dof();
  if (f.plants < 0 || f.plants > kMaxPlants)
    throw InputError("--plants", 0, "--plants", "must be between 0 and " + std::to_string(kMaxPlants));
  if (f.plants > 0 && arm.uncertainty.empty())
    throw InputError("--plants", 0, "--plants",
                     "needs an uncertain arm: an uncertainty: block in the arm file, or --payload, "
                     "--stiffness-tolerance, --mass-tolerance");
  const GainSet set = resolveGainSet(f.gains, n);
  // --workspace alone: the default workspace sample (SPEC §5).
  ScenarioFlags scenario_flags = f.scenario;
  if (!f.scenario.workspace.empty() && !scenario_flags.random && f.scenario.file.empty())
    scenario_flags.random = kDefaultHeldOutPairs;
  const WorkspaceBox box = resolveWorkspace(f.scenario, arm);
  const std::vector<Scenario> scenarios = resolveScenarioFlags(scenario_flags, arm, box);
  const bool sample = scenario_flags.random.has_value();
  if (static_cast<std::size_t>(f.plants) * scenarios.size() > kMaxPlantRuns)
    throw InputError("--plants", 0, "--plants",
                     std::to_string(f.plants) + " plants × " + std::to_string(scenarios.size()) + " scenarios = " +
                         std::to_string(static_cast<std::size_t>(f.plants) * scenarios.size()) + " runs; at most " +
                         std::to_string(kMaxPlantRuns) + " (at most " + std::to_string(kMaxPlantRuns / scenarios.size()) +
                         " plants for " + std::to_string(scenarios.size()) + " scenarios)");

  VerificationOptions options;
  options.progress = f.progress.show(false);
  options.on_progress = stderrLines();
  options.run.tolerance = positiveScalarFlag(f.tol, "--tol", options.run.tolerance);
  options.run.limits = resolveLimits(f.limits, arm);
  options.run.sampling = arm.sampling;
  options.run.max_horizon = positiveScalarFlag(f.max_horizon, "--duration", options.run.max_horizon);
  if (const auto problem = options.problem()) throw flagError(*problem);  // VerificationOptions' rules
  const ElasticJointPlant plant(arm, parseDriveModel(f.model));
  // Under mpirun every rank runs this command and shares the scenarios (parallel/task_executor.hpp);
  // rank 0 alone writes files and prints.
  ThreadPool pool(clampThreads(f.threads > 0 ? f.threads : threadsPerRank(), "--threads", stderrLines()), stderrLines());
  TaskExecutor executor(pool);
  const std::string out = executor.root() ? checkOutDir(f.output) : std::string();

  endRunOnInterrupt("verify", f.output, "before every scenario was run; nothing was written");
  const VerificationResult result = verifyGains(plant, set, scenarios, {}, options, executor);
  std::optional<PlantVerification> plants;
  if (f.plants > 0)
    plants = verifyOnPlants(arm, parseDriveModel(f.model), set, scenarios, plantSet(arm, f.plants, f.plant_seed),
                            options, executor);
  restoreInterrupt();
  if (!executor.root()) return kSuccess;
  nlohmann::json json = result.toJson();
  std::optional<WorkspaceSummary> workspace;
  if (sample) {  // the random pairs only (a --q0/--qd pair comes first and is not part of the sample)
    std::vector<ScenarioOutcome> drawn;
    for (const ScenarioOutcome& o : result.outcomes)
      if (o.scenario.origin != "given") drawn.push_back(o);
    workspace = summarizeWorkspace(drawn, f.scenario.seed, box.source);
    json["workspace"] = workspace->toJson();
  }
  if (plants) json["plants"] = plants->toJson();
  json[kRanksKey] = executor.ranks();
  if (!out.empty()) {
    makeOutDir(out);
    writeFileAtomically(out + "/verification.json", jsonText(json) + "\n");
    writeScenarioFile(out + "/scenarios.yaml", scenarios);
    if (plants) writeFileAtomically(out + "/plants.csv", plants->table());
    std::cerr << "verify: wrote " << out << "/verification.json" << (plants ? ", plants.csv" : "")
              << " and scenarios.yaml\n";
  }
  emit(f.output, json, result.fullReport() + (workspace ? "\n" + workspace->briefReport() : std::string()) +
                           (plants ? "\n" + plants->fullReport() : std::string()));
  return kSuccess;
}

const Registrar registrar({50, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<VerifyFlags>();
  CLI::App* sub = app.add_subcommand("verify", "run a gain set in the full simulator on a scenario set");
  addArmFlags(sub, flags->arm);
  addSamplingFlags(sub, flags->sampling);
  addGainFlags(sub, flags->gains, true);
  addScenarioFlags(sub, flags->scenario, "seed of --random (default 1)", "a start (with --qd), added to the set",
                   "a target (with --q0), added to the set");
  sub->add_option("--tol", flags->tol, "convergence tolerance on ‖q − q_d‖∞ [rad] (default 1e-3)");
  addLimitFlags(sub, flags->limits, "largest |u_j| the motors give (they saturate there)");
  sub->add_option("--model", flags->model, "reduced|complete (default reduced)");
  sub->add_option("--duration,--max-horizon", flags->max_horizon, "longest simulated horizon per scenario [s] (default 240)");
  sub->add_option("--threads", flags->threads, "simulation threads (default: all cores)");
  addUncertaintyFlags(sub, flags->uncertainty);
  sub->add_option("--plants", flags->plants,
                  "also verify on N plants of the uncertain arm: the two corners, then random ones (default 0)");
  sub->add_option("--plant-seed", flags->plant_seed, "seed of the random plants (default 1)")
      ->check(seedCheck());
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
