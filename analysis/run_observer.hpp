// What a run tracks at the integrator's accepted steps, in continuous and sampled mode alike:
// divergence, the peaks against the actuator limits, the time saturated, the band of the
// convergence rule (SPEC §2), and the time series when asked for.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/integrator.hpp"
#include "analysis/simulator.hpp"

namespace ejtune {

using State = std::vector<double>;

inline std::string formatTime(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

// Everything a run tracks at the integrator's accepted steps.
class RunObserver {
 public:
  RunObserver(const ElasticJointPlant& plant, const Eigen::VectorXd& q_desired,
           const SimulationOptions& options, SimulationResult& result)
      : n_(plant.dof()), stiffness_(plant.stiffness()), q_desired_(q_desired), options_(options), result_(result) {
    result_.peak_torque = Eigen::VectorXd::Zero(n_);
    result_.peak_demanded_torque = Eigen::VectorXd::Zero(n_);
    result_.peak_deflection = Eigen::VectorXd::Zero(n_);
    result_.peak_speed = Eigen::VectorXd::Zero(n_);
    result_.peak_spring_torque = Eigen::VectorXd::Zero(n_);
    result_.saturated_time = Eigen::VectorXd::Zero(n_);
    result_.limits = {options.torque_limit.size() == n_ ? options.torque_limit : Eigen::VectorXd(),
                      options.speed_limit.size() == n_ ? options.speed_limit : Eigen::VectorXd(),
                      options.spring_torque_limit.size() == n_ ? options.spring_torque_limit : Eigen::VectorXd()};
    result_.series.dof = n_;
  }

  // Returns false when the state has run away.
  bool observe(double t, const State& x, const double* demanded, const double* applied) {
    for (int i = 0; i < 4 * n_; ++i) {
      if (!std::isfinite(x[i])) return fail(t, "non-finite state");
    }
    for (int i = 2 * n_; i < 4 * n_; ++i)
      if (std::abs(x[i]) > options_.runaway_speed) return fail(t, "speed beyond the runaway limit");
    double err_inf = 0.0;
    for (int i = 0; i < n_; ++i) {
      err_inf = std::max(err_inf, std::abs(x[i] - q_desired_[i]));
      result_.peak_demanded_torque[i] = std::max(result_.peak_demanded_torque[i], std::abs(demanded[i]));
      result_.peak_torque[i] = std::max(result_.peak_torque[i], std::abs(applied[i]));
      result_.peak_deflection[i] = std::max(result_.peak_deflection[i], std::abs(x[n_ + i] - x[i]));
      result_.peak_speed[i] = std::max(result_.peak_speed[i], std::abs(x[2 * n_ + i]));
      result_.peak_spring_torque[i] =
          std::max(result_.peak_spring_torque[i], std::abs(stiffness_[i] * (x[n_ + i] - x[i])));
      if (!std::isfinite(demanded[i])) return fail(t, "non-finite torque");
      // Saturated over the step that ends here when it is saturated at its end (the integrator's
      // steps resolve the time to a step length).
      const ActuatorLimits& limits = result_.limits;
      if (limits.torque.size() && std::abs(demanded[i]) > limits.torque[i] && t > last_time_)
        result_.saturated_time[i] += t - last_time_;
      if (result_.limit_exceeded.empty()) {
        const char* which = exceeded(limits.torque, std::abs(demanded[i]), i)            ? "torque"
                            : exceeded(limits.speed, std::abs(x[2 * n_ + i]), i)         ? "speed"
                            : exceeded(limits.spring_torque, result_.peak_spring_torque[i], i) ? "spring torque"
                                                                                               : nullptr;
        if (which) {
          result_.limit_exceeded = std::string(which) + " limit of joint " + std::to_string(i + 1);
          result_.limit_exceeded_time = t;
        }
      }
    }
    last_time_ = t;
    if (err_inf > options_.tolerance)
      settled_since_ = NAN;
    else if (std::isnan(settled_since_))
      settled_since_ = t;
    if (options_.tail_window > 0.0) trackTail(t, err_inf);
    if (options_.record_series) record(t, x, applied);
    return true;
  }

  bool fail(double t, const char* reason) {
    result_.diverged = true;
    result_.divergence_time = t;
    result_.divergence_reason = reason;
    return false;
  }

  double settledSince() const { return settled_since_; }

 private:
  // The largest error over the last tail_window seconds, a monotone queue: an older sample no
  // larger than a newer one can never be the largest again.
  void trackTail(double t, double err_inf) {
    auto& tail = result_.tail;
    while (!tail.empty() && tail.back().second <= err_inf) tail.pop_back();
    tail.emplace_back(t, err_inf);
    while (tail.front().first < t - options_.tail_window) tail.pop_front();
  }

  // Sample k of the run is kept when k is a multiple of the stride; past max_series_points the
  // kept ones are halved (every other) and the stride doubled.
  void record(double t, const State& x, const double* applied) {
    TimeSeries& s = result_.series;
    if (sample_++ % s.stride != 0) return;
    s.time.push_back(t);
    s.state.push_back(Eigen::Map<const Eigen::VectorXd>(x.data(), 4 * n_));
    s.torque.push_back(Eigen::Map<const Eigen::VectorXd>(applied, n_));
    if (s.time.size() <= std::max<std::size_t>(options_.max_series_points, 2)) return;
    std::size_t kept = 0;
    for (std::size_t k = 0; k < s.time.size(); k += 2, ++kept) {
      s.time[kept] = s.time[k];
      s.state[kept] = std::move(s.state[k]);
      s.torque[kept] = std::move(s.torque[k]);
    }
    s.time.resize(kept), s.state.resize(kept), s.torque.resize(kept);
    s.stride *= 2;
  }

  // A relative margin of 1e-9 keeps a peak that sits on its limit (a saturated motor) inside it.
  static bool exceeded(const Eigen::VectorXd& limit, double value, int i) {
    return limit.size() && value > limit[i] * (1.0 + 1e-9);
  }

  int n_;
  Eigen::VectorXd stiffness_;
  double last_time_ = 0.0;
  const Eigen::VectorXd& q_desired_;
  const SimulationOptions& options_;
  SimulationResult& result_;
  double settled_since_ = NAN;
  long sample_ = 0;  ///< samples offered to the series so far
};

/// How close two times must be to count as one [s]: 1e-12 of the time compared (at least of 1 s).
/// Relative to that time, not to the horizon: a 1e8-s horizon must not snap a step near t = 50 s
/// to its target by 1e-4 s, nor make its first minute another simulation than a 60-s run's.
inline double timeTolerance(double t) { return 1e-12 * std::max(1.0, std::abs(t)); }

enum class StepAttempt { accepted, rejected, underflow };

/// One attempted step towards target, clipped to land on it, in both simulators: dt carries the
/// stepper's suggestion (kept unless the step was shortened to land on an event), t snaps to the
/// target it reached; a rejected step shrinks dt, below 1e-14 t it is an underflow.
inline StepAttempt attemptStep(AdaptiveStepper& stepper, const OdeSystem& system, State& x, double& t, double& dt,
                               double target, double max_step, SimulationResult& result) {
  double step = std::min({dt, target - t, max_step});
  const bool clipped = step < dt;
  if (!stepper.tryStep(system, x, t, step)) {
    ++result.rejected_steps;
    dt = step;
    return dt < 1e-14 * std::max(1.0, t) ? StepAttempt::underflow : StepAttempt::rejected;
  }
  ++result.steps;
  dt = clipped ? std::max(dt, step) : step;
  if (std::abs(t - target) <= timeTolerance(target)) t = target;
  return StepAttempt::accepted;
}

/// Whether the run must end before its next step: interrupted, out of steps or out of wall time
/// (SPEC: every loop a user's number can make long has a budget); sets result.stop_reason.
inline bool budgetSpent(const SimulationOptions& options, double t, std::chrono::steady_clock::time_point wall_start,
                        SimulationResult& result) {
  if (options.cancel && options.cancel->load()) {
    result.stop_reason = "interrupted";
    return true;
  }
  if (result.steps >= options.max_steps) {
    // Not a blow-up: the run is cut short and reported as such (neither converged nor diverged).
    result.stop_reason = "step budget reached at t = " + formatTime(t) + " s (" + std::to_string(options.max_steps) +
                         " steps; a stiff or very long run)";
    result.budget_cut = true;
    return true;
  }
  // The clock is read every 256 attempted steps: ~1 ms on the slowest plants.
  if (std::isfinite(options.max_seconds) && ((result.steps + result.rejected_steps) & 255) == 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() > options.max_seconds) {
    result.stop_reason = "time budget of " + formatTime(options.max_seconds) + " s reached at t = " + formatTime(t) +
                         " s (" + std::to_string(result.steps) + " steps)";
    result.budget_cut = true;
    return true;
  }
  return false;
}

/// A stiff run that cannot finish within its step budget (analysis/stiffness.hpp), ended after
/// its probe steps: said in stop_reason and counted as cut by its budget. Returns true when it
/// ends here (a refusal pending and the probe spent).
inline bool refuseRun(const std::string& refusal, SimulationResult& result) {
  if (refusal.empty() || result.steps + result.rejected_steps < kRefusalProbeSteps) return false;
  result.refused = true;
  result.budget_cut = true;
  result.stop_reason = "refused after " + std::to_string(result.steps) + " steps: " + refusal;
  return true;
}

/// Ends a run at its fixed point (analysis/fixed_point.hpp): the rest recorded, and one observation
/// at the horizon's end of the state, which stays as it is (the time series' last sample, the
/// saturated time of the rest when a motor sits on its limit); t is then the horizon's end.
inline void finishAtFixedPoint(const FastForward& rest, RunObserver& observer, const State& x, const double* demanded,
                               const double* applied, double& t, const SimulationOptions& options,
                               SimulationResult& result) {
  result.fast_forward = rest;
  t = options.duration;
  observer.observe(t, x, demanded, applied);
}

/// The end of a run: its final state, and converged when the band held for a whole settle window
/// up to the horizon, up to an early stop that asked for exactly that, or up to where a step or
/// time budget cut the run: what was simulated met the rule, and a budget is no evidence against
/// it (stop_reason still says where the run was cut).
inline void finishRun(const RunObserver& observer, const State& x, double t, const Eigen::VectorXd& q_desired,
                      double settle_window, bool settled_early, const SimulationOptions& options,
                      SimulationResult& result) {
  const int n = static_cast<int>(q_desired.size());
  result.final_time = t;
  result.final_q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  result.final_theta = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
  result.final_error = (q_desired - result.final_q).norm();
  result.torque_limited = options.torque_limit.size() == n &&
                          (result.peak_demanded_torque.array() > options.torque_limit.array() * (1.0 + 1e-12)).any();
  const double since = observer.settledSince();
  if (!result.diverged && !std::isnan(since) && t - since >= settle_window - timeTolerance(t) &&
      (settled_early || result.budget_cut || t >= options.duration - timeTolerance(options.duration))) {
    result.converged = true;
    result.convergence_time = since;
  }
}

}  // namespace ejtune
