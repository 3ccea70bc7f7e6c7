// ejtune tune: gains that converge fastest on a scenario set (SPEC §5, §8): Ipopt on a smooth
// surrogate, NLopt on the simulated worst case, then verification on held-out scenarios too.
// Strict and infeasible: exit 3 with the reason.
#include <fstream>
#include <iostream>
#include <optional>

#include "cli/common.hpp"
#include "cli/sampling_flags.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "reports/interrupt.hpp"
#include "tuner/run_request.hpp"
#include "parallel/task_executor.hpp"
#include "parallel/thread_pool.hpp"
#include "tuner/time_budget.hpp"
#include "tuner/tuner.hpp"

namespace ejtune::cli {
namespace {

struct TuneFlags {
  ArmFlags arm;
  SamplingFlags sampling;
  UncertaintyFlags uncertainty;
  OutputFlags output;
  std::string mode = "strict", trigger = "timer", surrogate = "dwell", model = "reduced";
  ScenarioFlags scenario;
  std::string tol, alpha;
  LimitFlags limits;
  std::string kp_range, kd_range, period_range, ramp_range, threshold_range, min_dwell_range;
  int holdout = kDefaultHeldOutPairs;
  int rounds = 2, probe_pairs = 24;
  std::string dwell = "any";
  long evaluations = 900;
  std::string work_budget;
  std::string time_budget, max_horizon;
  unsigned threads = 0;
  bool no_global = false;
  std::optional<int> plants, tuning_plants;  ///< unset: RobustOptions' defaults
  std::uint64_t plant_seed = 1;
  bool no_nominal = false;
  ProgressFlags progress;
};

/// Plants per tuning candidate and per verification: each multiplies the simulations.
constexpr int kMaxTunePlants = 64;
constexpr std::size_t kMaxRobustTuningRuns = 200;         ///< plants × tuning scenarios, per candidate
constexpr std::size_t kMaxRobustVerificationRuns = 2000;  ///< plants × all scenarios

/// Tuning simulates every tuning scenario for each of hundreds of candidates, and verifies every
/// held-out one over a long horizon: more than this many is a budget error, not a day-long run.
constexpr int kMaxTuneScenarios = 100;
/// Adversarial workspace rounds (each probes --probe-pairs pairs and polishes stage 2).
constexpr int kMaxRounds = 20;

// An interrupted run: the message says where it stopped and what was kept; under --json the
// result with the error object of every interrupted subcommand ({"error": .., "exit": 130}).
int interrupted(const TuneFlags& f, const TuneResult& result, nlohmann::json json, const std::vector<Scenario>& scenarios,
                const std::string& out) {
  const bool kept = json.contains("gains");
  std::string message = "tune: interrupted (Ctrl-C) " + result.interrupted + "; ";
  if (kept && !out.empty()) {
    makeOutDir(out);
    writeGainSet(out + "/gains.yaml", result.gains);
    writeFileAtomically(out + "/tune.json", jsonText(json) + "\n");
    writeScenarioFile(out + "/scenarios.yaml", scenarios);
    message += "the best gains so far (not verified) are in " + out + "/gains.yaml, tune.json says where it stopped";
  } else if (kept) {
    message += "the best gains so far (not verified) are printed above";
  } else {
    message += "no gains were found yet: nothing was written";
  }
  json["error"] = {{"message", message}, {"file", nullptr}, {"line", nullptr}, {"field", nullptr}};
  json["exit"] = kInterrupted;
  emit(f.output, json, result.fullReport());
  std::cerr << message << "\n";
  return kInterrupted;
}

int run(const TuneFlags& f) {
  Arm arm = loadArm(f.arm);
  applySamplingFlags(f.sampling, arm);
  applyUncertaintyFlags(f.uncertainty, arm);
  TuneOptions options;
  if (f.mode == "strict") options.mode = TuneMode::strict;
  else if (f.mode == "relaxed") options.mode = TuneMode::relaxed;
  else throw InputError("--mode", 0, "--mode", "must be strict or relaxed, not '" + f.mode + "'");
  options.trigger = parseTriggerKind(f.trigger);
  if (f.surrogate == "dwell") options.surrogate = SurrogateKind::dwell;
  else if (f.surrogate == "settle") options.surrogate = SurrogateKind::settle;
  else throw InputError("--surrogate", 0, "--surrogate", "must be dwell or settle, not '" + f.surrogate + "'");
  options.model = parseDriveModel(f.model);
  options.tolerance = positiveScalarFlag(f.tol, "--tol", options.tolerance);
  options.limits = resolveLimits(f.limits, arm);
  if (!f.alpha.empty()) options.alpha = parseAlphaFlag(f.alpha);
  if (!f.kp_range.empty()) options.bounds.kp_over_beta = parseRange(f.kp_range, "--kp-range");
  if (!f.kd_range.empty()) options.bounds.kd = parseRange(f.kd_range, "--kd-range");
  if (!f.period_range.empty()) options.bounds.period = parseRange(f.period_range, "--period-range");
  if (!f.ramp_range.empty()) options.bounds.ramp = parseRange(f.ramp_range, "--ramp-range");
  if (!f.threshold_range.empty()) options.bounds.threshold = parseRange(f.threshold_range, "--threshold-range");
  if (!f.min_dwell_range.empty()) options.bounds.min_dwell = parseRange(f.min_dwell_range, "--min-dwell-range");
  resolveBounds(options.bounds, arm.drives.stiffness, arm.drives.rotor_inertia);  // checks them now
  if (f.holdout < 0) throw InputError("--holdout", 0, "--holdout", "must be non-negative");
  if (f.holdout > kMaxScenarios)
    throw InputError("--holdout", 0, "--holdout", "at most " + std::to_string(kMaxScenarios) +
                                                      " held-out pairs (each is a full verification run)");
  if (f.rounds < 0 || f.rounds > kMaxRounds)
    throw InputError("--rounds", 0, "--rounds", "must be between 0 and " + std::to_string(kMaxRounds));
  if (f.probe_pairs < 1 || f.probe_pairs > kMaxTuneScenarios)
    throw InputError("--probe-pairs", 0, "--probe-pairs", "must be between 1 and " + std::to_string(kMaxTuneScenarios));
  if (f.dwell != "settle" && f.dwell != "any")
    throw InputError("--dwell", 0, "--dwell", "must be settle or any, not '" + f.dwell + "'");
  options.settle_dwell = f.dwell == "settle";
  options.adversarial.rounds = f.rounds;
  options.adversarial.probe_pairs = f.probe_pairs;
  options.adversarial.seed = f.scenario.seed;
  if (f.scenario.random && *f.scenario.random > kMaxTuneScenarios)
    throw InputError("--random", 0, "--random", "tune takes at most " + std::to_string(kMaxTuneScenarios) +
                                                    " scenarios (each is simulated for every candidate); verify takes more");
  if (f.evaluations < 1) throw InputError("--evaluations", 0, "--evaluations", "must be at least 1");
  options.stage2_evaluations = f.evaluations;
  options.stage2_work = positiveScalarFlag(f.work_budget, "--work-budget", options.stage2_work);
  setTimeBudget(options, positiveScalarFlag(f.time_budget, "--time-budget", options.stage2_cpu_seconds));
  options.max_horizon = positiveScalarFlag(f.max_horizon, "--max-horizon", options.max_horizon);
  options.threads = clampThreads(f.threads, "--threads", stderrLines());
  options.global = !f.no_global;
  options.progress = f.progress.show(true);
  options.on_progress = stderrLines();
  options.on_note = stderrLines();
  if (const auto problem = options.problem()) throw flagError(*problem);  // TuneOptions' rules
  for (const auto& [count, flag] : {std::pair{f.plants, "--plants"}, std::pair{f.tuning_plants, "--tuning-plants"}}) {
    if (!count) continue;
    if (*count < 1 || *count > kMaxTunePlants)
      throw InputError(flag, 0, flag, "must be between 1 and " + std::to_string(kMaxTunePlants));
    if (arm.uncertainty.empty())
      throw InputError(flag, 0, flag,
                       "the arm has no uncertainty (give --payload, --stiffness-tolerance or --mass-tolerance, or an "
                       "uncertainty: block): there is only the nominal plant");
  }
  options.robust.verification_plants = f.plants.value_or(options.robust.verification_plants);
  options.robust.tuning_plants = f.tuning_plants.value_or(options.robust.tuning_plants);
  options.robust.plant_seed = f.plant_seed;
  options.robust.compare_nominal = !f.no_nominal;

  // The held-out workspace sample: seed + 1, over the --workspace box or the joint domain.
  const WorkspaceBox box = resolveWorkspace(f.scenario, arm);
  const std::vector<Scenario> scenarios = resolveScenarioFlags(f.scenario, arm, box);
  options.workspace = box;
  options.held_out_seed = f.scenario.seed + 1;
  std::vector<Scenario> held_out = workspaceSample(box, f.holdout, options.held_out_seed, "held-out:random");
  // Robust tuning simulates every tuning scenario on every tuning plant for each candidate, and
  // verifies every scenario on every verification plant: the products are the budget.
  if (!arm.uncertainty.empty()) {
    const std::size_t tuning_runs = scenarios.size() * options.robust.tuning_plants;
    const std::size_t verification_runs = (scenarios.size() + held_out.size()) * options.robust.verification_plants;
    if (tuning_runs > kMaxRobustTuningRuns)
      throw InputError("--tuning-plants", 0, "--tuning-plants",
                       std::to_string(options.robust.tuning_plants) + " plants × " + std::to_string(scenarios.size()) +
                           " tuning scenarios = " + std::to_string(tuning_runs) + " simulations per candidate; at most " +
                           std::to_string(kMaxRobustTuningRuns) + " (fewer plants or scenarios)");
    if (verification_runs > kMaxRobustVerificationRuns)
      throw InputError("--plants", 0, "--plants",
                       std::to_string(options.robust.verification_plants) + " plants × " +
                           std::to_string(scenarios.size() + held_out.size()) + " scenarios = " +
                           std::to_string(verification_runs) + " verification runs; at most " +
                           std::to_string(kMaxRobustVerificationRuns) + " (use verify --plants for larger sets)");
  }
  // Under mpirun rank 0 tunes and the other ranks serve its simulations (tuner/case_runner.hpp):
  // they build the same plants and run the batches rank 0 sends; rank 0 alone writes and prints.
  // Tuning cannot run in step on every rank: its CPU and wall-clock budgets decide differently.
  ThreadPool pool(options.threads > 0 ? options.threads : threadsPerRank(), stderrLines());
  TaskExecutor executor(pool);
  const TunePlantList plants = tunePlantList(arm, options.model, options.robust);
  // mpirun answers Ctrl-C with SIGTERM to every rank: each rank takes it as Ctrl-C, so the
  // servers' simulations end at their next step, rank 0's batch completes as cancelled and rank 0
  // writes what was finished, as one process does — within the second before mpirun's SIGKILL.
  if (executor.ranks() > 1) interruptOnTermination();
  if (!executor.root()) {
    serveRunRequests(executor, plants.all(), &installInterruptFlag());
    return kSuccess;
  }
  if (executor.ranks() > 1) {
    options.executor = &executor;
    options.plants = &plants;
    if (options.threads == 0) options.threads = threadsPerRank();
    std::cerr << "tune: " << executor.ranks() << " ranks; on Ctrl-C the best gains so far are kept if rank 0 writes "
              << "them before mpirun's SIGKILL (odls_base_sigkill_timeout, 1 s by default)\n";
  }
  const std::string out = checkOutDir(f.output);

  // Ctrl-C: the stage running ends at its next check (a simulation step, a stage-2 candidate),
  // and what was finished is kept: the best gains so far, unverified, written like a result but
  // marked "interrupted" in tune.json; exit 130. A second Ctrl-C ends the process at once.
  options.cancel = &installInterruptFlag();
  const TuneResult result = tune(arm, scenarios, held_out, options);
  executor.endServing();
  restoreInterrupt();  // writing the result is not cut short
  nlohmann::json json = result.toJson();
  json[kRanksKey] = executor.ranks();
  if (!result.interrupted.empty()) return interrupted(f, result, json, scenarios, out);
  if (!result.feasible) {
    emit(f.output, json, result.fullReport());
    throw NoSolution(result.reason);
  }
  // The files first, then stdout: a failed write is then the one JSON object under --json (its
  // error names the file); as text the report is still printed before the error.
  const bool plant_table = result.robustness && result.robustness->plants;
  if (!out.empty()) {
    try {
      makeOutDir(out);
      writeGainSet(out + "/gains.yaml", result.gains);
      writeFileAtomically(out + "/tune.json", jsonText(json) + "\n");
      writeScenarioFile(out + "/scenarios.yaml", result.tuning_scenarios.empty() ? scenarios : result.tuning_scenarios);
      if (!held_out.empty()) writeScenarioFile(out + "/held_out.yaml", held_out);
      if (plant_table) writeFileAtomically(out + "/plants.csv", result.robustness->plants->table());
    } catch (...) {
      if (!f.output.json) emit(f.output, json, result.fullReport());
      throw;
    }
  }
  emit(f.output, json, result.fullReport());
  if (!out.empty())
    std::cerr << "tune: wrote " << out << "/gains.yaml, tune.json, scenarios.yaml"
              << (held_out.empty() ? "" : ", held_out.yaml") << (plant_table ? ", plants.csv" : "") << "\n";
  return kSuccess;
}

const Registrar registrar({40, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<TuneFlags>();
  CLI::App* sub = app.add_subcommand("tune", "find the gains that converge fastest, verified in simulation");
  addArmFlags(sub, flags->arm);
  addSamplingFlags(sub, flags->sampling);
  addUncertaintyFlags(sub, flags->uncertainty);
  sub->add_option("--mode", flags->mode, "strict: impose (a)-(d); relaxed: report them only (default strict)");
  addScenarioFlags(sub, flags->scenario, "seed of --random; held-out scenarios use seed + 1 (default 1)",
                   "a start (with --qd), always part of the tuning set", "a target (with --q0)");
  sub->add_option("--holdout", flags->holdout,
                  "held-out workspace pairs for verification, drawn with --seed + 1 (default 100)");
  sub->add_option("--rounds", flags->rounds,
                  "adversarial workspace rounds: probe fresh pairs, add the slowest, polish (default 2)");
  sub->add_option("--dwell", flags->dwell,
                  "strict: settle = every timer period at least ramp + the slowest inner-loop mode's settle time, so "
                  "that the proof applies; any = the claim says it does not (default any)");
  sub->add_option("--probe-pairs", flags->probe_pairs, "pairs each adversarial round probes (default 24)");
  addLimitFlags(sub, flags->limits, "largest commanded |u_j| on every tuning scenario");
  sub->add_option("--trigger", flags->trigger, "trigger to tune: timer|velocity|either (default timer)");
  sub->add_option("--tol", flags->tol, "convergence tolerance on ‖q − q_d‖∞ [rad] (default 1e-3)");
  sub->add_option("--model", flags->model, "reduced|complete (default reduced)");
  sub->add_option("--alpha", flags->alpha, "use this α (an upper bound) instead of computing a certified one");
  sub->add_option("--surrogate", flags->surrogate, "stage 1 model: dwell|settle (default dwell)");
  sub->add_option("--kp-range", flags->kp_range, "K_P/β range LO:HI, every joint [Nm/rad] (default per joint 0.01 K_i : 4 K_i)");
  sub->add_option("--kd-range", flags->kd_range, "K_D range LO:HI, every joint (default per joint (0.01 : 100)·√(K_i B_i))");
  sub->add_option("--period-range", flags->period_range, "timer period range LO:HI [s] (default 0.3:6)");
  sub->add_option("--ramp-range", flags->ramp_range, "reference ramp range LO:HI [s] (default 0:3; 0:0 = steps)");
  sub->add_option("--threshold-range", flags->threshold_range, "velocity threshold range [rad/s] (default 1e-3:1)");
  sub->add_option("--min-dwell-range", flags->min_dwell_range, "minimum dwell range [s] (default 0.1:3)");
  sub->add_option("--evaluations", flags->evaluations, "simulated candidates per stage-2 driver (default 900)");
  sub->add_option("--work-budget", flags->work_budget,
                  "stage 2's work budget: integrator steps × joints², all runs (default 1.2e8; the same on every "
                  "machine, so the same gains)");
  sub->add_option("--time-budget", flags->time_budget, "the search's CPU-time guard, all threads: stage 2's (default 90, ≈ 45 s on 2 cores); stage 1's and stage 2's wall-time guard follow in proportion (6 s and 288 s to 90). A guard, not the budget: --work-budget ends the search");
  sub->add_option("--duration,--max-horizon", flags->max_horizon, "longest verification horizon per scenario [s] (default 240)");
  sub->add_option("--threads", flags->threads, "simulation threads (default: all cores)");
  sub->add_option("--tuning-plants", flags->tuning_plants,
                  "uncertain arm: plants stage 2 tunes on, the two corners then random ones (default 4)");
  sub->add_option("--plants", flags->plants,
                  "uncertain arm: plants of the verification, the corners then random ones of --plant-seed + 1 (default 8)");
  sub->add_option("--plant-seed", flags->plant_seed, "seed of the random tuning plants (default 1)")
      ->check(seedCheck());
  sub->add_flag("--no-nominal", flags->no_nominal,
                "uncertain arm: skip the nominal optimum (tuned without the uncertainty) reported beside the robust one");
  sub->add_flag("--no-global", flags->no_global, "stage 2 with driver A only (no second basin, no CRS2 global search)");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
