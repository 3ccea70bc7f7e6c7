#include "analysis/sampled_simulator.hpp"

#include "analysis/stiffness.hpp"

#include <random>

#include "analysis/fixed_point.hpp"
#include "analysis/run_observer.hpp"

namespace ejtune {

namespace {

// What the encoders report: θ + n, q + n with n ~ N(0, σ²), rounded to the resolution r.
class Encoders {
 public:
  Encoders(const Sampling& s, int n) : sigma_(s.position_noise), r_(s.quantization), n_(n), rng_(s.noise_seed) {}

  void read(const State& x, Eigen::VectorXd& q, Eigen::VectorXd& theta) {
    for (int j = 0; j < n_; ++j) {
      q[j] = measure(x[j]);
      theta[j] = measure(x[n_ + j]);
    }
  }

 private:
  double measure(double value) {
    if (sigma_ > 0.0) value += sigma_ * normal_(rng_);
    return r_ > 0.0 ? r_ * std::round(value / r_) : value;
  }

  double sigma_, r_;
  int n_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

// The interface between controller and motor: the command of sample k is applied from sample
// k + d on; before the first command has gone through, the first command (the pipeline starts full).
class DelayLine {
 public:
  DelayLine(int delay, int n) : d_(delay), commanded_(delay + 1, Eigen::VectorXd::Zero(n)), demanded_(commanded_) {}

  void push(long k, const Eigen::VectorXd& commanded, const Eigen::VectorXd& demanded) {
    const size_t slot = static_cast<size_t>(k % (d_ + 1));
    commanded_[slot] = commanded;
    demanded_[slot] = demanded;
    out_ = k >= d_ ? static_cast<size_t>((k - d_) % (d_ + 1)) : 0;
  }
  const Eigen::VectorXd& applied() const { return commanded_[out_]; }
  const Eigen::VectorXd& demanded() const { return demanded_[out_]; }

 private:
  int d_;
  std::vector<Eigen::VectorXd> commanded_, demanded_;
  size_t out_ = 0;
};

UpdateRecord updateRecord(double t, const State& x, const Eigen::VectorXd& q_desired, const IterativeController& c) {
  const int n = static_cast<int>(q_desired.size());
  UpdateRecord record;
  record.time = t;
  record.q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);  // the true state, as in continuous time
  record.theta = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
  record.error = (q_desired - record.q).norm();
  record.u = c.feedForward();
  record.theta_d = c.motorReference();
  return record;
}

// The plant from t to the next sample t_next with the torque held (the system's), step by step,
// observed after each. Returns whether the run ends here: a budget, a divergence, the band missed
// past converge_by (cut_off), or converged early (settled_early).
// demanded and applied are the held command's; last_good is scratch (kept to avoid an allocation a step).
bool integrateInterval(AdaptiveStepper& stepper, const OdeSystem& system, State& x, State& last_good, double& t,
                       double& dt, double t_next, const double* demanded, const double* applied, RunObserver& observer,
                       std::chrono::steady_clock::time_point wall_start, bool& settled_early,
                       const SimulationOptions& options, SimulationResult& result) {
  const double window = settleWindow(options.trigger, true);
  while (t < t_next - timeTolerance(t_next)) {
    if (budgetSpent(options, t, wall_start, result)) return true;
    last_good = x;
    const double t_last_good = t;
    const StepAttempt attempt = attemptStep(stepper, system, x, t, dt, t_next, options.max_step, result);
    if (attempt == StepAttempt::underflow) {
      observer.fail(t, "step size underflow");
      return true;
    }
    if (attempt == StepAttempt::rejected) continue;
    if (!observer.observe(t, x, demanded, applied)) {
      x = last_good;  // Odeint accepts a step whose error estimate is NaN: keep the last finite state
      t = t_last_good;
      return true;
    }
    const double since = observer.settledSince();
    if (t > options.converge_by && std::isnan(since)) return result.cut_off = true;
    if (options.stop_when_converged && !std::isnan(since) && t - since >= window - timeTolerance(t))
      return settled_early = true;
  }
  return false;
}

}  // namespace

SimulationResult simulateSampled(const ElasticJointPlant& plant, IterativeController& controller,
                                 const Eigen::VectorXd& x0, const Eigen::VectorXd& q_desired,
                                 const SimulationOptions& options) {
  const int n = plant.dof();
  const Sampling& sampling = options.sampling;
  SimulationResult result;
  result.controller = controller.name();
  result.sampling = sampling;
  controller.setSampled(options.trigger, sampling, options.torque_limit);

  State x(4 * n, 0.0), last_good;
  Eigen::Map<Eigen::VectorXd>(x.data(), 4 * n) = x0;
  Encoders encoders(sampling, n);
  DelayLine line(sampling.delay, n);
  Eigen::VectorXd q_read(n), theta_read(n);
  const Eigen::VectorXd* held = nullptr;  // the torque on the motor in this interval
  const OdeSystem ode_system = [&](const State& s, State& ds, double) { plant.derivatives(s.data(), held->data(), ds.data()); };
  std::unique_ptr<AdaptiveStepper> stepper;  // chosen at the first sample, with the torque it holds
  std::string refusal;                       // not "": refused once the probe steps are spent
  RunObserver observer(plant, q_desired, options, result);
  std::optional<FixedPointWatch> watch = fixedPointWatch(plant, controller, q_desired, options);

  const auto wall_start = std::chrono::steady_clock::now();
  const double end_eps = timeTolerance(options.duration);  // t within it of the horizon is at the horizon
  double t = 0.0, dt = std::min(1e-4, sampling.period());
  bool settled_early = false, stop = false;
  for (long k = 0; !stop && t < options.duration - end_eps; ++k) {
    if (refuseRun(refusal, result)) break;
    // The sample: read, compute, send; the motor gets what was sent d samples ago.
    encoders.read(x, q_read, theta_read);
    const Eigen::VectorXd& command = controller.step(t, theta_read, q_read);
    if (controller.updated()) {
      if (options.stop_on_limit && !result.limit_exceeded.empty()) {
        result.stop_reason = "limit exceeded";  // the iteration that broke a limit has ended
        break;
      }
      result.updates.push_back(updateRecord(t, x, q_desired, controller));
    }
    line.push(k, command, controller.demanded());
    held = &line.applied();
    if (!observer.observe(t, x, line.demanded().data(), held->data())) break;
    if (watch && controller.updated()) {  // updates come on the sample grid: by the clock
      const Eigen::VectorXd& u = controller.learnedTorque();
      const bool at_rest = watch->controllerAtRest(controller.velocity(), *held, command, u);
      if (const auto rest = watch->update(t, x.data(), u, controller.learnedReference(), at_rest)) {
        // The rest runs on the command just sent (the delay line holds it within resolution).
        finishAtFixedPoint(*rest, observer, x, controller.demanded().data(), command.data(), t, options, result);
        break;
      }
    }

    // The interval to the next sample, the torque held.
    const double t_next = std::min(options.duration, static_cast<double>(k + 1) / sampling.rate);
    // The step limit is measured again where the state jumps in the law (start, updates), as in
    // continuous time; at the other samples only the torque jumped.
    if (k == 0) {
      StepperChoice choice = chooseStepper(ode_system, x, t, options, plant);
      result.integrator = integratorName(choice.integrator);
      result.stiffness = std::move(choice.stiff);
      refusal = std::move(choice.refusal);
      stepper = makeStepper(choice.integrator, options.absolute_tolerance, options.relative_tolerance);
    }
    if (k == 0 || controller.updated()) stepper->restart(ode_system, x, t);
    else stepper->resume(ode_system, x, t);
    stop = integrateInterval(*stepper, ode_system, x, last_good, t, dt, t_next, line.demanded().data(), held->data(),
                             observer, wall_start, settled_early, options, result);
    if (!stop) t = t_next;  // exactly the sample instant, not the sum of the steps
  }
  finishRun(observer, x, t, q_desired, settleWindow(options.trigger, true), settled_early, options, result);
  return result;
}

}  // namespace ejtune
