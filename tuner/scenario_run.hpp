// One gain set on one scenario in the full simulator, with a horizon long enough for "converged"
// (SPEC §2: ‖q − q_d‖∞ ≤ tol held for max(2T, 2 s) past t_c) to be decided: the run is repeated
// with a longer horizon while it has neither converged nor diverged, up to a cap.
#pragma once

#include <atomic>
#include <limits>
#include "model/actuator_limits.hpp"
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "analysis/gain_set.hpp"
#include "analysis/integrator.hpp"
#include "model/elastic_plant.hpp"
#include "tuner/scenario_set.hpp"

namespace ejtune {

struct RunSettings {
  double tolerance = 1e-3;          ///< convergence band on ‖q − q_d‖∞ [rad]
  ActuatorLimits limits;            ///< the motors saturate at the torque limit; every peak is checked
  bool stop_on_limit = false;       ///< end a run at the end of the iteration that broke a limit (searches)
  double min_horizon = 10.0;        ///< first horizon tried [s] (at least three settle windows)
  double max_horizon = 240.0;       ///< longest horizon [s]; not converged by then = not converged
  bool adaptive = true;             ///< lengthen the horizon until converged is decided
  double absolute_tolerance = 1e-9; ///< integrator
  double relative_tolerance = 1e-9; ///< integrator
  Integrator integrator = Integrator::rkf78;  ///< the stepper (analysis/integrator.hpp)
  double max_steps_per_second = 0.0; ///< integrator budget per simulated second (0: the simulator's)
  bool stop_when_converged = false; ///< end each run once converged is decided (SimulationOptions)
  double converge_by = std::numeric_limits<double>::infinity();  ///< SimulationOptions::converge_by
  const std::atomic<bool>* cancel = nullptr;
  /// Wall-clock budget of one run [s] (issue 15): a stiff plant (K = 1e12) ends as a stopped run,
  /// not an hours-long verification; real runs take well under a second.
  double max_seconds = 120.0;
  /// The robot's digital controller (SPEC §2): with a rate the runs are sampled.
  Sampling sampling;
};

struct ScenarioOutcome {
  Scenario scenario;
  bool held_out = false;                   ///< not seen by the tuner
  bool converged = false;
  bool diverged = false;
  std::optional<double> convergence_time;  ///< t_c [s]
  std::optional<double> divergence_time;
  std::string divergence_reason;
  std::string stop_reason;                 ///< the run ended early without diverging (step budget, interrupt)
  bool cut_off = false;                    ///< outside the band past RunSettings::converge_by (horizon: where it ended)
  int iterations = 0;       ///< iterations up to t_c, the one it converged in included
  long updates = 0;         ///< updates over the whole horizon, fast-forwarded ones included
  Eigen::VectorXd peak_torque;            ///< max |u_j| applied
  Eigen::VectorXd peak_demanded_torque;   ///< max |u_j| commanded (before saturation)
  Eigen::VectorXd peak_deflection;        ///< max |θ_j − q_j|
  Eigen::VectorXd peak_speed;             ///< max |q̇_j|
  Eigen::VectorXd peak_spring_torque;     ///< max |K_j δ_j|
  Eigen::VectorXd saturated_time;         ///< time the demanded |u_j| was above the torque limit [s]
  bool within_torque_limit = true;        ///< commanded peak ≤ the limit (true when no limit)
  bool within_speed_limit = true;         ///< link speed peak ≤ the limit (true when no limit)
  bool within_spring_torque_limit = true; ///< spring torque peak ≤ the limit (true when no limit)
  /// The largest peak/limit − 1 over the three limits and the joints (−inf without limits).
  double limit_excess = -std::numeric_limits<double>::infinity();
  std::string limit_exceeded;             ///< the first limit broken, as the simulator names it
  /// With a speed limit: t_min = max_j |q_d,j − q_0,j| / V_j, the shortest time the move can take.
  std::optional<double> min_time;
  bool withinLimits() const { return within_torque_limit && within_speed_limit && within_spring_torque_limit; }
  double final_error = 0.0;               ///< ‖q_d − q‖₂ at the end
  double last_update_error = 0.0;         ///< ‖q_d − q‖₂ just before the last update (0 if none)
  double horizon = 0.0;                   ///< the horizon of the deciding run [s]
  long steps = 0;                         ///< integrator steps, all runs of the scenario

  nlohmann::json toJson() const;
  std::string briefReport() const;
};

/// Runs `set` on `scenario` (initial state at rest at q0, θ0 = q0 + K⁻¹g(q0)). Thread-safe.
ScenarioOutcome runScenario(const ElasticJointPlant& plant, const GainSet& set,
                            const Scenario& scenario, const RunSettings& settings);

}  // namespace ejtune
