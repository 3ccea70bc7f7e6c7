#include "analysis/simulator.hpp"

#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ejtune {

namespace odeint = boost::numeric::odeint;

double settleWindow(const UpdateTrigger& trigger, bool learns) {
  if (!learns) return 2.0;
  const double period = trigger.kind == UpdateTrigger::Kind::velocity ? trigger.min_dwell : trigger.period;
  return std::max(2.0, 2.0 * period);
}

namespace {

using State = std::vector<double>;

std::string formatTime(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

// Everything a run tracks at the integrator's accepted steps.
class Observer {
 public:
  Observer(const ElasticJointPlant& plant, const Eigen::VectorXd& q_desired,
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
    if (options_.record_series) {
      result_.series.time.push_back(t);
      result_.series.state.push_back(Eigen::Map<const Eigen::VectorXd>(x.data(), 4 * n_));
      result_.series.torque.push_back(Eigen::Map<const Eigen::VectorXd>(applied, n_));
    }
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
};

}  // namespace

SimulationResult simulate(const ElasticJointPlant& plant, Controller& controller,
                          const Eigen::VectorXd& x0, const Eigen::VectorXd& q_desired,
                          const SimulationOptions& options) {
  const int n = plant.dof();
  const int nz = controller.integratorStates();
  const bool limited = options.torque_limit.size() == n;
  SimulationResult result;
  result.controller = controller.name();

  State x(4 * n + nz, 0.0);
  State last_good;  // the state before the current step
  Eigen::Map<Eigen::VectorXd>(x.data(), 4 * n) = x0;
  std::vector<double> demanded(n), applied(n);

  // u = sat(controller(t, x)); demanded keeps the unsaturated value for the report.
  auto control = [&](double t, const double* s) {
    controller.torque(t, s, nz ? s + 4 * n : nullptr, demanded.data());
    for (int i = 0; i < n; ++i)
      applied[i] = limited ? std::clamp(demanded[i], -options.torque_limit[i], options.torque_limit[i])
                           : demanded[i];
  };
  auto system = [&](const State& s, State& ds, double t) {
    control(t, s.data());
    plant.derivatives(s.data(), applied.data(), ds.data());
    if (nz) controller.integratorDerivative(t, s.data(), s.data() + 4 * n, ds.data() + 4 * n);
  };

  const OdeSystem ode_system = system;
  const auto stepper = makeStepper(options.integrator, options.absolute_tolerance, options.relative_tolerance);
  Observer observer(plant, q_desired, options, result);

  const auto wall_start = std::chrono::steady_clock::now();
  double t = 0.0;
  controller.start(t, x.data());
  control(t, x.data());
  observer.observe(t, x, demanded.data(), applied.data());
  stepper->restart(ode_system, x, t);

  const bool learns = controller.learns();
  const UpdateTrigger& trigger = options.trigger;
  const double inf = std::numeric_limits<double>::infinity();
  double iteration_start = 0.0;
  // A speed-limited ramp (SPEC §2) that lasts longer than its nominal S stretches its iteration
  // by as much, so the update never comes in the middle of the move.
  double stretch = controller.iterationStretch();
  double next_timer = (learns && trigger.hasTimer()) ? trigger.period + stretch : inf;
  double dt = 1e-4;
  const double time_eps = 1e-12 * std::max(1.0, options.duration);
  bool settled_early = false;  // stop_when_converged ended the run

  while (t < options.duration - time_eps && !result.diverged) {
    if (options.cancel && options.cancel->load()) {
      result.stop_reason = "interrupted";
      break;
    }
    if (result.steps >= options.max_steps) {
      // Not a blow-up: the run is cut short and reported as such (neither converged nor diverged).
      result.stop_reason = "step budget reached at t = " + formatTime(t) + " s (" + std::to_string(options.max_steps) +
                           " steps; a stiff or very long run)";
      break;
    }
    // The clock is read every 256 attempted steps: ~1 ms on the slowest plants.
    if (std::isfinite(options.max_seconds) && ((result.steps + result.rejected_steps) & 255) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() > options.max_seconds) {
      result.stop_reason = "time budget of " + formatTime(options.max_seconds) + " s reached at t = " + formatTime(t) +
                           " s (" + std::to_string(result.steps) + " steps)";
      break;
    }
    const double target = std::min(options.duration, next_timer);
    double step = std::min({dt, target - t, options.max_step});
    const bool clipped = step < dt;
    last_good = x;
    const double t_last_good = t;
    if (!stepper->tryStep(ode_system, x, t, step)) {
      ++result.rejected_steps;
      dt = step;
      if (dt < 1e-14 * std::max(1.0, t)) observer.fail(t, "step size underflow");
      continue;
    }
    ++result.steps;
    // Keep the controller's suggestion unless this step was shortened to land on an event.
    dt = clipped ? std::max(dt, step) : step;
    if (std::abs(t - target) <= time_eps) t = target;
    control(t, x.data());
    if (!observer.observe(t, x, demanded.data(), applied.data())) {
      // Odeint accepts a step whose error estimate is NaN; report the last finite state.
      x = last_good;
      t = t_last_good;
      break;
    }

    const double since = observer.settledSince();
    if (t > options.converge_by && std::isnan(since)) {
      result.cut_off = true;
      break;
    }
    if (options.stop_when_converged && !std::isnan(since) && t - since >= settleWindow(trigger, learns) - time_eps) {
      settled_early = true;
      break;
    }
    const bool out_of_limits = options.stop_on_limit && !result.limit_exceeded.empty();
    if (out_of_limits && !learns) {
      result.stop_reason = "limit exceeded";
      break;
    }
    if (!learns || t >= options.duration - time_eps) continue;
    double motor_speed = 0.0;
    for (int i = 3 * n; i < 4 * n; ++i) motor_speed += x[i] * x[i];
    const bool timer_fired = t >= next_timer - time_eps;
    if (timer_fired || trigger.velocityFires(t - iteration_start - stretch, std::sqrt(motor_speed))) {
      if (out_of_limits) {  // the iteration that broke a limit has ended: the search has its excess
        result.stop_reason = "limit exceeded";
        break;
      }
      UpdateRecord record;
      record.time = t;
      record.q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
      record.theta = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
      record.error = (q_desired - record.q).norm();
      controller.update(t, x.data());
      record.u = controller.feedForward();
      record.theta_d = controller.motorReference();
      result.updates.push_back(std::move(record));
      iteration_start = t;
      stretch = controller.iterationStretch();
      next_timer = trigger.hasTimer() ? t + trigger.period + stretch : inf;
      control(t, x.data());  // the control jumps here: count its peak, show it in the series
      if (!observer.observe(t, x, demanded.data(), applied.data())) break;
      stepper->restart(ode_system, x, t);
    }
  }

  result.final_time = t;
  result.final_q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  result.final_theta = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
  result.final_error = (q_desired - result.final_q).norm();
  result.torque_limited = limited && (result.peak_demanded_torque.array() >
                                      options.torque_limit.array() * (1.0 + 1e-12)).any();
  const double since = observer.settledSince();
  if (!result.diverged && !std::isnan(since) &&
      t - since >= settleWindow(trigger, learns) - time_eps && (settled_early || t >= options.duration - time_eps)) {
    result.converged = true;
    result.convergence_time = since;
  }
  return result;
}

}  // namespace ejtune
