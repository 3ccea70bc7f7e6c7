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
#pragma once

#include "analysis/controller.hpp"

namespace ejtune {

struct IterativeGains {
  Eigen::VectorXd kp;  ///< K_P (diagonal)
  Eigen::VectorXd kd;  ///< K_D (diagonal)
  double beta = 0.5;   ///< β
};

class IterativeController final : public Controller {
 public:
  IterativeController(IterativeGains gains, Eigen::VectorXd q_desired, double ramp_seconds = 0.0,
                      Eigen::VectorXd ramp_speed = {});

  std::string name() const override { return "iterative"; }
  void start(double t0, const double* x) override;
  void torque(double t, const double* x, const double* z, double* u) const override;
  bool learns() const override { return true; }
  void update(double t, const double* x) override;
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
  double ramp_now_ = 0.0;        // S_i
  int n_;
  Eigen::VectorXd u_prev_;       // u_{i−1}
  Eigen::VectorXd theta_d_;      // θ_{d,i−1}
  Eigen::VectorXd theta_start_;  // θ where the current iteration began (ramp start)
  double t_start_ = 0.0;

  void beginIteration(double t, const Eigen::VectorXd& theta);
};

}  // namespace ejtune
