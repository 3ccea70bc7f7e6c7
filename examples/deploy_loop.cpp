// A robot's control loop around ejtune's deployable controller (SPEC §10 "The controller on the
// robot"): read the tuned gains and the arm file, build ejtune::IterativeController, and once
// per sample call step() with the measured positions and send the torque it returns.
//
//   deploy_loop ARM.yaml GAINS.yaml [QD] [SECONDS]     e.g. QD = 0.5,-0.3 (rad), SECONDS = 8
//
// The robot here is a stand-in: ejtune's elastic-joint plant (model/elastic_plant.hpp), at rest
// at q = 0, integrated with RK4 between samples with the torque held. On a real robot, read()
// and send() are the drive interface. Exit status: 0 converged (‖q_d − q‖∞ ≤ 1e-3 rad at the
// end), 1 not converged, 2 bad input.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "ejtune/ejtune.hpp"

namespace {

/// The stand-in robot: x = [q, θ, q̇, θ̇], read() gives the encoders, send() holds a torque for dt.
class StandInRobot {
 public:
  StandInRobot(const ejtune::Arm& arm, const Eigen::VectorXd& q0)
      : plant_(arm, ejtune::DriveModel::reduced), n_(arm.dof()), x_(plant_.restingState(q0)),
        k1_(4 * n_), k2_(4 * n_), k3_(4 * n_), k4_(4 * n_), y_(4 * n_) {}

  void read(Eigen::VectorXd& theta, Eigen::VectorXd& q) const {
    q = x_.head(n_);
    theta = x_.segment(n_, n_);
  }

  void send(const Eigen::VectorXd& torque, double dt) {  // RK4, 10 steps per sample
    const double h = dt / 10.0;
    for (int i = 0; i < 10; ++i) {
      plant_.derivatives(x_.data(), torque.data(), k1_.data());
      y_ = x_ + 0.5 * h * k1_;
      plant_.derivatives(y_.data(), torque.data(), k2_.data());
      y_ = x_ + 0.5 * h * k2_;
      plant_.derivatives(y_.data(), torque.data(), k3_.data());
      y_ = x_ + h * k3_;
      plant_.derivatives(y_.data(), torque.data(), k4_.data());
      x_ += h / 6.0 * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    }
  }

 private:
  ejtune::ElasticJointPlant plant_;
  int n_;
  Eigen::VectorXd x_, k1_, k2_, k3_, k4_, y_;
};

/// "0.5,-0.3" → (0.5, −0.3); one value is used for every joint.
Eigen::VectorXd parseVector(const std::string& text, int n) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) values.push_back(std::stod(item));
  if (values.size() == 1) return Eigen::VectorXd::Constant(n, values[0]);
  if (static_cast<int>(values.size()) != n)
    throw ejtune::InputError("QD", 0, "", "needs " + std::to_string(n) + " values, one per joint");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s ARM.yaml GAINS.yaml [QD] [SECONDS]\n", argv[0]);
    return 2;
  }
  try {
    const double duration = argc > 4 ? std::stod(argv[4]) : 8.0;
    const ejtune::Arm arm = ejtune::loadArmFile(argv[1]);                  // throws ejtune::InputError
    const ejtune::GainSet gains = ejtune::readGainSet(argv[2], arm.dof());  // as `tune --out` wrote it
    const Eigen::VectorXd q_d = parseVector(argc > 3 ? argv[3] : "0.5", arm.dof());
    if (!arm.sampling.sampled()) throw ejtune::InputError(argv[1], 0, "controller", "needs a controller: block (rate)");

    // The deployable controller, set up once (this allocates; step() never does).
    ejtune::IterativeController controller = gains.controller(q_d);
    controller.setSampled(gains.trigger, arm.sampling, arm.actuator_limits.torque);
    StandInRobot robot(arm, Eigen::VectorXd::Zero(arm.dof()));
    Eigen::VectorXd theta(arm.dof()), q(arm.dof());

    // The loop: once per sample, read the encoders, step(), send the torque.
    const double rate = arm.sampling.rate;
    int updates = 0;
    for (long k = 0; k < static_cast<long>(duration * rate); ++k) {
      const double t = static_cast<double>(k) / rate;  // the sample instants k/rate
      robot.read(theta, q);                            // the encoders: θ̃, q̃
      const Eigen::VectorXd& torque = controller.step(t, theta, q);
      if (controller.updated())
        std::printf("update %d at t = %.3f s: |q_d - q| = %.3g rad\n", ++updates, t, (q_d - q).norm());
      robot.send(torque, 1.0 / rate);                  // held until the next sample
    }

    robot.read(theta, q);
    const double error = (q_d - q).cwiseAbs().maxCoeff();
    std::printf("%d updates; final error max|q_d - q| = %.3g rad: %s\n", updates, error,
                error <= 1e-3 ? "converged" : "did not converge");
    return error <= 1e-3 ? 0 : 1;
  } catch (const std::exception& e) {  // ejtune::InputError names the file, line and field
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
