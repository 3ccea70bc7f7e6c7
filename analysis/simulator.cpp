#include "analysis/simulator.hpp"

#include "analysis/fixed_point.hpp"
#include "analysis/run_observer.hpp"
#include "analysis/run_plan.hpp"
#include "analysis/sampled_simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ejtune {

double settleWindow(const UpdateTrigger& trigger, bool learns) {
  if (!learns) return 2.0;
  const double period = trigger.kind == UpdateTrigger::Kind::velocity ? trigger.min_dwell : trigger.period;
  return std::max(2.0, 2.0 * period);
}

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// The end of an iteration (SPEC §2): the record of the state just before it, then the update.
UpdateRecord endIteration(Controller& controller, double t, const State& x, const Eigen::VectorXd& q_desired) {
  const int n = static_cast<int>(q_desired.size());
  UpdateRecord record;
  record.time = t;
  record.q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  record.theta = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
  record.error = (q_desired - record.q).norm();
  controller.update(t, x.data());
  record.u = controller.feedForward();
  record.theta_d = controller.motorReference();
  return record;
}

double motorSpeed(const State& x, int n) {
  double sum = 0.0;
  for (int i = 3 * n; i < 4 * n; ++i) sum += x[i] * x[i];
  return std::sqrt(sum);
}

// One continuous-time run: the plant, the controller's integrator states and the law integrated
// together, each accepted step observed, the iterations ended where the trigger fires. Built in
// place and run once (the ODE system points into it).
class ContinuousRun {
 public:
  ContinuousRun(const ElasticJointPlant& plant, Controller& controller, const Eigen::VectorXd& x0,
                const Eigen::VectorXd& q_desired, const SimulationOptions& options)
      : plant_(plant),
        controller_(controller),
        q_desired_(q_desired),
        options_(options),
        n_(plant.dof()),
        nz_(controller.integratorStates()),
        limited_(options.torque_limit.size() == n_),
        learns_(controller.learns()),
        end_eps_(timeTolerance(options.duration)),
        x_(4 * n_ + nz_, 0.0),
        demanded_(n_),
        applied_(n_),
        observer_(plant, q_desired, options, result_),
        watch_(fixedPointWatch(plant, controller, q_desired, options)) {
    result_.controller = controller.name();
    Eigen::Map<Eigen::VectorXd>(x_.data(), 4 * n_) = x0;
    system_ = [this](const State& s, State& ds, double t) {
      control(t, s.data());
      plant_.derivatives(s.data(), applied_.data(), ds.data());
      if (nz_) controller_.integratorDerivative(t, s.data(), s.data() + 4 * n_, ds.data() + 4 * n_);
    };
  }
  ContinuousRun(const ContinuousRun&) = delete;
  ContinuousRun& operator=(const ContinuousRun&) = delete;

  // What run() would integrate with (analysis/run_plan.hpp): the start, without the run.
  StepperChoice plan() {
    controller_.start(t_, x_.data());
    control(t_, x_.data());
    return chooseStepper(system_, x_, t_, options_, plant_);
  }

  SimulationResult run() {
    if (start())
      while (t_ < options_.duration - end_eps_ && !result_.diverged)
        if (!advance()) break;
    finishRun(observer_, x_, t_, q_desired_, settleWindow(options_.trigger, learns_), settled_early_, options_,
              result_);
    return std::move(result_);
  }

 private:
  // u = sat(controller(t, x)); demanded keeps the unsaturated value for the report.
  void control(double t, const double* s) {
    controller_.torque(t, s, nz_ ? s + 4 * n_ : nullptr, demanded_.data());
    for (int i = 0; i < n_; ++i)
      applied_[i] = limited_ ? std::clamp(demanded_[i], -options_.torque_limit[i], options_.torque_limit[i])
                             : demanded_[i];
  }

  // Returns false when the run must not start.
  bool start() {
    wall_start_ = std::chrono::steady_clock::now();
    controller_.start(t_, x_.data());
    control(t_, x_.data());
    observer_.observe(t_, x_, demanded_.data(), applied_.data());
    chooseIntegrator();
    stepper_->restart(system_, x_, t_);
    // A speed-limited ramp (SPEC §2) that lasts longer than its nominal S stretches its iteration
    // by as much, so the update never comes in the middle of the move.
    stretch_ = controller_.iterationStretch();
    next_timer_ = (learns_ && options_.trigger.hasTimer()) ? options_.trigger.period + stretch_ : kNever;
    return true;
  }

  // The stepper the start's stiffness estimate leads to, and the refusal to come if it cannot
  // finish within the step budget.
  void chooseIntegrator() {
    StepperChoice choice = chooseStepper(system_, x_, t_, options_, plant_);
    result_.integrator = integratorName(choice.integrator);
    result_.stiffness = std::move(choice.stiff);
    refusal_ = std::move(choice.refusal);
    stepper_ = makeStepper(choice.integrator, options_.absolute_tolerance, options_.relative_tolerance);
  }

  // One attempted step towards the next event (the horizon or the timer), and what it ends.
  // Returns false when the run ends here.
  bool advance() {
    if (refuseRun(refusal_, result_) || budgetSpent(options_, t_, wall_start_, result_)) return false;
    last_good_ = x_;
    const double t_last_good = t_;
    const double target = std::min(options_.duration, next_timer_);
    const StepAttempt attempt =
        attemptStep(*stepper_, system_, x_, t_, dt_, target, options_.max_step, result_);
    if (attempt != StepAttempt::accepted) {
      if (attempt == StepAttempt::underflow) observer_.fail(t_, "step size underflow");
      return true;  // a failure is a divergence: the loop ends on it
    }
    control(t_, x_.data());
    if (!observer_.observe(t_, x_, demanded_.data(), applied_.data())) {
      // Odeint accepts a step whose error estimate is NaN; report the last finite state.
      x_ = last_good_;
      t_ = t_last_good;
      return false;
    }
    if (endsEarly()) return false;
    const bool out_of_limits = options_.stop_on_limit && !result_.limit_exceeded.empty();
    if (out_of_limits && !learns_) {
      result_.stop_reason = "limit exceeded";
      return false;
    }
    if (!learns_ || t_ >= options_.duration - end_eps_) return true;
    return iterationGoesOn(out_of_limits);
  }

  // The early ends a search asks for: outside the band past converge_by (cut_off), or converged
  // for a whole settle window (stop_when_converged).
  bool endsEarly() {
    const double since = observer_.settledSince();
    if (t_ > options_.converge_by && std::isnan(since)) return result_.cut_off = true;
    const double window = settleWindow(options_.trigger, learns_);
    if (options_.stop_when_converged && !std::isnan(since) && t_ - since >= window - timeTolerance(t_))
      return settled_early_ = true;
    return false;
  }

  // Ends the iteration where the trigger fires: the update, the jump of the control, and the
  // fast-forward once the run sits at its fixed point. Returns false when the run ends here.
  bool iterationGoesOn(bool out_of_limits) {
    const UpdateTrigger& trigger = options_.trigger;
    const bool timer_fired = t_ >= next_timer_ - timeTolerance(next_timer_);
    if (!timer_fired && !trigger.velocityFires(t_ - iteration_start_ - stretch_, motorSpeed(x_, n_))) return true;
    if (out_of_limits) {  // the iteration that broke a limit has ended: the search has its excess
      result_.stop_reason = "limit exceeded";
      return false;
    }
    result_.updates.push_back(endIteration(controller_, t_, x_, q_desired_));
    iteration_start_ = t_;
    stretch_ = controller_.iterationStretch();
    next_timer_ = trigger.hasTimer() ? t_ + trigger.period + stretch_ : kNever;
    control(t_, x_.data());  // the control jumps here: count its peak, show it in the series
    if (!observer_.observe(t_, x_, demanded_.data(), applied_.data())) return false;
    // Only the timer's ends are on the clock; a velocity-ended iteration ends at a step end.
    const UpdateRecord& learned = result_.updates.back();
    const auto rest = watch_ ? watch_->update(t_, x_.data(), learned.u, learned.theta_d, timer_fired) : std::nullopt;
    if (rest) {
      finishAtFixedPoint(*rest, observer_, x_, demanded_.data(), applied_.data(), t_, options_, result_);
      return false;
    }
    stepper_->restart(system_, x_, t_);
    return true;
  }

  const ElasticJointPlant& plant_;
  Controller& controller_;
  const Eigen::VectorXd& q_desired_;
  const SimulationOptions& options_;
  const int n_, nz_;
  const bool limited_, learns_;
  const double end_eps_;  // t within it of the horizon is at the horizon
  SimulationResult result_;
  State x_, last_good_;  // last_good_: the state before the current step
  std::vector<double> demanded_, applied_;
  OdeSystem system_;
  std::unique_ptr<AdaptiveStepper> stepper_;
  RunObserver observer_;
  std::optional<FixedPointWatch> watch_;
  std::chrono::steady_clock::time_point wall_start_;
  double t_ = 0.0, dt_ = 1e-4;
  double iteration_start_ = 0.0, stretch_ = 0.0, next_timer_ = kNever;
  bool settled_early_ = false;  // stop_when_converged ended the run
  std::string refusal_;          // not "": the run is refused once its probe steps are spent
};

}  // namespace

StepperChoice planRun(const ElasticJointPlant& plant, Controller& controller, const Eigen::VectorXd& x0,
                      const Eigen::VectorXd& q_desired, const SimulationOptions& options) {
  if (options.sampling.sampled() && dynamic_cast<IterativeController*>(&controller)) {
    // The sampled run integrates the plant alone between samples; ∂f/∂x does not depend on the
    // torque it holds (the plant is affine in u).
    const Eigen::VectorXd held = Eigen::VectorXd::Zero(plant.dof());
    const OdeSystem system = [&](const State& s, State& ds, double) { plant.derivatives(s.data(), held.data(), ds.data()); };
    return chooseStepper(system, State(x0.data(), x0.data() + x0.size()), 0.0, options, plant);
  }
  ContinuousRun run(plant, controller, x0, q_desired, options);
  return run.plan();
}

SimulationResult simulate(const ElasticJointPlant& plant, Controller& controller,
                          const Eigen::VectorXd& x0, const Eigen::VectorXd& q_desired,
                          const SimulationOptions& options) {
  if (options.sampling.sampled())
    if (auto* iterative = dynamic_cast<IterativeController*>(&controller))
      return simulateSampled(plant, *iterative, x0, q_desired, options);
  ContinuousRun run(plant, controller, x0, q_desired, options);
  return run.run();
}

}  // namespace ejtune
