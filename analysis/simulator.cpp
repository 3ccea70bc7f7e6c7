#include "analysis/simulator.hpp"

#include "analysis/run_observer.hpp"
#include "analysis/sampled_simulator.hpp"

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


SimulationResult simulate(const ElasticJointPlant& plant, Controller& controller,
                          const Eigen::VectorXd& x0, const Eigen::VectorXd& q_desired,
                          const SimulationOptions& options) {
  if (options.sampling.sampled())
    if (auto* iterative = dynamic_cast<IterativeController*>(&controller))
      return simulateSampled(plant, *iterative, x0, q_desired, options);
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
  RunObserver observer(plant, q_desired, options, result);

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
    if (budgetSpent(options, t, wall_start, result)) break;
    const double target = std::min(options.duration, next_timer);
    last_good = x;
    const double t_last_good = t;
    const StepAttempt attempt = attemptStep(*stepper, ode_system, x, t, dt, target, options.max_step, time_eps, result);
    if (attempt != StepAttempt::accepted) {
      if (attempt == StepAttempt::underflow) observer.fail(t, "step size underflow");
      continue;
    }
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

  finishRun(observer, x, t, q_desired, settleWindow(trigger, learns), settled_early, options, result);
  return result;
}

}  // namespace ejtune
