#include "analysis/simulation_result.hpp"
#include "tuner/scenario_run.hpp"

#include <algorithm>
#include <sstream>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"

namespace ejtune {

ScenarioOutcome runScenario(const ElasticJointPlant& plant, const GainSet& set,
                            const Scenario& scenario, const RunSettings& settings) {
  SimulationOptions options;
  options.tolerance = settings.tolerance;
  options.trigger = set.trigger;
  options.sampling = settings.sampling;
  options.torque_limit = settings.limits.torque;
  options.speed_limit = settings.limits.speed;
  options.spring_torque_limit = settings.limits.spring_torque;
  options.stop_on_limit = settings.stop_on_limit;
  options.absolute_tolerance = settings.absolute_tolerance;
  options.relative_tolerance = settings.relative_tolerance;
  options.integrator = settings.integrator;
  options.cancel = settings.cancel;
  options.stop_when_converged = settings.stop_when_converged;
  options.converge_by = settings.converge_by;
  options.max_seconds = settings.max_seconds;
  const double window = settleWindow(set.trigger, true);
  const Eigen::VectorXd x0 = plant.restingState(scenario.q0);

  ScenarioOutcome outcome;
  outcome.scenario = scenario;
  double horizon = std::min(settings.max_horizon, std::max(settings.min_horizon, 3.0 * window));
  long steps = 0;
  for (;;) {
    options.duration = horizon;
    // A candidate that needs far more steps than a sensible one is stiff or running away: stop it
    // as diverged ("integration budget exhausted") instead of paying for it.
    if (settings.max_steps_per_second > 0.0)
      options.max_steps = static_cast<long>(settings.max_steps_per_second * horizon) + 1000;
    IterativeController controller = set.controller(scenario.qd);
    const SimulationResult r = simulate(plant, controller, x0, scenario.qd, options);
    steps += r.steps;
    outcome.converged = r.converged;
    outcome.diverged = r.diverged;
    outcome.convergence_time = r.convergence_time;
    outcome.divergence_time = r.divergence_time;
    outcome.divergence_reason = r.divergence_reason;
    outcome.stop_reason = r.stop_reason;
    outcome.updates = r.updateCount();
    outcome.iterations = 0;
    if (r.convergence_time) {
      outcome.iterations = 1;
      for (const auto& u : r.updates) outcome.iterations += u.time <= *r.convergence_time ? 1 : 0;
    }
    outcome.peak_torque = r.peak_torque;
    outcome.peak_demanded_torque = r.peak_demanded_torque;
    outcome.peak_deflection = r.peak_deflection;
    outcome.peak_speed = r.peak_speed;
    outcome.peak_spring_torque = r.peak_spring_torque;
    outcome.saturated_time = r.saturated_time;
    outcome.limit_exceeded = r.limit_exceeded;
    outcome.final_error = r.final_error;
    outcome.last_update_error = r.updates.empty() ? 0.0 : r.updates.back().error;
    outcome.cut_off = r.cut_off;
    outcome.horizon = r.cut_off ? r.final_time : horizon;
    const bool cancelled = settings.cancel && settings.cancel->load();
    if (r.converged || r.diverged || r.cut_off || !r.stop_reason.empty() || cancelled || !settings.adaptive ||
        horizon >= settings.max_horizon)
      break;
    // Still within the band at the end but not yet for a whole window: just long enough to
    // decide; else twice as long.
    const double inf_error = (scenario.qd - r.final_q).cwiseAbs().maxCoeff();
    const double next = inf_error <= settings.tolerance ? horizon + window : 2.0 * horizon;
    horizon = std::min(settings.max_horizon, next);
  }
  outcome.steps = steps;
  // The simulator's margin: a peak that sits on its limit is within it.
  const ActuatorLimits& limits = settings.limits;
  const double torque = limitExcess(outcome.peak_demanded_torque, limits.torque);
  const double speed = limitExcess(outcome.peak_speed, limits.speed);
  const double spring = limitExcess(outcome.peak_spring_torque, limits.spring_torque);
  outcome.within_torque_limit = !(torque > 1e-9);
  outcome.within_speed_limit = !(speed > 1e-9);
  outcome.within_spring_torque_limit = !(spring > 1e-9);
  outcome.limit_excess = std::max({torque, speed, spring});
  if (limits.speed.size() == scenario.qd.size())
    outcome.min_time = ((scenario.qd - scenario.q0).cwiseAbs().array() / limits.speed.array()).maxCoeff();
  return outcome;
}

nlohmann::json ScenarioOutcome::toJson() const {
  auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  nlohmann::json j = {{"q0", toJsonArray(scenario.q0)},
                      {"qd", toJsonArray(scenario.qd)},
                      {"origin", scenario.origin},
                      {"held_out", held_out},
                      {"converged", converged},
                      {"convergence_time", optional(convergence_time)},
                      {"iterations", iterations},
                      {"updates", updates},
                      {"diverged", diverged},
                      {"peak_torque", toJsonArray(peak_torque)},
                      {"peak_demanded_torque", toJsonArray(peak_demanded_torque)},
                      {"within_torque_limit", within_torque_limit},
                      {"peak_speed", toJsonArray(peak_speed)},
                      {"within_speed_limit", within_speed_limit},
                      {"peak_spring_torque", toJsonArray(peak_spring_torque)},
                      {"within_spring_torque_limit", within_spring_torque_limit},
                      {"saturated_time", toJsonArray(saturated_time)},
                      {"within_limits", withinLimits()},
                      {"min_time", optional(min_time)},
                      {"time_ratio", min_time && convergence_time && *min_time > 0
                                         ? nlohmann::json(*convergence_time / *min_time)
                                         : nlohmann::json()},
                      {"peak_deflection", toJsonArray(peak_deflection)},
                      {"final_error", final_error},
                      {"horizon", horizon},
                      {"steps", steps}};
  if (diverged) {
    j["divergence_time"] = optional(divergence_time);
    j["divergence_reason"] = divergence_reason;
  }
  if (!stop_reason.empty()) j["stop_reason"] = stop_reason;
  if (cut_off) j["cut_off"] = true;
  return j;
}

std::string ScenarioOutcome::briefReport() const {
  std::ostringstream s;
  auto vec = [&](const Eigen::VectorXd& v, int precision) {
    std::ostringstream o;
    o.precision(precision);
    o << "[";
    for (int i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
    return o.str() + "]";
  };
  s << (held_out ? "held-out " : "") << "q0 " << vec(scenario.q0, 4) << " -> qd " << vec(scenario.qd, 4) << ": ";
  if (diverged)
    s << "diverged at t = " << divergence_time.value_or(horizon) << " s (" << divergence_reason << ")";
  else if (converged)
    s << "converged at t = " << *convergence_time << " s after " << iterations << " iterations";
  else if (!stop_reason.empty())
    s << "stopped early: " << stop_reason;
  else if (cut_off)
    s << "still outside the band at t = " << horizon << " s, past the cut-off";
  else
    s << "not converged within " << horizon << " s (final error " << final_error << " rad)";
  s << "; peak torque " << vec(peak_demanded_torque, 4) << " Nm" << (within_torque_limit ? "" : " ABOVE THE LIMIT")
    << ", link speed " << vec(peak_speed, 3) << " rad/s" << (within_speed_limit ? "" : " ABOVE THE LIMIT")
    << ", spring torque " << vec(peak_spring_torque, 4) << " Nm" << (within_spring_torque_limit ? "" : " ABOVE THE LIMIT")
    << ", peak deflection " << vec(peak_deflection, 3) << " rad";
  return s.str();
}

}  // namespace ejtune
