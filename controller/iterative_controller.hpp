// Iterative gravity learning (SPEC §2): a motor-side PD with a constant feed-forward, both
// learned between iterations.
//   u(t)    = (1/β) K_P (θ_ref(t) − θ(t)) − K_D θ̇(t) + u_{i−1}          during iteration i
//   u_i     = (1/β) K_P (θ_{d,i−1} − θ_i) + u_{i−1}                       at its end
//   θ_{d,i} = θ_i + (q_d − q_i)
// with u_0 = 0 and θ_{d,0} = q_d. θ_ref = θ_{d,i−1} (a step), or with a ramp of S seconds
// θ_ref = θ_start + (θ_{d,i−1} − θ_start)(3τ² − 2τ³), τ = (t − t_start)/S ∈ [0, 1], θ_start the
// motor position where the iteration began; u is then continuous across updates.
// Speed-limited ramp (ramp_speed V, per joint): iteration i's ramp lasts
//   S_i = max(S, 1.5 · max_j |θ_{d,i−1,j} − θ_start,j| / V_j),
// so the cubic's peak speed 1.5 Δ/S_i never exceeds V_j; the iteration is stretched by S_i − S.
//
// One class, two ways to run it (SPEC §10 "The controller on the robot"):
//  - continuous time, through the Controller interface: the simulator integrates torque() with
//    the true state and calls update() when its trigger fires (the seed's idealisation);
//  - sampled, through step(t, θ̃, q̃) once per sample: the controller a robot runs, with the
//    backward-difference velocity estimate, the trigger, the updates and the saturation of
//    docs/digital_controller.md. The simulator's digital mode calls this same step().
// Header-only and Eigen-only, so that a robot's control loop can include it alone. step() does
// not allocate and does not throw: every vector is sized when the controller is built.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/controller.hpp"
#include "controller/sampling.hpp"
#include "controller/update_trigger.hpp"

namespace ejtune {

struct IterativeGains {
  Eigen::VectorXd kp;  ///< K_P (diagonal)
  Eigen::VectorXd kd;  ///< K_D (diagonal)
  double beta = 0.5;   ///< β
};

class IterativeController final : public Controller {
 public:
  IterativeController(IterativeGains gains, Eigen::VectorXd q_desired, double ramp_seconds = 0.0,
                      Eigen::VectorXd ramp_speed = {})
      : gains_(std::move(gains)),
        q_desired_(std::move(q_desired)),
        ramp_(ramp_seconds),
        ramp_speed_(std::move(ramp_speed)),
        n_(static_cast<int>(q_desired_.size())),
        kp_prime_(gains_.kp / gains_.beta),
        u_prev_(Eigen::VectorXd::Zero(n_)),
        theta_d_(q_desired_),
        theta_start_(Eigen::VectorXd::Zero(n_)),
        theta_last_(Eigen::VectorXd::Zero(n_)),
        velocity_(Eigen::VectorXd::Zero(n_)),
        demanded_(Eigen::VectorXd::Zero(n_)),
        command_(Eigen::VectorXd::Zero(n_)) {
    if (gains_.kp.size() != n_ || gains_.kd.size() != n_ || (ramp_speed_.size() && ramp_speed_.size() != n_))
      throw std::invalid_argument("IterativeController: kp, kd and ramp_speed need one entry per joint of q_desired");
  }

  /// The sampled mode's settings: when iterations end, how the robot samples, and the torque
  /// limit the command is clamped to (empty: none). Call before the first step().
  void setSampled(const UpdateTrigger& trigger, const Sampling& sampling, Eigen::VectorXd torque_limit = {}) {
    if (!(sampling.rate > 0.0)) throw std::invalid_argument("IterativeController::setSampled: the rate must be positive");
    if (torque_limit.size() && torque_limit.size() != n_)
      throw std::invalid_argument("IterativeController::setSampled: the torque limit needs one entry per joint");
    trigger_ = trigger;
    sampling_ = sampling;
    torque_limit_ = std::move(torque_limit);
    reset();
  }
  /// The next step() is sample 0 of a new run (u_0 = 0, θ_{d,0} = q_d).
  void reset() {
    samples_ = 0;
    command_.setZero();
  }

  /// One sample of the digital law (docs/digital_controller.md, steps 2–6): θ̃ and q̃ are the
  /// measured motor and link positions at time t; returns the torque to command (saturated).
  /// Allocation-free (for contiguous θ̃, q̃: vectors, maps, segments), exception-free, fixed work.
  /// Before setSampled(), or for a measurement that is not finite (a sensor fault), it learns
  /// nothing and repeats its last command (zero before the first); fault() says which.
  const Eigen::VectorXd& step(double t, const Eigen::Ref<const Eigen::VectorXd>& theta,
                              const Eigen::Ref<const Eigen::VectorXd>& q) noexcept {
    updated_ = false;
    fault_ = !(sampling_.rate > 0.0) || theta.size() != n_ || q.size() != n_ || !theta.allFinite() || !q.allFinite();
    if (fault_) return command_;
    estimateVelocity(theta);
    if (samples_ == 0) {
      startLaw(t, theta.data());
    } else if (triggerFires(t)) {
      updateLaw(t, q.data(), theta.data());
      updated_ = true;
    }
    ++samples_;
    law(t, theta.data(), velocity_.data(), demanded_.data());
    for (int j = 0; j < n_; ++j)
      command_[j] = torque_limit_.size() ? std::clamp(demanded_[j], -torque_limit_[j], torque_limit_[j]) : demanded_[j];
    return command_;
  }

  bool updated() const { return updated_; }                         ///< the last step() ended an iteration
  bool fault() const { return fault_; }  ///< the last step() was refused (not configured, bad measurement)
  const Eigen::VectorXd& learnedTorque() const { return u_prev_; }     ///< u_{i−1}, without a copy
  const Eigen::VectorXd& learnedReference() const { return theta_d_; } ///< θ_{d,i−1}, without a copy
  const Eigen::VectorXd& demanded() const { return demanded_; }     ///< the last step()'s unsaturated torque
  const Eigen::VectorXd& velocity() const { return velocity_; }     ///< the last step()'s velocity estimate
  const Sampling& sampling() const { return sampling_; }
  const UpdateTrigger& trigger() const { return trigger_; }
  const Eigen::VectorXd& torqueLimit() const { return torque_limit_; }
  const IterativeGains& gains() const { return gains_; }

  // ---- the continuous-time interface (analysis/simulator.hpp) ----
  std::string name() const override { return "iterative"; }
  void start(double t0, const double* x) override { startLaw(t0, x + n_); }
  void torque(double t, const double* x, const double* z, double* u) const override {
    law(t, x + n_, x + 3 * n_, u);
  }
  bool learns() const override { return true; }
  void update(double t, const double* x) override { updateLaw(t, x, x + n_); }
  Eigen::VectorXd feedForward() const override { return u_prev_; }
  Eigen::VectorXd motorReference() const override { return theta_d_; }
  double iterationStretch() const override { return ramp_now_ - ramp_; }
  /// S_i, the ramp of the current iteration [s].
  double currentRamp() const { return ramp_now_; }

 private:
  IterativeGains gains_;
  Eigen::VectorXd q_desired_;
  double ramp_;
  Eigen::VectorXd ramp_speed_;   // V (empty: no speed limit on the ramp)
  int n_;
  Eigen::VectorXd kp_prime_;     // K_P/β
  double ramp_now_ = 0.0;        // S_i
  Eigen::VectorXd u_prev_;       // u_{i−1}
  Eigen::VectorXd theta_d_;      // θ_{d,i−1}
  Eigen::VectorXd theta_start_;  // θ where the current iteration began (ramp start)
  double t_start_ = 0.0;
  // The sampled mode's state.
  UpdateTrigger trigger_;
  Sampling sampling_;
  Eigen::VectorXd torque_limit_;
  long samples_ = 0;
  bool updated_ = false;
  bool fault_ = false;
  Eigen::VectorXd theta_last_;   // θ̃_{k−1}
  Eigen::VectorXd velocity_;     // ŵ_k
  Eigen::VectorXd demanded_;     // c_k
  Eigen::VectorXd command_;      // ĉ_k

  void startLaw(double t0, const double* theta) {
    u_prev_.setZero();      // u_0 = 0
    theta_d_ = q_desired_;  // θ_{d,0} = q_d, the rigid guess
    beginIteration(t0, theta);
  }

  void beginIteration(double t, const double* theta) {
    for (int j = 0; j < n_; ++j) theta_start_[j] = theta[j];
    t_start_ = t;
    ramp_now_ = ramp_;
    if (ramp_speed_.size() == n_)  // the cubic 3τ² − 2τ³ peaks at 1.5 Δ/S at τ = 1/2
      for (int j = 0; j < n_; ++j)
        ramp_now_ = std::max(ramp_now_, 1.5 * std::abs(theta_d_[j] - theta_start_[j]) / ramp_speed_[j]);
  }

  void law(double t, const double* theta, const double* theta_dot, double* u) const {
    double shape = 1.0;  // fraction of the way from θ_start to θ_{d,i−1}
    if (ramp_now_ > 0.0) {
      const double tau = std::clamp((t - t_start_) / ramp_now_, 0.0, 1.0);
      shape = tau * tau * (3.0 - 2.0 * tau);
    }
    for (int j = 0; j < n_; ++j) {
      const double reference = theta_start_[j] + shape * (theta_d_[j] - theta_start_[j]);
      u[j] = kp_prime_[j] * (reference - theta[j]) - gains_.kd[j] * theta_dot[j] + u_prev_[j];
    }
  }

  void updateLaw(double t, const double* q, const double* theta) {
    for (int j = 0; j < n_; ++j) {
      u_prev_[j] += kp_prime_[j] * (theta_d_[j] - theta[j]);  // u_i
      theta_d_[j] = theta[j] + (q_desired_[j] - q[j]);         // θ_{d,i}
    }
    beginIteration(t, theta);
  }

  // v_k = (θ̃_k − θ̃_{k−1})/Δt (v_0 = 0), through w_k = w_{k−1} + a(v_k − w_{k−1}) with a filter.
  void estimateVelocity(const Eigen::Ref<const Eigen::VectorXd>& theta) {
    const double rate = sampling_.rate, a = sampling_.filterGain();
    for (int j = 0; j < n_; ++j) {
      const double v = samples_ == 0 ? 0.0 : (theta[j] - theta_last_[j]) * rate;
      const double previous = samples_ == 0 ? 0.0 : velocity_[j];
      velocity_[j] = previous + a * (v - previous);
      theta_last_[j] = theta[j];
    }
  }

  bool triggerFires(double t) const {
    const double slack = 1e-6 / sampling_.rate, stretch = ramp_now_ - ramp_;
    const bool timer = trigger_.hasTimer() && t >= t_start_ + trigger_.period + stretch - slack;
    if (timer || trigger_.kind == UpdateTrigger::Kind::timer) return timer;
    return t - t_start_ - stretch >= trigger_.min_dwell - slack && velocity_.norm() < trigger_.threshold;
  }
};

}  // namespace ejtune
