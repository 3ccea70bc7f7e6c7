// The closed-loop simulator: plant + controller + update trigger, integrated by Boost.Odeint
// with an adaptive, error-controlled Runge–Kutta–Fehlberg 7(8) stepper. Each update is hit
// exactly (steps are clipped to end on it) and the integration restarts there, since the control
// jumps. A run that blows up is a result (diverged, with its time), never an exception.
#pragma once

#include <atomic>
#include <limits>
#include <optional>

#include "controller/controller.hpp"
#include "controller/sampling.hpp"
#include "analysis/integrator.hpp"
#include "analysis/simulation_result.hpp"
#include "controller/update_trigger.hpp"
#include "model/elastic_plant.hpp"
#include "model/option_problem.hpp"

namespace ejtune {

struct SimulationOptions {
  double duration = 12.0;       ///< horizon [s]
  double tolerance = 1e-3;      ///< convergence: ‖q − q_d‖∞ ≤ tolerance [rad]
  UpdateTrigger trigger;        ///< when iterations end (learning controllers only)
  /// The robot's digital controller (SPEC §2): with a rate, the iterative controller runs sampled
  /// (analysis/sampled_simulator.hpp); baselines and rate 0 run the continuous-time law.
  Sampling sampling;
  double absolute_tolerance = 1e-9;  ///< integrator, per state component (final q good to ~1e-10 rad on the seed runs)
  double relative_tolerance = 1e-9;  ///< integrator
  double max_step = 0.05;       ///< largest integration step [s]
  /// The stepper (analysis/integrator.hpp). rkf78 is right for every arm; dop853 reaches the same
  /// update errors with fewer evaluations where elastic modes bound the step (README "simulate").
  Integrator integrator = Integrator::rkf78;
  /// A run the estimate at its start finds stiff (analysis/stiffness.hpp) goes to rosenbrock4,
  /// said in SimulationResult::stiffness. false: integrator as given, and a stiff run whose
  /// explicit steps would pass max_steps is refused up front (InputError naming --integrator).
  bool choose_stiff_integrator = true;
  Eigen::VectorXd torque_limit; ///< |u_j| ≤ L_j when not empty (the motor saturates)
  /// Reported, not enforced (SPEC §2 "Actuator limits"): the run measures its peaks against them.
  Eigen::VectorXd speed_limit;          ///< |q̇_j| ≤ V_j [rad/s] when not empty
  Eigen::VectorXd spring_torque_limit;  ///< |K_j δ_j| ≤ S_j [Nm] when not empty
  /// For searches: once a peak is above its limit (demanded torque, link speed, spring torque),
  /// the candidate is out; the run goes on to the end of that iteration, so that the excess of
  /// the move that broke the limit is measured, then ends with stop_reason "limit exceeded".
  bool stop_on_limit = false;
  bool record_series = false;   ///< keep the time series (for CSV and figures)
  /// The series keeps at most this many samples (issue 25: a horizon of 1e5 s kept gigabytes): past
  /// it every other sample is dropped and from then on every 2nd (4th, ...) accepted step kept,
  /// evenly over the run; TimeSeries::stride says which.
  std::size_t max_series_points = 200'000;
  /// > 0: the run keeps what the largest ‖q − q_d‖∞ over its last tail_window seconds needs
  /// (SimulationResult::tailError), without the series.
  double tail_window = 0.0;
  double runaway_speed = 1e4;   ///< |q̇|, |θ̇| beyond this [rad/s] is a runaway: diverged
  long max_steps = 20'000'000;  ///< integration budget; exhausting it ends the run (stop_reason), not diverged
  /// Wall-clock budget [s]: a stiff or endless run (K = 1e12, K_D = 1e9, a horizon of 1e9 s) ends
  /// here as a result whose stop_reason says so, instead of running for hours.
  double max_seconds = std::numeric_limits<double>::infinity();
  /// End the run as soon as it is converged in the sense of SPEC §2 for a horizon ending now
  /// (‖q − q_d‖∞ ≤ tolerance for a whole settle window): what a run of exactly that horizon would
  /// report. A search that only needs t_c stops paying for the rest of the horizon; final_time then
  /// says where the run ended.
  bool stop_when_converged = false;
  /// A search that ranks candidates needs no run whose t_c is later than this [s]: past it, the
  /// run ends at the first step outside the band (its t_c is then certainly later) and reports
  /// cut_off. A run with t_c ≤ converge_by is simulated exactly as without it.
  double converge_by = std::numeric_limits<double>::infinity();
  /// Once the run sits at its fixed point, finish the horizon without integrating it
  /// (analysis/fixed_point.hpp, SimulationResult::fast_forward). Off: every second is simulated.
  bool fast_forward = true;
  const std::atomic<bool>* cancel = nullptr;  ///< set to stop early (Ctrl-C); the run so far is kept

  /// The first option out of its domain (simulation_options.cpp), named with its flag.
  std::optional<OptionProblem> problem() const;
  /// Throws InputError("SimulationOptions", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "SimulationOptions"); }
};

/// Runs controller on plant from x0 (4N state) towards q_desired.
SimulationResult simulate(const ElasticJointPlant& plant, Controller& controller,
                          const Eigen::VectorXd& x0, const Eigen::VectorXd& q_desired,
                          const SimulationOptions& options);

/// How long past t_c the horizon must reach for a run to count as converged (SPEC §2): two
/// update periods or 2 s, whichever is longer.
double settleWindow(const UpdateTrigger& trigger, bool learns);

}  // namespace ejtune
