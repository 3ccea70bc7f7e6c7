// What a workspace sample says about a gain set (SPEC §5, §8 "workspace"): converged n of N
// pairs, the 95 % upper confidence bound on the probability that a pair of the workspace fails
// (Clopper–Pearson, one-sided: with 0 failures in N it is 1 − 0.05^(1/N) ≈ 3/N), and the median,
// 90th percentile and worst convergence time over the pairs that converged.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/actuator_limits.hpp"
#include "tuner/scenario_run.hpp"

namespace ejtune {

/// The one-sided 95 % Clopper–Pearson upper bound on a failure probability from `failures` of
/// `trials` (1 when trials = 0): the p at which P(X ≤ failures | trials, p) = 0.05.
double failureUpperBound95(int failures, int trials);

/// The q-quantile (0 ≤ q ≤ 1) of values, by linear interpolation between order statistics
/// (the "type 7" rule of R and NumPy's default). Empty for no values.
std::optional<double> quantile(std::vector<double> values, double q);

struct WorkspaceSummary {
  int pairs = 0;
  int converged = 0;
  int within_limits = 0;
  double failure_bound_95 = 1.0;
  std::optional<double> median_time, p90_time, worst_time;  ///< over the converged pairs
  std::uint64_t seed = 0;
  std::string source = "joint domain";  ///< the box the pairs were drawn from
  /// Peaks over every pair: demanded torque and link speed per joint (the unbounded-actuator warning).
  Eigen::VectorXd peak_demanded_torque, peak_speed;

  /// SPEC §8: {"pairs", "converged", "failure_bound_95", "median_time", "p90_time", "worst_time", "seed", ..}.
  nlohmann::json toJson() const;
  std::string briefReport() const;
};

/// The summary of the outcomes of one workspace sample (drawn with `seed` from `source`).
WorkspaceSummary summarizeWorkspace(const std::vector<ScenarioOutcome>& outcomes, std::uint64_t seed,
                                    const std::string& source);

/// The warning for gains tuned without torque or speed limits (issue 21): they assume unbounded
/// actuators; the peaks they reach on the sample and the flags that bound them. Empty when the
/// arm declares both limits.
std::optional<std::string> unboundedActuatorWarning(const ActuatorLimits& limits, const WorkspaceSummary& sample);

}  // namespace ejtune
