// What a closed-loop run produced (SPEC §2 "Converged", §8 simulate), and how it prints itself.
#pragma once

#include <nlohmann/json.hpp>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "analysis/stiffness.hpp"
#include "controller/sampling.hpp"
#include "model/actuator_limits.hpp"

namespace ejtune {

/// One end of iteration: the state just before the update and what was learned there.
struct UpdateRecord {
  double time = 0.0;
  Eigen::VectorXd q, theta;   ///< at the end of the iteration (just before the update)
  Eigen::VectorXd u;          ///< u_i, the new feed-forward
  Eigen::VectorXd theta_d;    ///< θ_{d,i}, the new motor reference
  double error = 0.0;         ///< ‖q_d − q‖₂ just before the update
};

/// The rest of a horizon that was not integrated (analysis/fixed_point.hpp): from `from` the run
/// sat at its fixed point, so each later iteration repeats the last simulated one. The updates
/// that would have come are at from + k·period (k = 1..updates), each with the record of the
/// update at `from` (the last of SimulationResult::updates) but its time.
struct FastForward {
  double from = 0.0;         ///< the update where the run was found at its fixed point [s]
  double period = 0.0;       ///< the iteration length of the rest [s]
  long updates = 0;          ///< updates in the fast-forwarded part
  double last_update = 0.0;  ///< the time of the last of them (`from` when none) [s]
  double deviation = 0.0;    ///< max_j of |q_j − q_d,j| and |θ_j − θ*_j| at `from` [rad]
  double resolution = 0.0;   ///< the largest position resolution the test allowed at `from` [rad]
};

/// Samples at the integrator's accepted steps (and twice at an update: before and after). A
/// fast-forwarded run adds one sample at the end of the horizon: the constant state of the rest.
struct TimeSeries {
  int dof = 0;
  long stride = 1;  ///< every stride-th sample kept (1: all; SimulationOptions::max_series_points)
  std::vector<double> time;
  std::vector<Eigen::VectorXd> state;   ///< [q, θ, q̇, θ̇]
  std::vector<Eigen::VectorXd> torque;  ///< applied u
  /// Writes t, q, θ, q̇, θ̇, u, δ = θ − q and ‖q − q_d‖₂ as CSV.
  void writeCsv(const std::string& path, const Eigen::VectorXd& q_desired) const;
};

struct SimulationResult {
  std::string controller;
  Sampling sampling;                        ///< the digital controller it ran as (rate 0: continuous time)
  std::vector<UpdateRecord> updates;        ///< the simulated updates (the rest: fast_forward)
  std::optional<FastForward> fast_forward;  ///< set when the end of the horizon was not integrated
  /// Every update of the horizon: the simulated ones and the fast-forwarded ones.
  long updateCount() const { return static_cast<long>(updates.size()) + (fast_forward ? fast_forward->updates : 0); }
  double final_time = 0.0;
  Eigen::VectorXd final_q, final_theta;
  double final_error = 0.0;                 ///< ‖q_d − q‖₂ at the end
  bool converged = false;
  std::optional<double> convergence_time;   ///< t_c (SPEC §2), when converged
  bool diverged = false;
  std::optional<double> divergence_time;
  std::string divergence_reason;
  std::string stop_reason;                  ///< set when the run ended before the horizon without diverging
  /// The step or the time budget ended the run (stop_reason says which, and where). A run the band
  /// held for a whole settle window before the cut is still converged, with its t_c.
  bool budget_cut = false;
  bool cut_off = false;                     ///< ended early, out of the band past SimulationOptions::converge_by
  Eigen::VectorXd peak_torque;              ///< max |u_j| applied over the run
  Eigen::VectorXd peak_demanded_torque;     ///< max |u_j| before any torque limit
  bool torque_limited = false;              ///< the limit clipped u at some point
  Eigen::VectorXd peak_deflection;          ///< max |θ_j − q_j|
  Eigen::VectorXd peak_speed;               ///< max |q̇_j| (link)
  Eigen::VectorXd peak_spring_torque;       ///< max |K_j (θ_j − q_j)|
  Eigen::VectorXd saturated_time;           ///< time with |u_j| demanded above the torque limit [s]
  ActuatorLimits limits;                    ///< the limits the run measured its peaks against
  std::string limit_exceeded;               ///< the first limit a peak went above ("" when none)
  std::optional<double> limit_exceeded_time;
  /// Every peak within its limit (true where there is no limit).
  bool withinLimits() const { return limit_exceeded.empty(); }
  long steps = 0, rejected_steps = 0;
  std::string integrator;                   ///< the stepper that ran ("rkf78", "dop853", "rosenbrock4")
  /// Set when the start's estimate found the run stiff: why, and what an explicit run would cost.
  std::optional<StiffnessEstimate> stiffness;
  /// Refused: the stiff run's explicit steps would pass the step budget; it ended after its probe
  /// steps (stop_reason says why, budget_cut is set; analysis/stiffness.hpp).
  bool refused = false;
  TimeSeries series;                        ///< filled when asked for
  /// With SimulationOptions::tail_window: the samples (t, ‖q − q_d‖∞) that can be the largest error
  /// over a window reaching to the end of the run, later ones smaller (a monotone queue).
  std::deque<std::pair<double, double>> tail;
  /// The largest ‖q − q_d‖∞ at the accepted steps from `from` on, `from` no earlier than the
  /// tail window before the run's end (0 when there is none): what the series would say.
  double tailError(double from) const;

  /// SPEC §8: updates, final, converged, convergence_time, diverged, peak_torque (+ extras).
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
  /// One line per joint: the peaks beside their limits, and the time saturated.
  std::string peaksReport() const;
};

/// {"torque": [..]|null, "speed": .., "spring_torque": ..}.
nlohmann::json limitsJson(const ActuatorLimits& limits);

/// Serialises an Eigen vector as a JSON array.
nlohmann::json toJsonArray(const Eigen::VectorXd& v);

}  // namespace ejtune
