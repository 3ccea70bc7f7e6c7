// Verification (SPEC §5, §8 verify): the full simulator on every scenario — the tuning set and,
// for `tune`, scenarios the tuner never saw — and what came out: which converged, how fast,
// peak torques and deflections.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/option_problem.hpp"
#include "model/progress_line.hpp"
#include "tuner/scenario_run.hpp"
#include "parallel/task_executor.hpp"
#include "parallel/thread_pool.hpp"

namespace ejtune {

struct VerificationOptions {
  RunSettings run;       ///< tolerance, torque limit, horizons, integrator
  bool progress = false; ///< one line per scenario to on_progress
  /// With progress: receives each line ("verify: ...", "verify: plant 3: ..." for plants), called
  /// serialized, from pool threads. Unset: no lines.
  ProgressLine on_progress;

  /// The first option out of its domain, named with its flag (tolerance, horizon, limits).
  std::optional<OptionProblem> problem() const;
  /// Throws InputError("VerificationOptions", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "VerificationOptions"); }
};

/// Counts and times over a group of scenario outcomes.
struct VerificationSummary {
  int scenarios = 0;
  int converged = 0;
  int within_torque_limit = 0;
  int within_limits = 0;             ///< every peak within every limit
  std::optional<double> worst_time_ratio;  ///< largest t_c / t_min (with a speed limit, all converged)
  std::optional<double> worst_time;  ///< largest t_c; empty unless every scenario converged
  std::optional<double> mean_time;   ///< mean t_c; empty unless every scenario converged
  bool allConverged() const { return scenarios > 0 && converged == scenarios; }
  bool allWithinLimit() const { return within_torque_limit == scenarios; }
  bool allWithinLimits() const { return within_limits == scenarios; }
  nlohmann::json toJson() const;
};

VerificationSummary summarize(const std::vector<ScenarioOutcome>& outcomes);

struct VerificationResult {
  std::vector<ScenarioOutcome> outcomes;  ///< one per scenario, tuning ones first
  ActuatorLimits limits;                  ///< the limits checked
  double tolerance = 1e-3;
  double seconds = 0.0;                   ///< wall time

  VerificationSummary all() const { return summarize(outcomes); }
  VerificationSummary tuning() const;    ///< outcomes with held_out == false
  VerificationSummary heldOut() const;   ///< outcomes with held_out == true

  /// SPEC §8: {"scenarios", "converged", "worst_time", "mean_time", "per_scenario": [...], ...}.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// Simulates `set` on `tuning` and `held_out` scenarios, one pool task per scenario.
VerificationResult verifyGains(const ElasticJointPlant& plant, const GainSet& set,
                               const std::vector<Scenario>& tuning, const std::vector<Scenario>& held_out,
                               const VerificationOptions& options, ThreadPool& pool);

/// The same on an executor's ranks and threads, one task per scenario (collective under mpirun;
/// progress on rank 0).
VerificationResult verifyGains(const ElasticJointPlant& plant, const GainSet& set,
                               const std::vector<Scenario>& tuning, const std::vector<Scenario>& held_out,
                               const VerificationOptions& options, TaskExecutor& executor);

/// A scenario's outcome as bytes and back, every field (MessagePack), to cross between ranks.
TaskCodec<ScenarioOutcome> scenarioOutcomeCodec();

}  // namespace ejtune
