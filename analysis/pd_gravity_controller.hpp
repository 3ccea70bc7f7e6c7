// Baseline: motor PD with exact gravity compensation (SPEC §2), the model-based ideal,
//   u = K_P (θ_d − θ) − K_D θ̇ + g(q_d),   θ_d = q_d + K⁻¹ g(q_d).
#pragma once

#include "controller/controller.hpp"
#include "controller/iterative_controller.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {

class PdGravityController final : public Controller {
 public:
  PdGravityController(const IterativeGains& gains, const Eigen::VectorXd& q_desired,
                      const ElasticJointPlant& plant)
      : kp_(gains.kp), kd_(gains.kd), n_(static_cast<int>(q_desired.size())) {
    gravity_ = Eigen::VectorXd(n_);
    plant.rigid().gravity(q_desired, gravity_);
    theta_d_ = plant.restingMotorPosition(q_desired);
  }

  std::string name() const override { return "pd-gravity"; }
  void start(double, const double*) override {}
  void torque(double, const double* x, const double*, double* u) const override {
    const Eigen::Map<const Eigen::VectorXd> theta(x + n_, n_), thetadot(x + 3 * n_, n_);
    Eigen::Map<Eigen::VectorXd>(u, n_) =
        kp_.cwiseProduct(theta_d_ - theta) - kd_.cwiseProduct(thetadot) + gravity_;
  }
  Eigen::VectorXd feedForward() const override { return gravity_; }
  Eigen::VectorXd motorReference() const override { return theta_d_; }

 private:
  Eigen::VectorXd kp_, kd_, gravity_, theta_d_;
  int n_;
};

}  // namespace ejtune
