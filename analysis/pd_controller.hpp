// Baseline: motor PD with no gravity compensation, u = (K_P/β)(q_d − θ) − K_D θ̇ (SPEC §2).
// It is the iterative scheme before its first update, and shows the steady-state error.
#pragma once

#include "controller/controller.hpp"
#include "controller/iterative_controller.hpp"

namespace ejtune {

class PdController final : public Controller {
 public:
  PdController(const IterativeGains& gains, Eigen::VectorXd q_desired)
      : kp_(gains.kp / gains.beta), kd_(gains.kd), q_desired_(std::move(q_desired)) {}

  std::string name() const override { return "pd"; }
  void start(double, const double*) override {}
  void torque(double, const double* x, const double*, double* u) const override {
    const int n = static_cast<int>(q_desired_.size());
    const Eigen::Map<const Eigen::VectorXd> theta(x + n, n), thetadot(x + 3 * n, n);
    Eigen::Map<Eigen::VectorXd>(u, n) = kp_.cwiseProduct(q_desired_ - theta) - kd_.cwiseProduct(thetadot);
  }

 private:
  Eigen::VectorXd kp_, kd_, q_desired_;
};

}  // namespace ejtune
