// Baseline: PID, the classical answer to unknown gravity (seed report §2.1): the PD of
// pd_controller.hpp plus an integral of the link error, which removes the steady-state error
// where it converges at all (only locally, and with no proof):
//   u = (K_P/β)(q_d − θ) − K_D θ̇ + K_I z,   ż = q_d − q.
#pragma once

#include "controller/controller.hpp"
#include "controller/iterative_controller.hpp"

namespace ejtune {

class PidController final : public Controller {
 public:
  PidController(const IterativeGains& gains, Eigen::VectorXd ki, Eigen::VectorXd q_desired)
      : kp_(gains.kp / gains.beta), kd_(gains.kd), ki_(std::move(ki)), q_desired_(std::move(q_desired)) {}

  std::string name() const override { return "pid"; }
  int integratorStates() const override { return static_cast<int>(q_desired_.size()); }
  void start(double, const double*) override {}
  void torque(double, const double* x, const double* z, double* u) const override {
    const int n = static_cast<int>(q_desired_.size());
    const Eigen::Map<const Eigen::VectorXd> theta(x + n, n), thetadot(x + 3 * n, n), integral(z, n);
    Eigen::Map<Eigen::VectorXd>(u, n) = kp_.cwiseProduct(q_desired_ - theta) -
                                        kd_.cwiseProduct(thetadot) + ki_.cwiseProduct(integral);
  }
  void integratorDerivative(double, const double* x, const double*, double* dz) const override {
    const int n = static_cast<int>(q_desired_.size());
    Eigen::Map<Eigen::VectorXd>(dz, n) = q_desired_ - Eigen::Map<const Eigen::VectorXd>(x, n);
  }

 private:
  Eigen::VectorXd kp_, kd_, ki_, q_desired_;
};

}  // namespace ejtune
