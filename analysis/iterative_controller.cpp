#include "analysis/iterative_controller.hpp"

#include <algorithm>

namespace ejtune {

IterativeController::IterativeController(IterativeGains gains, Eigen::VectorXd q_desired,
                                         double ramp_seconds, Eigen::VectorXd ramp_speed)
    : gains_(std::move(gains)),
      q_desired_(std::move(q_desired)),
      ramp_(ramp_seconds),
      ramp_speed_(std::move(ramp_speed)),
      n_(static_cast<int>(q_desired_.size())) {}

void IterativeController::beginIteration(double t, const Eigen::VectorXd& theta) {
  theta_start_ = theta;
  t_start_ = t;
  ramp_now_ = ramp_;
  if (ramp_speed_.size() == n_)  // the cubic 3τ² − 2τ³ peaks at 1.5 Δ/S at τ = 1/2
    ramp_now_ = std::max(ramp_, 1.5 * ((theta_d_ - theta_start_).cwiseAbs().array() / ramp_speed_.array()).maxCoeff());
}

void IterativeController::start(double t0, const double* x) {
  u_prev_ = Eigen::VectorXd::Zero(n_);  // u_0 = 0
  theta_d_ = q_desired_;                // θ_{d,0} = q_d, the rigid guess
  beginIteration(t0, Eigen::Map<const Eigen::VectorXd>(x + n_, n_));
}

void IterativeController::torque(double t, const double* x, const double* z, double* u) const {
  const Eigen::Map<const Eigen::VectorXd> theta(x + n_, n_), thetadot(x + 3 * n_, n_);
  double shape = 1.0;  // fraction of the way from θ_start to θ_{d,i−1}
  if (ramp_now_ > 0.0) {
    const double tau = std::clamp((t - t_start_) / ramp_now_, 0.0, 1.0);
    shape = tau * tau * (3.0 - 2.0 * tau);
  }
  Eigen::Map<Eigen::VectorXd> out(u, n_);
  out = (gains_.kp / gains_.beta)
            .cwiseProduct(theta_start_ + shape * (theta_d_ - theta_start_) - theta) -
        gains_.kd.cwiseProduct(thetadot) + u_prev_;
}

void IterativeController::update(double t, const double* x) {
  const Eigen::Map<const Eigen::VectorXd> q(x, n_), theta(x + n_, n_);
  u_prev_ += (gains_.kp / gains_.beta).cwiseProduct(theta_d_ - theta);  // u_i
  theta_d_ = theta + (q_desired_ - q);                                   // θ_{d,i}
  beginIteration(t, theta);
}

}  // namespace ejtune
