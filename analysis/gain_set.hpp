// A complete controller setting: gains, γ, the update trigger and the reference ramp. `tune
// --out` writes one as YAML; `simulate`, `verify` and `check` read it with `--gains FILE`.
#pragma once

#include <optional>
#include <string>

#include "controller/iterative_controller.hpp"
#include "controller/update_trigger.hpp"
#include "model/option_problem.hpp"

namespace ejtune {

struct GainSet {
  IterativeGains gains;
  std::optional<double> gamma;  ///< γ, the design number of conditions (a), (d)
  UpdateTrigger trigger;
  double ramp = 0.0;            ///< reference ramp S [s], 0 = a step
  Eigen::VectorXd ramp_speed;   ///< V_j [rad/s]: each ramp stretched to keep its peak speed ≤ V_j (empty: none)
  /// The controller the set was tuned for (gains file `controller:`; rate 0: continuous time);
  /// empty when the file does not say. Informational: runs use the arm's controller.
  std::optional<Sampling> sampling;

  /// The first value out of its domain (K_P > 0, K_D ≥ 0, β > 0, γ finite, T ≥ 1 ms, thr > 0,
  /// min_dwell ≥ 0, ramp ≥ 0, V_j > 0), with the flag that sets it; nullopt when all are in.
  std::optional<OptionProblem> problem() const;
  /// Throws InputError("GainSet", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "GainSet"); }

  /// The controller this set describes, on its way to q_desired.
  IterativeController controller(const Eigen::VectorXd& q_desired) const {
    return IterativeController(gains, q_desired, ramp, ramp_speed);
  }
};

/// Reads a gains file (keys: kp, kd, beta, gamma, trigger, period, threshold, min_dwell, ramp,
/// ramp_speed, controller).
/// Vectors must have n entries (a single number is broadcast). Throws InputError.
GainSet readGainSet(const std::string& path, int n);

/// Writes a gains file that readGainSet accepts.
void writeGainSet(const std::string& path, const GainSet& set);

}  // namespace ejtune
